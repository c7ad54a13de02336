// hestia console: the options of the interactive console (console/ holds
// the console itself).
#include <CLI/CLI.hpp>
#include <iostream>

#include "command.hpp"
#include "console.hpp"
#include "subcommand.hpp"

namespace hestia::controller::commands::console {

Registered add(CLI::App& cmd) {
  auto a = std::make_shared<ConsoleArgs>();
  cmd.add_option("--time-limit", a->time_limit, "seconds each goal may run")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_option("--inferences", a->inferences, "inferences each goal may use")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_option("--max-solutions", a->max_solutions,
                      "when reading a script: print at most this many solutions of a goal")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_option("--history", a->history_file,
                      "history file (default: $XDG_DATA_HOME/hestia/console_history)");
  add_kb_options(&cmd, a->kb);
  cmd.footer("Type `help` in the console for its commands. When stdin is not a terminal, commands are\n"
                  "read from it with no prompt; exit code 1 if any failed.\n"
                  "Example: printf 'route kitchen bedroom\\ndoors\\n' | hestia console --json");
  return {[a](std::ostream& out, std::ostream& err) { return cmd_console(*a, std::cin, out, err); }, {}, a};
}

}  // namespace hestia::controller::commands::console
