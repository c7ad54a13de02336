// A folder of our own under the system's temporary folder, removed (with
// what is in it) when the object goes (internal to the `hestia` application).
#pragma once

#include <filesystem>
#include <string>

namespace hestia::controller {

class TempDir {
 public:
  // mkdtemp(3) of "<temp>/<prefix>-XXXXXX", mode 0700. Throws kb::Error
  // "cannot make a temporary folder <purpose> in <temp><advice>".
  TempDir(const std::string& prefix, const std::string& purpose, const std::string& advice = {});
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace hestia::controller
