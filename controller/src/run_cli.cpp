// hestia run | demo: registration of the subcommands (see run_cli.hpp).
#include <CLI/CLI.hpp>
#include "run_cli.hpp"

namespace hestia::controller {

namespace {
// The shared options, described as they work for a simulated run.
void add_run_kb_options(CLI::App* cmd, KbOptions& o) {
  add_kb_options(cmd, o);
  cmd->get_option("--state")->description(
      "keep the run's state (door changes, hazards, sightings, every decision) in this file; "
      "default: a temporary one, removed afterwards");
  cmd->get_option("--json")->description("print one JSON object per line");
}
}  // namespace

CLI::App* add_run_subcommand(CLI::App& app, RunArgs& a) {
  auto* cmd = app.add_subcommand("run", "Play a task script on the simulated robot: a timeline of every event, "
                                        "decision, route and waypoint");
  cmd->add_option("SCRIPT", a.script, "the task script (format: docs/controller.md)")->required();
  add_run_kb_options(cmd, a.kb);
  cmd->footer(
      "Simulated time only: the same script, facts and state print the same bytes every run. Without\n"
      "--state the run uses a temporary state file, so it changes nothing of yours. --json prints one JSON\n"
      "object per line. Exit code 1 for a bad script (file:line:col) or facts.\n"
      "Example: hestia run examples/scripts/thesis_morning.pl --json");
  return cmd;
}

CLI::App* add_demo_subcommand(CLI::App& app, DemoArgs& a) {
  auto* cmd = app.add_subcommand("demo", "The main job: a morning routine in the thesis house, with a picture of "
                                         "the route");
  cmd->add_option("--script", a.script, "play this task script instead of examples/scripts/thesis_morning.pl");
  cmd->add_option("--png", a.png, "where to draw the house with the route")->capture_default_str();
  cmd->add_option("--progress", a.progress, "show a progress line: auto (when stdout is a terminal), always, never")
      ->check(CLI::IsMember({"auto", "always", "never"}))
      ->capture_default_str();
  add_run_kb_options(cmd, a.kb);
  cmd->footer(
      "A medication reminder at 09:00 for Ana, who is in the bedroom; door_one closes while the robot is\n"
      "on its way, and a hazard appears in the corridor. Ends with a summary and the picture's path.\n"
      "Example: hestia demo --png /tmp/demo.png");
  return cmd;
}

}  // namespace hestia::controller
