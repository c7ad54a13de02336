// The AT&T/ORL faces in ../shared/data/faces (s01..s20, 1.pgm..10.pgm, 92 x
// 112 gray crops) and the protocol of issue #8: enrol s01-s15 with images
// 1-7, identify their images 8-10, present s16-s20 (never enrolled) as
// unknown. The data is not copied into the project (see docs/people.md).
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>

namespace hestia::testing {

inline std::filesystem::path orl_root() { return std::filesystem::path(HESTIA_SOURCE_DIR) / ".." / "shared" / "data" / "faces"; }

inline std::filesystem::path orl_image(int subject, int image) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "s%02d/%d.pgm", subject, image);
  return orl_root() / buf;
}

inline std::string orl_name(int subject) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "s%02d", subject);
  return buf;
}

inline bool orl_present() { return std::filesystem::exists(orl_image(20, 10)); }

}  // namespace hestia::testing

#define HESTIA_REQUIRE_ORL()                                                      \
  do {                                                                            \
    if (!::hestia::testing::orl_present())                                        \
      GTEST_SKIP() << "../shared/data/faces (AT&T/ORL) absent: "                  \
                   << ::hestia::testing::orl_root().string();                     \
  } while (0)
