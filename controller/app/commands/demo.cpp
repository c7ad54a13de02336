// hestia demo: the morning routine in the thesis house, then a picture of
// the house with the route the robot drove (see run_cli.hpp).
#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "subcommand.hpp"

#if HESTIA_FULL_BINARY
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <thread>

#include "hestia/kb/resources.hpp"
#include "house_picture.hpp"
#include "play_script.hpp"
#include "time_text.hpp"
#endif

namespace hestia::controller::commands::demo {
namespace {

struct DemoArgs {
  KbOptions kb;
  std::string script;                // empty: examples/scripts/thesis_morning.pl
  std::string png = "hestia-demo.png";
  std::string progress = "auto";     // auto (only on a terminal), always, never
};

}  // namespace

#if HESTIA_FULL_BINARY
namespace fs = std::filesystem;

namespace {

// The timeline, with a progress line under it when `show`; on a terminal
// (`pace`) the run is paced to take about kShowSeconds so the line can be
// read.
class ProgressTimeline : public TextTimeline {
 public:
  ProgressTimeline(std::ostream& out, bool show, bool pace) : TextTimeline(out), show_(show), pace_(pace) {}

  void entry(const TimelineEntry& e) override {
    if (e.kind == "start") {
      start_ = e.time;
      end_ = e.detail.value("end_epoch", e.time);
    }
    offset_ = e.utc_offset;
    clear();
    TextTimeline::entry(e);
  }

  // The house's zone's offset at the last entry (seconds east of UTC).
  long utc_offset() const { return offset_; }

  void tick(double now, const std::string& status) override {
    if (!show_ || end_ <= start_) return;
    const double f = std::clamp((now - start_) / (end_ - start_), 0.0, 1.0);
    const int filled = static_cast<int>(f * kWidth + 0.5);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, '.');
    out_ << "\r\033[K[" << bar << "] " << clock_text(now, offset_) << "  " << status.substr(0, 60) << std::flush;
    shown_ = true;
    if (!pace_) return;
    const double ticks = std::max(1.0, end_ - start_);
    std::this_thread::sleep_for(std::chrono::duration<double>(kShowSeconds / ticks));
  }

  void clear() {
    if (shown_) out_ << "\r\033[K";
    shown_ = false;
  }

 private:
  static constexpr int kWidth = 30;
  static constexpr double kShowSeconds = 3.0;
  bool show_, pace_;
  bool shown_ = false;
  double start_ = 0, end_ = 0;
  long offset_ = 0;
};

fs::path default_script() {
  const char* dir = std::getenv("HESTIA_SCRIPTS_DIR");
  return (dir && *dir ? fs::path(dir) : kb::resources().examples / "scripts") / "thesis_morning.pl";
}

}  // namespace

int cmd_demo(const DemoArgs& a, std::ostream& out, std::ostream& err) {
  const bool tty = &out == &std::cout && isatty(STDOUT_FILENO);
  const bool show = !a.kb.json && (a.progress == "always" || (a.progress == "auto" && tty));
  ProgressTimeline text(out, show, show && tty);
  JsonTimeline lines(out);
  TimelineSink& sink = a.kb.json ? static_cast<TimelineSink&>(lines) : text;
  const std::string script = a.script.empty() ? default_script().string() : a.script;
  play_script(a.kb, script, out, err, sink, [&](Command& c, const RunSummary& s) {
    text.clear();
    const auto [w, h] = draw_run(c, s, a.png);
    json tasks = json::array();
    std::string done_text;
    for (const auto& o : s.tasks) {
      tasks.push_back({{"task", o.task}, {"start", iso_time(o.start)}, {"outcome", o.outcome}, {"at", iso_time(o.time)}});
      done_text += (done_text.empty() ? "" : "; ") + o.task + " " + o.outcome + " at " + clock_text(o.time, text.utc_offset());
    }
    if (c.json_mode()) {
      out << json{{"summary",
                   {{"tasks", tasks},
                    {"replans", s.replans},
                    {"waits", s.waits},
                    {"events", s.events},
                    {"decisions", s.decisions},
                    {"logged", s.logged},
                    {"distance_m", s.distance_m}}},
                  {"png", a.png},
                  {"width", w},
                  {"height", h}}
                 .dump()
          << "\n";
      return;
    }
    out << "\nsummary: " << (done_text.empty() ? "no task was due" : done_text) << "\n"
        << "         " << s.replans << (s.replans == 1 ? " re-plan, " : " re-plans, ") << s.waits
        << (s.waits == 1 ? " wait, " : " waits, ") << s.events << " script events; " << s.decisions
        << " decisions and " << s.logged - s.decisions << " routes logged to the state's event log"
        << (a.kb.state.empty() ? " (a temporary state; --state FILE keeps it)" : " (" + a.kb.state + ")") << "\n"
        << "picture: " << a.png << " (" << w << " x " << h << " px: the house, doors as they ended, hazards, "
        << "the route driven)\n";
  });
  return kOk;
}
#endif

Registered add(CLI::App& cmd) {
  auto a = std::make_shared<DemoArgs>();

  cmd.add_option("--script", a->script, "play this task script instead of examples/scripts/thesis_morning.pl");
  cmd.add_option("--png", a->png, "where to draw the house with the route")->capture_default_str();
  cmd.add_option("--progress", a->progress, "show a progress line: auto (when stdout is a terminal), always, never")
      ->check(CLI::IsMember({"auto", "always", "never"}))
      ->capture_default_str();
  add_run_kb_options(&cmd, a->kb);
  cmd.footer(
      "A medication reminder at 09:00 for Ana, who is in the bedroom; door_one closes while the robot is\n"
      "on its way, and a hazard appears in the corridor. Ends with a summary and the picture's path.\n"
      "Example: hestia demo --png /tmp/demo.png");
  return HESTIA_HEAVY_REGISTERED(a, cmd_demo);
}

}  // namespace hestia::controller::commands::demo
