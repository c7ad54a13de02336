// The controller loop inside hestia serve (loop.hpp).
#include "loop.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>

#include "errors.hpp"
#include "hestia/controller/clock.hpp"
#include "hestia/controller/scheduler.hpp"
#include "hestia/controller/script.hpp"
#include "hestia/kb/api.hpp"

namespace hestia::controller::serve {
namespace {

using json = nlohmann::ordered_json;

// Wall seconds between ticks at most: a pose is worth sending 5 times a
// second (the event stream's bound), not more often at real time.
constexpr double kWallTick = 0.2;

// The house's tasks on the real clock, with the base at `robot`: the
// script `hestia run` would read, minus the events, without an end.
Script house_script(kb::Engine& e, const std::string& robot) {
  Script s;
  s.title = "the house's tasks on the real clock";
  s.start = kb::KnowledgeBase::now();
  s.end = std::numeric_limits<double>::infinity();
  if (robot.empty()) {
    auto ws = kb::api::waypoints(e);
    if (ws.empty())
      throw InputError("no_waypoints", "the house has no waypoint/4 facts, so the simulated base has nowhere to start",
                       "add waypoint(Node, X, Y, Yaw) facts (facts/SCHEMA.md), or run with --sim SCRIPT");
    s.robot_node = std::min_element(ws.begin(), ws.end(), [](auto& a, auto& b) { return a.node < b.node; })->node;
  } else {
    if (!kb::api::waypoint(e, robot)) {
      std::string hint = "give a node with a waypoint/4 fact";
      const auto near = kb::api::suggestions(e, "node", robot);
      if (!near.empty()) hint += "; did you mean " + near.front() + "?";
      throw InputError("unknown_node", "--robot " + robot + ": the house has no waypoint/4 for this node", hint);
    }
    s.robot_node = robot;
  }
  return s;
}

}  // namespace

struct ControllerLoop::Impl : TimelineSink {
  Impl(kb::KnowledgeBase& k, EventFeed& f, const LoopOptions& o, ServerLog& l)
      : kb(k), events(f), opt(o), log(l) {}

  kb::KnowledgeBase& kb;
  EventFeed& events;
  const LoopOptions opt;
  ServerLog& log;
  Script script;
  std::optional<ScaledClock> clock;
  std::thread thread;

  mutable std::mutex mu;  // what state() shows
  std::optional<Pose> pose;
  std::string status = "not started";
  double time = 0;
  bool running = false;

  // TimelineSink: decisions are in the durable log already (the
  // Controller writes them); here only the transient pose.
  void entry(const TimelineEntry&) override {}
  void robot(double now, const Pose& p, const std::string& what) override {
    bool changed = false;
    {
      std::lock_guard lock(mu);
      changed = !pose || pose->x != p.x || pose->y != p.y || pose->yaw != p.yaw || status != what;
      pose = p;
      status = what;
      time = now;
    }
    // A robot standing still is not news: poses go out while it moves or
    // when what it does changes (the feed keeps them to 5 Hz).
    if (changed)
      events.publish_pose({{"x", p.x}, {"y", p.y}, {"yaw", p.yaw}, {"time", iso_time(now)}, {"status", what}});
  }

  void run() {
    try {
      ControllerOptions co;
      co.tick_s = std::min(1.0, kWallTick * opt.speed);
      co.source = "controller";
      co.keep_trails = false;  // months of driving: memory stays flat
      // A PUT /doors, a POST /hazards or a CLI change the watcher synced:
      // reacted to as `hestia run` reacts to its script's events.
      co.follow_changes = true;
      co.stop = [this] { return clock->interrupted(); };
      Controller ctl(kb, *clock, script, *this, co);
      ctl.run();
      std::lock_guard lock(mu);
      running = false;
      if (!clock->interrupted()) status = "idle (the script ended)";
    } catch (const std::exception& e) {
      {
        std::lock_guard lock(mu);
        running = false;
        status = "stopped by an error";
      }
      log.warn(std::string("the controller loop stopped: ") + e.what(), {{"event", "loop_stopped"}});
    }
  }
};

ControllerLoop::ControllerLoop(kb::KnowledgeBase& kb, EventFeed& events, const LoopOptions& o, ServerLog& log)
    : impl_(std::make_unique<Impl>(kb, events, o, log)) {
  if (!(std::isfinite(o.speed) && o.speed > 0))
    throw InputError("input", "--speed must be a number greater than 0 (1: real time)");
  if (!o.script.empty() && !o.robot.empty())
    throw UsageError("--robot is for the house's tasks on the real clock; a --sim script names its own robot(...)");
  if (o.script.empty()) {
    impl_->script = house_script(kb.engine(), o.robot);
  } else {
    impl_->script = load_script(kb.engine(), o.script);  // a ScriptError is reported at the boundary
    for (const auto& w : impl_->script.warnings)
      log.warn(w.to_string(), {{"file", w.file}, {"line", w.line}, {"column", w.column}, {"code", w.code}});
  }
  impl_->clock.emplace(impl_->script.start, o.speed);
}

ControllerLoop::~ControllerLoop() { stop(); }

void ControllerLoop::start() {
  if (impl_->thread.joinable()) return;
  {
    std::lock_guard lock(impl_->mu);
    impl_->running = true;
    impl_->status = "starting";
  }
  impl_->thread = std::thread([this] { impl_->run(); });
}

void ControllerLoop::stop() {
  impl_->clock->interrupt();
  if (impl_->thread.joinable()) impl_->thread.join();
}

json ControllerLoop::state() const {
  std::lock_guard lock(impl_->mu);
  json pose = nullptr;
  if (impl_->pose) pose = {{"x", impl_->pose->x}, {"y", impl_->pose->y}, {"yaw", impl_->pose->yaw}};
  return {{"pose", pose},
          {"status", impl_->status},
          {"time", impl_->time > 0 ? json(iso_time(impl_->time)) : json(nullptr)},
          {"running", impl_->running},
          {"script", impl_->opt.script.empty() ? json(nullptr) : json(impl_->opt.script)},
          {"speed", impl_->opt.speed}};
}

}  // namespace hestia::controller::serve
