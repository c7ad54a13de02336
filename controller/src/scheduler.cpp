// The controller loop (see scheduler.hpp for what it does and promises).
#include "hestia/controller/scheduler.hpp"

#include "hestia/controller/clock.hpp"
#include "hestia/controller/route.hpp"
#include "hestia/kb/api.hpp"
#include "hestia/kb/hazard_shape_json.hpp"
#include "hestia/kb/time_zone.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace hestia::controller {

using kb::Value;
using json = nlohmann::ordered_json;

std::string clock_text(double t, long utc_offset) {
  if (!std::isfinite(t)) return "??:??:??";
  const std::time_t secs = static_cast<std::time_t>(std::floor(t)) + utc_offset;
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[16];
  std::strftime(buf, sizeof buf, "%H:%M:%S", &tm);
  return buf;
}

namespace {

std::string fixed(double v, int digits = 2) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", digits, std::abs(v) < 0.5 * std::pow(10.0, -digits) ? 0.0 : v);
  return buf;
}

std::string cost_text(double c) {
  return c == std::floor(c) && std::abs(c) < 1e15 ? std::to_string(static_cast<long long>(c)) : fixed(c);
}

std::string join(const std::vector<std::string>& xs, const std::string& sep) {
  std::string s;
  for (std::size_t i = 0; i < xs.size(); ++i) s += (i ? sep : "") + xs[i];
  return s;
}

std::string name_of(const Value& v) { return v.is_atom() ? v.as_atom() : v.to_prolog(); }

enum class Mode { Idle, ToPerson, Guiding, Waiting, AtTask };

const char* mode_name(Mode m) {
  switch (m) {
    case Mode::Idle: return "idle";
    case Mode::ToPerson: return "going to the person";
    case Mode::Guiding: return "guiding";
    case Mode::Waiting: return "waiting";
    case Mode::AtTask: return "at the task";
  }
  return "?";
}

// The leg the robot is on, or waits to start.
enum class Phase { ToPerson, Guide };

struct Job {
  std::string task, person, activity, room;
  double start = 0, end = 0;  // the occurrence
  std::string where;          // where the person is thought to be
  Phase phase = Phase::ToPerson;
  std::vector<std::string> path;  // the current leg's nodes
  std::string from, to;           // the current leg's ends
};

}  // namespace

struct Controller::Impl {
  kb::KnowledgeBase& kb;
  kb::Engine& e;
  Clock& clock;
  Script script;
  TimelineSink& sink;
  ControllerOptions opt;

  SimBase base;
  std::vector<Region> regions;
  std::vector<NodePoint> waypoints;
  Mode mode = Mode::Idle;
  std::optional<Job> job;
  std::set<std::pair<std::string, double>> finished;  // (task, occurrence start) done or missed
  std::set<std::pair<std::string, double>> pending;   // seen due, not finished
  std::set<std::pair<std::string, std::string>> explained;  // conflicts reported
  std::string waiting_for;
  RunSummary summary;
  std::size_t next_event = 0;
  std::string zone;  // the house's (api:house_zone/1), for the clock times people read
  // ControllerOptions::follow_changes: the door states and observed
  // hazards as the controller last knew them (its own changes included).
  std::map<std::string, std::string> doors_known;
  std::set<std::string> hazards_known;

  Impl(kb::KnowledgeBase& k, Clock& c, Script s, TimelineSink& out, ControllerOptions o)
      : kb(k), e(k.engine()), clock(c), script(std::move(s)), sink(out), opt(std::move(o)),
        base(script.robot_pose, {script.speed, script.turn_rate}) {
    if (!(std::isfinite(opt.tick_s) && opt.tick_s > 0))
      throw std::invalid_argument("the controller's tick must be a number of seconds greater than 0");
  }

  // --- output -------------------------------------------------------------

  void emit(const std::string& kind, const std::string& subject, const std::string& message,
            json detail = json::object()) {
    TimelineEntry en{clock.now(), kind, subject, message, std::move(detail)};
    en.utc_offset = kb::utc_offset(zone, en.time);
    if (kind == "decision" || kind == "route") {
      json logged{{"kind", kind}, {"message", message}};
      for (auto& [k, v] : en.detail.items()) logged[k] = v;
      kb.log_event("decision", subject, logged.dump(), en.time);
      ++summary.logged;
    }
    if (kind == "decision") ++summary.decisions;
    sink.entry(en);
  }

  void decide(const std::string& subject, const std::string& what, const std::string& message,
              json detail = json::object()) {
    json d{{"decision", what}};
    for (auto& [k, v] : detail.items()) d[k] = v;
    emit("decision", subject, message, std::move(d));
  }

  void outcome(const std::string& task, double start, const std::string& result) {
    finished.insert({task, start});
    pending.erase({task, start});
    summary.tasks.push_back({task, start, result, clock.now()});
  }

  // A time as people read it: the house's local clock.
  std::string local_clock(double t) const {
    return clock_text(t, std::isfinite(t) ? kb::utc_offset(zone, t) : 0);
  }

  // --- where things are ----------------------------------------------------

  void load_geometry() {
    for (const auto& w : kb::api::waypoints(e)) waypoints.push_back({w.node, {w.x, w.y}});
    std::sort(waypoints.begin(), waypoints.end(), [](auto& a, auto& b) { return a.node < b.node; });
    for (const auto& g : kb::api::regions(e)) {
      Region r{g.room, {}};
      for (const auto& [x, y] : g.polygon) r.polygon.push_back({x, y});
      regions.push_back(std::move(r));
    }
  }

  const NodePoint* waypoint(const std::string& node) const {
    for (const auto& w : waypoints)
      if (w.node == node) return &w;
    return nullptr;
  }

  json pose_json(const Pose& p) const { return {{"x", p.x}, {"y", p.y}, {"yaw", p.yaw}}; }

  std::string pose_text(const Pose& p) const {
    return "(" + fixed(p.x) + ", " + fixed(p.y) + ", " + fixed(p.yaw) + ")";
  }

  // Within 0.25 m of the segment a-b, between its ends.
  static bool on_segment(const Pose& p, const Pose& a, const Pose& b) {
    const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
    if (len2 <= 0) return false;
    const double u = ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2;
    if (u < 0 || u > 1) return false;
    return std::hypot(a.x + u * dx - p.x, a.y + u * dy - p.y) <= 0.25;
  }

  // The node to plan from: where the robot is.
  Location here() const { return localize(base.pose(), regions, waypoints); }

  // --- the rules -------------------------------------------------------------

  std::vector<std::string> due(double now) {
    return kb::api::due_tasks(e, now);
  }

  // The occurrence of `task` that has not ended at `now`: start, end.
  std::optional<std::pair<double, double>> occurrence(const std::string& task, double now) {
    return kb::api::task_window(e, task, now);
  }

  // --- the loop ----------------------------------------------------------------

  RunSummary run() {
    zone = kb::api::house_zone(e);
    load_geometry();
    if (!script.house_tasks) {
      std::vector<Value> facts = script.task_facts;
      kb::api::install_script_tasks(e, Value::list(std::move(facts)));
    }
    if (script.robot_node) {
      const NodePoint* w = waypoint(*script.robot_node);
      if (!w) throw kb::Error("the script's robot node " + *script.robot_node + " has no waypoint/4");
      base = SimBase({w->at.x, w->at.y, kb::api::waypoint(e, *script.robot_node)->yaw}, base.config());
    }
    summary.start = script.start;
    summary.end = script.end;
    if (opt.follow_changes) know_changes();
    const Location l0 = here();
    emit("start", "",
         (script.title.empty() ? std::string("run") : script.title) + ": robot in " + describe(l0) + " " +
             pose_text(base.pose()) + ", speed " + fixed(script.speed) + " m/s; " +
             (std::isfinite(script.end) ? "until " + local_clock(script.end) : std::string("until stopped")),
         {{"script", script.file.string()},
          {"title", script.title},
          {"robot", pose_json(base.pose())},
          {"node", l0.node},
          {"speed", script.speed},
          {"turn_rate", script.turn_rate},
          {"end", iso_time(script.end)},
          {"end_epoch", script.end}});  // for progress bars: seconds, as the clock counts

    for (double t = script.start;; t = std::min(t + opt.tick_s, script.end)) {
      clock.sleep_until(t);
      if (opt.follow_changes) follow_changes();
      apply_events(t);
      check_missed(t);
      if (mode == Mode::Idle) schedule(t);
      if (mode == Mode::ToPerson || mode == Mode::Guiding) move();
      sink.tick(t, status());
      sink.robot(t, base.pose(), status());
      if (t >= script.end || (opt.stop && opt.stop())) break;
    }
    finish();
    return summary;
  }

  std::string status() const {
    if (!job) return mode_name(mode);
    std::string s = std::string(mode_name(mode)) + " (" + job->task;
    if (mode == Mode::ToPerson) s += ": to " + job->person + " in " + job->where;
    if (mode == Mode::Guiding) s += ": " + job->person + " to " + job->room;
    if (mode == Mode::Waiting) s += ": " + waiting_for;
    return s + ")";
  }

  void finish() {
    if (job) {
      decide(job->task, "unfinished", job->task + ": the run ended while " + status());
      outcome(job->task, job->start, "unfinished");
    }
    for (const auto& [task, start] : std::set(pending)) outcome(task, start, "unfinished");
    summary.distance_m = base.odometer();
    close_trail();
    int done = 0, missed = 0;
    std::vector<std::string> outcomes;
    for (const auto& o : summary.tasks) {
      done += o.outcome == "done";
      missed += o.outcome == "missed";
      outcomes.push_back(o.task + " " + o.outcome);
    }
    emit("end", "",
         "end: " + (outcomes.empty() ? std::string("no task was due") : join(outcomes, ", ")) + "; " +
             std::to_string(summary.replans) + (summary.replans == 1 ? " re-plan, " : " re-plans, ") +
             std::to_string(summary.waits) + (summary.waits == 1 ? " wait, " : " waits, ") +
             fixed(summary.distance_m) + " m driven",
         {{"done", done},
          {"missed", missed},
          {"replans", summary.replans},
          {"waits", summary.waits},
          {"distance_m", summary.distance_m},
          {"decisions", summary.decisions}});
  }

  // --- scheduling ----------------------------------------------------------

  void check_missed(double t) {
    if (job && t >= job->end && mode != Mode::Idle) {
      base.stop();
      close_trail();
      decide(job->task, "missed",
             job->task + ": missed; its time ended at " + local_clock(job->end) + " before it was done (" + status() +
                 ")",
             {{"ended", iso_time(job->end)}});
      outcome(job->task, job->start, "missed");
      job.reset();
      mode = Mode::Idle;
    }
    for (const auto& [task, start] : std::set(pending)) {
      if (job && job->task == task && job->start == start) continue;
      auto occ = occurrence(task, start);
      const double end = occ ? occ->second : start;
      if (t >= end) {
        decide(task, "missed", task + ": missed; its time ended at " + local_clock(end) + " while the robot was busy",
               {{"ended", iso_time(end)}});
        outcome(task, start, "missed");
      }
    }
  }

  void schedule(double t) {
    std::vector<std::string> open;
    std::vector<std::pair<double, double>> occs;
    for (const auto& task : due(t)) {
      auto occ = occurrence(task, t);
      if (!occ || finished.count({task, occ->first})) continue;
      pending.insert({task, occ->first});
      open.push_back(task);
      occs.push_back(*occ);
    }
    if (open.empty()) return;
    for (std::size_t i = 1; i < open.size(); ++i) {
      if (!explained.insert({open[0], open[i]}).second) continue;
      auto s = kb::api::task_preference(e, t, open[0], open[i]);
      const std::string why = s ? s->text() : "it comes first in the rules' order";
      decide(open[0], "conflict", open[0] + " before " + open[i] + ": " + why,
             {{"chosen", open[0]}, {"deferred", open[i]}, {"why", why}});
    }
    start_job(open[0], occs[0]);
  }

  void start_job(const std::string& task, std::pair<double, double> occ) {
    auto s = kb::api::task(e, task);
    if (!s) throw kb::Error("task " + task + " is due but has no task/5 fact");
    Job j;
    j.task = task;
    j.person = s->person;
    j.activity = name_of(s->activity);
    j.room = s->room;
    j.start = occ.first;
    j.end = occ.second;
    job = j;
    decide(task, "serve",
           task + ": serve it now: " + j.activity + " for " + j.person + " in " + j.room + ", " +
               local_clock(j.start) + " to " + local_clock(j.end),
           {{"person", j.person}, {"activity", j.activity}, {"room", j.room}, {"start", iso_time(j.start)}, {"end", iso_time(j.end)}});
    find_person();
  }

  // Where the person is (last seen, else default room) and the leg there.
  void find_person() {
    Job& j = *job;
    auto s = kb::api::person_location(e, j.person);
    if (!s) {
      decide(j.task, "unserved", j.task + ": " + j.person + " was never seen and has no default room; cannot serve it");
      outcome(j.task, j.start, "unserved");
      job.reset();
      mode = Mode::Idle;
      return;
    }
    j.where = s->room;
    const Value& how = s->how;
    const std::string how_text =
        how.is_atom() ? "default room" : "seen at " + local_clock(how.args().at(0).as_double());
    const Location l = here();
    decide(j.task, "locate", j.task + ": " + j.person + " is in " + j.where + " (" + how_text + "); the robot is in " + describe(l),
           {{"person", j.person}, {"room", j.where}, {"how", how.is_atom() ? "default" : "seen"}, {"robot", l.node}});
    if (l.node == j.where) {
      arrive_person();
    } else {
      warn_guide_leg();
      start_leg(Phase::ToPerson, l.node, j.where);
    }
  }

  // Before going to the person: say if the way on from there is blocked.
  void warn_guide_leg() {
    const Job& j = *job;
    const Value leg = leg_route(j.where, j.room);
    if (leg.functor() == "route") return;
    decide(j.task, "report", j.task + ": the way on from " + j.where + " to " + j.room + " is " + blocked_text(leg) +
                                 "; going to " + j.person + " first",
           {{"from", j.where}, {"to", j.room}, {"blocked", leg_json(leg)}});
  }

  Value leg_route(const std::string& from, const std::string& to) {
    auto leg = kb::api::leg_route(e, from, to, script.policies);
    if (!leg) throw kb::Error("leg_route/4 gave no leg from " + from + " to " + to);  // it is det
    return *leg;
  }

  static std::string blocked_text(const Value& leg) {
    if (leg.functor() == "blocked") {
      const auto doors = leg.args().at(0).as_atoms();
      return "blocked by " + join(doors, ", ");
    }
    if (leg.functor() == "hazard_blocked")
      return "blocked by hazards to avoid: " + join(leg.args().at(0).as_atoms(), ", ");
    return "not connected, even with every door open";
  }

  static json leg_json(const Value& leg) {
    if (leg.functor() == "blocked") return {{"doors", leg.args().at(0).as_atoms()}};
    if (leg.functor() == "hazard_blocked") return {{"hazards", leg.args().at(0).as_atoms()}};
    return {{"disconnected", true}};
  }

  // Plans the leg from `from` to `to` and starts driving it, or waits.
  void start_leg(Phase phase, const std::string& from, const std::string& to) {
    Job& j = *job;
    j.phase = phase;
    j.from = from;
    j.to = to;
    close_trail();
    const Value leg = leg_route(from, to);
    if (leg.functor() != "route") {
      base.stop();
      j.path.clear();
      if (leg.functor() == "disconnected") {
        decide(j.task, "unserved", j.task + ": " + from + " and " + to + " are not connected, even with every door open; cannot serve it");
        outcome(j.task, j.start, "unserved");
        job.reset();
        mode = Mode::Idle;
        return;
      }
      mode = Mode::Waiting;
      ++summary.waits;
      waiting_for = leg.functor() == "blocked" ? "a door to open" : "a hazard to be cleared";
      const std::string ask = leg.functor() == "blocked"
                                  ? "please open " + join(leg.args().at(0).as_atoms(), ", ")
                                  : "please clear " + join(leg.args().at(0).as_atoms(), ", ");
      decide(j.task, "wait", j.task + ": no route from " + from + " to " + to + ": " + blocked_text(leg) +
                                 "; waiting (" + ask + ")",
             {{"from", from}, {"to", to}, {"blocked", leg_json(leg)}});
      return;
    }
    const kb::api::Route route = kb::api::Route::from_leg(leg);
    const auto& path = route.path;
    for (const kb::api::RoutePenalty& p : route.penalties) {
      if (p.kind != kb::api::RoutePenalty::Kind::Hazard) continue;
      const double pen = p.cost.as_double();
      decide(p.hazard, "pass_hazard",
             "hazard " + p.hazard + " (" + p.hazard_kind + ") in " + p.node +
                 (pen > 0 ? ": the rules say pass it, at a penalty of " + cost_text(pen)
                          : ": the robot is in that room already, so it leaves it by the route"),
             {{"hazard", p.hazard}, {"kind", p.hazard_kind}, {"room", p.node}, {"penalty", pen}});
    }
    j.path = path;
    json detail{{"leg", phase == Phase::ToPerson ? "to_person" : "guide"}};
    const json whole = route_json(from, to, route);
    for (const auto& [k, v] : whole.items()) detail[k] = v;
    emit("route", j.task,
         std::string(phase == Phase::ToPerson ? "to " + j.person : "guide " + j.person) + ": " + join(path, " > ") +
             " (cost " + cost_text(route.cost.as_double()) + ", " + std::to_string(path.size() - 1) + " steps)",
         std::move(detail));
    auto poses_of = kb::api::path_poses(e, path);
    if (!poses_of) throw kb::Error("path_poses/2 gave no poses for " + join(path, " > "));
    std::vector<Target> targets;
    std::vector<std::string> texts;
    for (const Value& p : poses_of->as_list()) {
      const auto& a = p.args();
      Target t{a[0].as_atom(), {a[1].as_double(), a[2].as_double(), a[3].as_double()}};
      texts.push_back(t.node + " " + pose_text(t.pose));
      targets.push_back(std::move(t));
    }
    emit("waypoints", j.task, join(texts, ", "), waypoints_json(from, to, targets));
    // Already on the way from the first waypoint to the second (standing on
    // it, or between the two after a re-plan): go straight on to the second.
    while (targets.size() >= 2 && on_segment(base.pose(), targets[0].pose, targets[1].pose)) targets.erase(targets.begin());
    if (opt.keep_trails) summary.trails.push_back({from, to, {base.pose()}});
    base.follow(std::move(targets));
    mode = phase == Phase::ToPerson ? Mode::ToPerson : Mode::Guiding;
    if (base.idle()) arrive();
  }

  void close_trail() {
    if (!summary.trails.empty()) {
      auto& poses = summary.trails.back().poses;
      const Pose& p = base.pose();
      if (poses.empty() || poses.back().x != p.x || poses.back().y != p.y) poses.push_back(p);
    }
  }

  void replan(const std::string& why) {
    Job& j = *job;
    const Location l = here();
    ++summary.replans;
    decide(j.task, "replan", j.task + ": " + why + "; re-plan from " + describe(l),
           {{"why", why}, {"robot", l.node}, {"how", describe(l)}, {"pose", pose_json(base.pose())}});
    if (j.phase == Phase::ToPerson && l.node == j.where) {
      base.stop();
      arrive_person();
      return;
    }
    start_leg(j.phase, l.node, j.phase == Phase::ToPerson ? j.where : j.room);
  }

  // --- motion ----------------------------------------------------------------

  void move() {
    const double dt = opt.tick_s;
    for (const Target& r : base.step(dt)) {
      if (!summary.trails.empty()) summary.trails.back().poses.push_back(base.pose());
      emit("reached", r.node, r.node + " " + pose_text(r.pose),
           {{"node", r.node}, {"pose", pose_json(r.pose)}});
    }
    if (base.idle()) arrive();
  }

  void arrive() {
    if (job->phase == Phase::ToPerson) arrive_person();
    else arrive_room();
  }

  void arrive_person() {
    Job& j = *job;
    if (j.where == j.room) {
      decide(j.task, "found", j.task + ": with " + j.person + ", who is in " + j.room + " already",
             {{"person", j.person}, {"room", j.where}});
      j.phase = Phase::Guide;
      return arrive_room();
    }
    decide(j.task, "found", j.task + ": with " + j.person + " in " + j.where + "; guiding them to " + j.room,
           {{"person", j.person}, {"room", j.where}});
    start_leg(Phase::Guide, j.where, j.room);
  }

  void arrive_room() {
    Job& j = *job;
    close_trail();
    kb.record_sighting({j.person, j.room, clock.now(), opt.source});
    mode = Mode::AtTask;
    decide(j.task, "arrived", j.task + ": " + j.person + " is in " + j.room + "; " + j.activity + " can begin",
           {{"person", j.person}, {"room", j.room}});
  }

  // --- events ------------------------------------------------------------------

  void apply_events(double t) {
    while (next_event < script.events.size() && script.events[next_event].time <= t) {
      const ScriptEvent& ev = script.events[next_event++];
      ++summary.events;
      apply(ev, t);
    }
  }

  bool ahead(const std::string& node) const {
    for (const auto& tg : base.remaining())
      if (tg.node == node) return true;
    return false;
  }

  bool moving() const { return mode == Mode::ToPerson || mode == Mode::Guiding; }

  // --- reactions: to the script's events and to changes made by others ---

  void door_changed(const std::string& door, bool closed) {
    if (!job) return;
    if (closed && moving() && ahead(door)) return replan(door + " closed on the way ahead");
    if (closed && mode == Mode::ToPerson) return warn_guide_leg();
    if (!closed && mode == Mode::Waiting) return replan(door + " opened");
  }

  void hazard_added(const std::string& id, const std::string& kind, const std::string& room) {
    if (!job) return;
    auto r = kb::api::hazard_response(e, kind, script.policies);
    if (!r) throw kb::Error("hazard_response/3 gave no response for " + kind);  // it is det
    const Value resp = *r;
    const std::string rule = resp.is_atom() ? "avoid it" : "pass it at a penalty of " + cost_text(resp.args()[0].as_double());
    if (moving() && ahead(room))
      return replan("hazard " + id + " (" + kind + ") in " + room + " on the route ahead; the rules say " + rule);
    if (mode == Mode::ToPerson) return warn_guide_leg();
  }

  void hazard_cleared(const std::string& id) {
    if (job && mode == Mode::Waiting) return replan("hazard " + id + " cleared");
  }

  // ControllerOptions::follow_changes: what the engine believes now, taken
  // as known without reacting (at the start of the run).
  void know_changes() {
    doors_known.clear();
    for (const auto& d : kb::api::door_states(e)) doors_known[d.door] = d.state;
    hazards_known.clear();
    for (const auto& h : kb::api::observed_hazards(e)) hazards_known.insert(h.id);
  }

  // Changes others made since the last tick, each reacted to as the
  // script's event of its kind. A door counts as closed or opened (from
  // closed); open and unknown are alike to a route that is under way. A
  // change undone within one tick goes unseen, as it changed nothing.
  void follow_changes() {
    for (const auto& d : kb::api::door_states(e)) {
      std::string& known = doors_known[d.door];
      if (known == d.state) continue;
      const bool closed = d.state == "closed", opened = known == "closed";
      known = d.state;
      if (!closed && !opened) continue;
      emit("event", d.door, d.door + (closed ? " closed" : " opened") + " (by " + d.source + ", outside the run)",
           {{"event", closed ? "door_closed" : "door_opened"}, {"door", d.door}, {"source", d.source}, {"outside", true}});
      door_changed(d.door, closed);
    }
    std::set<std::string> now_known;
    for (const auto& h : kb::api::observed_hazards(e)) {
      now_known.insert(h.id);
      if (hazards_known.count(h.id)) continue;
      emit("event", h.id, "hazard " + h.id + " (" + h.kind + ") in " + h.room + " (reported from outside the run)",
           {{"event", "hazard"}, {"hazard", h.id}, {"kind", h.kind}, {"room", h.room}, {"outside", true}});
      hazard_added(h.id, h.kind, h.room);
    }
    for (const std::string& id : std::set(hazards_known)) {
      if (now_known.count(id)) continue;
      emit("event", id, "hazard " + id + " cleared (from outside the run)", {{"event", "hazard_cleared"}, {"hazard", id}, {"outside", true}});
      hazard_cleared(id);
    }
    hazards_known = std::move(now_known);
  }

  void apply(const ScriptEvent& ev, double t) {
    const auto& a = ev.term.args();
    const std::string src = "script";
    json d{{"event", ev.kind}, {"line", ev.line}};
    if (ev.kind == "door_closed" || ev.kind == "door_opened") {
      const std::string door = a.at(0).as_atom();
      const bool closed = ev.kind == "door_closed";
      kb.set_door_state(door, closed ? "closed" : "open", src, t);
      doors_known[door] = closed ? "closed" : "open";
      d["door"] = door;
      emit("event", door, door + (closed ? " closed" : " opened"), d);
      return door_changed(door, closed);
    }
    if (ev.kind == "person_seen") {
      const std::string person = a.at(0).as_atom(), room = a.at(1).as_atom();
      kb.record_sighting({person, room, t, src});
      d["person"] = person;
      d["room"] = room;
      emit("event", person, person + " seen in " + room, d);
      if (!job || job->person != person) return;
      Job& j = *job;
      if (mode == Mode::ToPerson || (mode == Mode::Waiting && j.phase == Phase::ToPerson)) {
        if (room == j.where) return;
        j.where = room;
        return replan(person + " is now in " + room);
      }
      // Guiding, waiting on the way, or at the task: the person was with the robot.
      const std::string with = mode == Mode::AtTask ? j.room : here().node;
      if (room == with) return;
      j.where = room;
      j.phase = Phase::ToPerson;
      mode = Mode::ToPerson;
      return replan(person + " is in " + room + ", not with the robot: go back to them");
    }
    if (ev.kind == "hazard") {
      const std::string id = name_of(a.at(0)), kind = name_of(a.at(1)), room = a.at(2).as_atom();
      // The script checked the shape when it was read (task_script.pl).
      const kb::HazardShape shape = kb::shape_from_term(a.at(3));
      kb.add_hazard({id, kind, room, shape, 1.0, src, t});
      hazards_known.insert(id);
      d["hazard"] = id;
      d["kind"] = kind;
      d["room"] = room;
      d.update(kb::shape_to_json<json>(shape));  // the hazard's one shape form (hazard_shape_json.hpp)
      emit("event", id, "hazard " + id + " (" + kind + ") in " + room, d);
      return hazard_added(id, kind, room);
    }
    if (ev.kind == "hazard_cleared") {
      const std::string id = name_of(a.at(0));
      const bool had = kb.remove_hazard(id, src, t) != 0;
      hazards_known.erase(id);
      d["hazard"] = id;
      emit("event", id, "hazard " + id + (had ? " cleared" : " cleared (it was not known)"), d);
      return hazard_cleared(id);
    }
    if (ev.kind == "task_done") {
      const std::string task = a.at(0).as_atom();
      d["task"] = task;
      emit("event", task, task + " done", d);
      if (job && job->task == task) {
        const bool there = mode == Mode::AtTask;
        base.stop();
        close_trail();
        decide(task, "done", task + ": done" + (there ? "" : " (before the robot brought " + job->person + ")"),
               {{"with_robot", there}});
        outcome(task, job->start, "done");
        job.reset();
        mode = Mode::Idle;
        return;
      }
      const auto now_due = due(t);
      auto occ = occurrence(task, t);
      if (occ && !finished.count({task, occ->first}) && std::count(now_due.begin(), now_due.end(), task)) {
        decide(task, "done", task + ": done without the robot; it will not be served", {{"with_robot", false}});
        outcome(task, occ->first, "done");
      }
      return;
    }
  }
};

Controller::Controller(kb::KnowledgeBase& kb, Clock& clock, Script script, TimelineSink& sink,
                       ControllerOptions options)
    : impl_(std::make_unique<Impl>(kb, clock, std::move(script), sink, std::move(options))) {}

Controller::~Controller() = default;

RunSummary Controller::run() { return impl_->run(); }

}  // namespace hestia::controller
