// The controller loop: a scheduler on a clock that serves due tasks by
// finding the person, guiding them to the task's room on a (simulated)
// base, and reacting to what happens on the way.
//
// Each tick the controller (1) applies the script's events that are due,
// through the knowledge base's one write API (store first, engine second),
// and reacts to them; (2) reports occurrences that ended undone as missed;
// (3) when idle, asks the rules which tasks are due (tasks:due_tasks/2,
// conflicts explained by task_conflict/4) and serves the first; (4) moves
// the base and follows the waypoints of the current leg. Routes come from
// task_script:leg_route/4 (door states and observed hazards, with the
// hazard policy of hazard_response/3), poses from path_poses/2.
//
// Reactions: a door closing on the way ahead, or a hazard appearing in a
// room the route crosses, re-plans from where the robot is (localize());
// with no route, the controller reports the blockers and waits until a
// door opens or a hazard is cleared; a person seen elsewhere re-plans
// towards them; task_done ends a task; an occurrence whose time ends
// first is missed.
//
// Contract
// - Times are seconds since the Unix epoch; the controller waits on the
//   Clock it is given (SimClock: deterministic, as fast as it can go).
//   Clock times in messages are the house's local time (timezone/1, else
//   the machine's zone), as the rules read tasks' times; each entry
//   carries the zone's offset (TimelineEntry::utc_offset).
//   In an entry's JSON detail a time is iso_time() text (the task's
//   "start"/"end", a missed task's "ended"), epoch seconds only in a field
//   named so ("end_epoch" of the start entry); a hazard event carries the
//   shape's fields (hazard_shape_json.hpp); a waypoints entry is
//   waypoints_json() (route.hpp), a route entry route_json().
// - Every decision (kind "decision") and every route (kind "route") is
//   appended to the state store's event log (KnowledgeBase::log_event)
//   with the simulated time, so the KnowledgeBase must have a writable
//   state file; door, hazard and sighting events are written by their own
//   KnowledgeBase calls.
// - The timeline is the same, byte for byte, for the same script, facts
//   and state (no wall-clock time, no addresses, no unordered containers).
// - Thread safety: one thread runs a Controller.
// - Throws kb::PrologError (rules), kb::StateError (state file) and
//   kb::Error (a node on a route without waypoint/4), naming the problem.
#pragma once

#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hestia/controller/clock.hpp"
#include "hestia/controller/localization.hpp"
#include "hestia/controller/script.hpp"
#include "hestia/controller/sim_base.hpp"
#include "hestia/kb/knowledge_base.hpp"

namespace hestia::controller {

struct TimelineEntry {
  double time = 0;
  // start, event, decision, route, waypoints, reached, end
  std::string kind;
  std::string subject;  // what it is about: a task, door, node ("" for start/end)
  std::string message;  // one readable line (its clock times in the house's time zone)
  nlohmann::ordered_json detail = nlohmann::ordered_json::object();
  // The house's time zone (timezone/1, else the machine's) at `time`:
  // seconds east of UTC, for printing `time` as the house's local time.
  long utc_offset = 0;
};

class TimelineSink {
 public:
  virtual ~TimelineSink() = default;
  virtual void entry(const TimelineEntry& e) = 0;
  // Called once per tick after the tick's entries: for progress displays.
  virtual void tick(double /*now*/, const std::string& /*status*/) {}
  // Called once per tick after tick(): where the base is now (map frame,
  // metres and radians) and what the robot is doing (tick()'s status).
  // For live displays (hestia serve's pose events); runs on the
  // controller's thread.
  virtual void robot(double /*now*/, const Pose& /*pose*/, const std::string& /*status*/) {}
};

struct TaskOutcome {
  std::string task;
  double start = 0;     // the occurrence's start
  std::string outcome;  // done, missed, unserved (no route at all), unfinished (run ended)
  double time = 0;      // when it was decided
};

struct RunSummary {
  double start = 0, end = 0;
  std::vector<TaskOutcome> tasks;
  int replans = 0;
  int waits = 0;
  int events = 0;
  int decisions = 0;
  int logged = 0;  // entries appended to the event log (decisions and routes)
  double distance_m = 0;
  // Where the base went, one polyline per leg it drove (for pictures).
  struct Trail {
    std::string from, to;
    std::vector<Pose> poses;
  };
  std::vector<Trail> trails;
};

struct ControllerOptions {
  double tick_s = 1.0;            // simulated seconds per tick, > 0
  std::string source = "controller";  // recorded with the sightings it makes
  // Asked after every tick: true ends the run there, as the script's end
  // does (the task under way is "unfinished", the end entry follows).
  // Empty: the run lasts until the script's end. A Script::end that is not
  // finite (+infinity) runs until stop says so.
  std::function<bool()> stop;
  // Keep RunSummary::trails (the polylines driven, for pictures). A run
  // that lasts months (hestia serve) turns this off so memory stays flat.
  bool keep_trails = true;
  // Follow changes that others make to the knowledge base during the run
  // (hestia serve: a PUT /api/v1/doors, a POST /api/v1/hazards, a `hestia
  // door close` that the server's watcher synced into the engine): each
  // tick, before the script's events, the controller compares the
  // engine's door states and observed hazards with what it last knew and
  // reacts to a door closed or opened and a hazard added or cleared
  // exactly as to the script's event of that kind (an "event" entry with
  // detail "outside": true, then a re-plan, a wait or a warning). Off for
  // `hestia run`, where nothing else changes its knowledge base.
  bool follow_changes = false;
};

class Controller {
 public:
  Controller(kb::KnowledgeBase& kb, Clock& clock, Script script, TimelineSink& sink,
             ControllerOptions options = {});
  ~Controller();
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  // Runs from the script's start to its end.
  RunSummary run();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// "08:55:07" for a time in seconds since the epoch, in a zone `utc_offset`
// seconds east of UTC (TimelineEntry::utc_offset; 0: UTC).
std::string clock_text(double t, long utc_offset = 0);

}  // namespace hestia::controller
