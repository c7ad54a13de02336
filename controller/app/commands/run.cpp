// hestia run: a task script played on the simulated base, its timeline
// printed as text or JSON lines.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "command.hpp"
#include "play_script.hpp"
#include "subcommand.hpp"

namespace hestia::controller::commands::run {
namespace {

struct RunArgs {
  KbOptions kb;  // --state empty: a temporary state file, removed afterwards
  std::string script;
};

int cmd_run(const RunArgs& a, std::ostream& out, std::ostream& err) {
  TextTimeline text(out);
  JsonTimeline lines(out);
  TimelineSink& sink = a.kb.json ? static_cast<TimelineSink&>(lines) : text;
  play_script(a.kb, a.script, out, err, sink, [](Command&, const RunSummary&) {});
  return kOk;
}

}  // namespace

Registered add(CLI::App& cmd) {
  auto a = std::make_shared<RunArgs>();
  cmd.add_option("SCRIPT", a->script, "the task script (format: docs/controller.md)")->required();
  add_run_kb_options(&cmd, a->kb);
  cmd.footer(
      "Simulated time only: the same script, facts and state print the same bytes every run. Without\n"
      "--state the run uses a temporary state file, so it changes nothing of yours. --json prints one JSON\n"
      "object per line. Exit code 1 for a bad script (file:line:col) or facts.\n"
      "Example: hestia run examples/scripts/thesis_morning.pl --json");
  return {[a](std::ostream& out, std::ostream& err) { return cmd_run(*a, out, err); }, {}, a};
}

}  // namespace hestia::controller::commands::run
