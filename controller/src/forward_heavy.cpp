// The heavy commands as `hestia` (the light binary) runs them: by handing
// the whole command line to hestia-full. See heavy.hpp.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <vector>

#include "heavy.hpp"
#include "hestia/controller/cli.hpp"
#include "nav_commands.hpp"
#include "people_cli.hpp"
#include "perceive_cli.hpp"
#include "run_cli.hpp"

namespace hestia::controller {

int run_in_full_binary(std::ostream& out, std::ostream& err) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  const fs::path full = (ec ? fs::path(".") : self.parent_path()) / "hestia-full";
  const auto& saved_argv = command_line();
  if (saved_argv.empty()) {
    err << "hestia: internal error: command line not recorded before forwarding\n";
    return kInputError;
  }
  std::vector<char*> args;
  args.push_back(const_cast<char*>(full.c_str()));
  for (std::size_t i = 1; i < saved_argv.size(); ++i) args.push_back(const_cast<char*>(saved_argv[i]));
  args.push_back(nullptr);
  out.flush();
  err.flush();
  std::cout.flush();
  std::cerr.flush();
  ::execv(full.c_str(), args.data());
  const int e = errno;
  err << "hestia: error: cannot start " << full.string() << ": " << std::strerror(e)
      << "\nThis command runs in hestia-full, which is built and installed beside hestia; "
         "rebuild with `cmake --build build` (target hestia-full).\n";
  return kInputError;
}

// One line per heavy command.
int cmd_plan(const PlanArgs&, std::ostream& out, std::ostream& err) { return run_in_full_binary(out, err); }
int cmd_map(const MapArgs&, std::ostream& out, std::ostream& err) { return run_in_full_binary(out, err); }
int cmd_people(const PeopleArgs&, std::ostream& out, std::ostream& err) { return run_in_full_binary(out, err); }
int cmd_perceive(const PerceiveArgs&, std::ostream& out, std::ostream& err) { return run_in_full_binary(out, err); }
int cmd_demo(const DemoArgs&, std::ostream& out, std::ostream& err) { return run_in_full_binary(out, err); }

}  // namespace hestia::controller
