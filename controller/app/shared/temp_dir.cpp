#include "temp_dir.hpp"

#include <stdlib.h>

#include "hestia/kb/engine.hpp"

namespace hestia::controller {

namespace fs = std::filesystem;

TempDir::TempDir(const std::string& prefix, const std::string& purpose, const std::string& advice) {
  std::string pattern = (fs::temp_directory_path() / (prefix + "-XXXXXX")).string();
  if (!mkdtemp(pattern.data()))
    throw kb::Error("cannot make a temporary folder " + purpose + " in " + fs::temp_directory_path().string() +
                    advice);
  path_ = pattern;
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

}  // namespace hestia::controller
