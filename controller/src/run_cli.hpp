// hestia run | demo: play a task script on the simulated robot (CLI
// registration; internal to hestia::controller). Light: CLI11, the
// standard library and command.hpp only; the commands are in
// run_commands.cpp and demo_commands.cpp (which draws, so needs OpenCV).
#pragma once

#include "cli_fwd.hpp"
#include <iosfwd>
#include <string>

#include "command.hpp"

namespace hestia::controller {

struct RunArgs {
  KbOptions kb;  // --state empty: a temporary state file, removed afterwards
  std::string script;
};

struct DemoArgs {
  KbOptions kb;
  std::string script;                // empty: examples/scripts/thesis_morning.pl
  std::string png = "hestia-demo.png";
  std::string progress = "auto";     // auto (only on a terminal), always, never
};

CLI::App* add_run_subcommand(CLI::App& app, RunArgs& a);
CLI::App* add_demo_subcommand(CLI::App& app, DemoArgs& a);

int cmd_run(const RunArgs& a, std::ostream& out, std::ostream& err);
int cmd_demo(const DemoArgs& a, std::ostream& out, std::ostream& err);

}  // namespace hestia::controller
