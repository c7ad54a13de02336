// The controller loop inside `hestia serve`: the scheduler of `hestia run`
// (hestia/controller/scheduler.hpp) on a real clock, on its own thread.
//
// What it runs
// - Without a script: the house's task/5 facts on the real clock, from
//   now until the server stops, the simulated base (sim_base.hpp) starting
//   at LoopOptions::robot.
// - With LoopOptions::script (--sim SCRIPT): the task script, its timed
//   events (doors, people, hazards, task_done) played as they come, from
//   the script's start to its end; then the loop idles (the robot stays
//   where it ended) until the server stops.
// - LoopOptions::speed runs the clock that many times faster than the
//   wall clock (ScaledClock): 60 plays a script minute in a second. Poses
//   are simulated time; the event stream's 5 Hz bound is wall time.
//
// Where its decisions go: the Controller appends every decision and
// route to the state store's event log (KnowledgeBase::log_event) and a
// script's door, hazard and sighting events through the knowledge base's
// one write API, so they reach GET /api/v1/events by the one path
// (events.hpp: the watcher follows the durable log). Poses are transient:
// EventFeed::publish_pose (event `pose`, at most 5 Hz), never logged.
//
// Locking: the loop's thread calls the same KnowledgeBase as the request
// workers; its mutators are serialised with theirs and with the watcher's
// sync() by the KnowledgeBase's own write mutex, and the thread has its
// own Prolog engine (engine.hpp), as each worker has.
//
// Thread safety: start() and stop() from one thread (the server's main
// thread); state() from any thread.
#pragma once

#include <iosfwd>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "events.hpp"
#include "server_log.hpp"
#include "hestia/kb/knowledge_base.hpp"

namespace hestia::controller::serve {

struct LoopOptions {
  std::string script;  // --sim SCRIPT; empty: the house's tasks on the real clock
  double speed = 1;    // --speed: simulated seconds per wall second, > 0
  std::string robot;   // --robot NODE: where the base starts without a script; empty: the first
                       // node (by name) with a waypoint/4
};

class ControllerLoop {
 public:
  // Reads the script (if any) against the house now, on the caller's
  // thread, so that a bad one stops `hestia serve` before it listens.
  // Throws ScriptError (file:line:col), InputError for a bad --speed or
  // --robot, and what the knowledge base throws. `kb` and `events` must
  // outlive the loop. The script's warnings, and the running loop's
  // problems, are warnings of the server's log `log` (which serialises
  // the lines of its threads, and writes JSON with --log-format json).
  ControllerLoop(kb::KnowledgeBase& kb, EventFeed& events, const LoopOptions& options, ServerLog& log);
  ~ControllerLoop();  // stop()
  ControllerLoop(const ControllerLoop&) = delete;
  ControllerLoop& operator=(const ControllerLoop&) = delete;

  // Starts the loop's thread (once).
  void start();
  // Ends the run at once (the clock's wait is interrupted; the task under
  // way is logged "unfinished") and joins the thread. Idempotent.
  void stop();

  // What GET /api/v1/state shows as "robot": {"pose": {"x","y","yaw"}
  // (null before the first tick), "status" (what it is doing, e.g.
  // "guiding (medication: ana to kitchen)"), "time" (the loop's clock,
  // ISO 8601 UTC), "running" (false before start, after the run or a
  // failure), "script" (the --sim file or null), "speed"}.
  nlohmann::ordered_json state() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hestia::controller::serve
