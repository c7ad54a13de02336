// Restores an environment variable when the test is done (tests change
// XDG_DATA_HOME and HOME to point the state's folders elsewhere).
#pragma once

#include <cstdlib>
#include <optional>
#include <string>

namespace hestia::kb {

class EnvGuard {
 public:
  explicit EnvGuard(const char* name) : name_(name) {
    if (const char* v = std::getenv(name)) old_ = v;
  }
  EnvGuard(const char* name, const std::string& value) : EnvGuard(name) { ::setenv(name, value.c_str(), 1); }
  EnvGuard(const EnvGuard&) = delete;
  EnvGuard& operator=(const EnvGuard&) = delete;
  ~EnvGuard() {
    if (old_)
      ::setenv(name_, old_->c_str(), 1);
    else
      ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

}  // namespace hestia::kb
