// hestia demo: the morning routine in the thesis house, then a picture of
// the house with the route the robot drove (see run_cli.hpp).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <thread>

#include "hestia/kb/resources.hpp"
#include "nav_commands.hpp"
#include "run_cli.hpp"
#include "run_internal.hpp"

namespace hestia::controller {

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
      end_ = e.detail.value("end", e.time);
    }
    clear();
    TextTimeline::entry(e);
  }

  void tick(double now, const std::string& status) override {
    if (!show_ || end_ <= start_) return;
    const double f = std::clamp((now - start_) / (end_ - start_), 0.0, 1.0);
    const int filled = static_cast<int>(f * kWidth + 0.5);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, '.');
    out_ << "\r\033[K[" << bar << "] " << clock_text(now) << "  " << status.substr(0, 60) << std::flush;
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
    std::vector<DrivenPath> paths;
    for (const auto& t : s.trails) {
      if (t.poses.size() < 2) continue;
      DrivenPath p{t.from, t.to, {}};
      for (const auto& q : t.poses) p.poses.push_back({q.x, q.y, q.yaw});
      paths.push_back(std::move(p));
    }
    const auto [w, h] = draw_house(c, paths, a.png);
    json tasks = json::array();
    std::string done_text;
    for (const auto& o : s.tasks) {
      tasks.push_back({{"task", o.task}, {"start", iso_time(o.start)}, {"outcome", o.outcome}, {"at", iso_time(o.time)}});
      done_text += (done_text.empty() ? "" : "; ") + o.task + " " + o.outcome + " at " + clock_text(o.time);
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

}  // namespace hestia::controller
