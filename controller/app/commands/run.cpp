// hestia run: a task script played on the simulated base, its timeline
// printed as text or JSON lines; with --png, then a picture of the house
// with the route driven, as `hestia demo` draws it.
//
// Weight::HeavyWithOptions (subcommand.hpp): the file is compiled for both
// binaries. `hestia` runs it itself without --png; the picture needs
// OpenCV, so with --png the dispatcher hands the command to hestia-full,
// whose compilation (HESTIA_FULL_BINARY=1) has the drawing code.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "command.hpp"
#include "play_script.hpp"
#include "subcommand.hpp"

#if HESTIA_FULL_BINARY
#include "house_picture.hpp"
#endif

namespace hestia::controller::commands::run {
namespace {

struct RunArgs {
  KbOptions kb;  // --state empty: a temporary state file, removed afterwards
  std::string script;
  std::string png;  // empty: no picture
};

// After the timeline: the picture (hestia-full only; the light binary
// never runs with --png, the dispatcher forwards it).
void after_run([[maybe_unused]] const RunArgs& a, [[maybe_unused]] Command& c,
               [[maybe_unused]] const RunSummary& s) {
#if HESTIA_FULL_BINARY
  if (a.png.empty()) return;
  const auto [w, h] = draw_run(c, s, a.png);
  if (c.json_mode())
    c.out() << json{{"png", a.png}, {"width", w}, {"height", h}}.dump() << "\n";
  else
    c.out() << "picture: " << a.png << " (" << w << " x " << h
            << " px: the house, doors as they ended, hazards, the route driven)\n";
#endif
}

int cmd_run(const RunArgs& a, std::ostream& out, std::ostream& err) {
  TextTimeline text(out);
  JsonTimeline lines(out);
  TimelineSink& sink = a.kb.json ? static_cast<TimelineSink&>(lines) : text;
  play_script(a.kb, a.script, out, err, sink, [&a](Command& c, const RunSummary& s) { after_run(a, c, s); });
  return kOk;
}

}  // namespace

Registered add(CLI::App& cmd) {
  auto a = std::make_shared<RunArgs>();
  cmd.add_option("SCRIPT", a->script, "the task script (format: docs/controller.md)")->required();
  cmd.add_option("--png", a->png, "then draw the house with the route driven into this PNG, as `hestia demo` does");
  add_run_kb_options(&cmd, a->kb);
  cmd.footer(
      "Simulated time only: the same script, facts and state print the same bytes every run. Without\n"
      "--state the run uses a temporary state file, so it changes nothing of yours. --json prints one JSON\n"
      "object per line (with --png, the last is {\"png\",\"width\",\"height\"}). Exit code 1 for a bad\n"
      "script (file:line:col) or facts, or a PNG that cannot be written.\n"
      "Example: hestia run examples/scripts/thesis_morning.pl --png /tmp/morning.png");
  return {[a](std::ostream& out, std::ostream& err) { return cmd_run(*a, out, err); },
          [a] { return !a->png.empty(); }, a};
}

}  // namespace hestia::controller::commands::run
