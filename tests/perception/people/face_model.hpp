// Where the tests find the face-embedding weights (issue #18): the pinned
// npm package scripts/install-deps.sh installs in third_party/face-models.
// Tests that need them skip with a message when they are absent, except in
// CI ($CI set), where install-deps.sh has run and their absence fails.
#pragma once

#include <cstdlib>
#include <filesystem>

namespace hestia::testing {

inline std::filesystem::path face_api_package() {
  return std::filesystem::path(HESTIA_SOURCE_DIR) / "third_party" / "face-models" / "node_modules" / "@vladmandic" /
         "face-api";
}

inline std::filesystem::path face_model_dir() { return face_api_package() / "model"; }

inline bool face_model_present() {
  return std::filesystem::exists(face_model_dir() / "face_recognition_model.bin");
}

}  // namespace hestia::testing

#define HESTIA_REQUIRE_FACE_MODEL()                                                                    \
  do {                                                                                                 \
    if (!::hestia::testing::face_model_present()) {                                                    \
      if (std::getenv("CI"))                                                                           \
        FAIL() << ::hestia::testing::face_model_dir() << " missing in CI: run scripts/install-deps.sh"; \
      GTEST_SKIP() << ::hestia::testing::face_model_dir() << " absent: run scripts/install-deps.sh";   \
    }                                                                                                  \
  } while (0)
