// The shared answers: see answers.hpp.
#include "answers.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "hazard_shapes.hpp"
#include "hestia/kb/api.hpp"
#include "hestia/kb/knowledge_base.hpp"
#include "hestia/kb/state_store.hpp"
#include "hestia/kb/time_zone.hpp"
#include "json_value.hpp"
#include "state_json.hpp"
#include "time_text.hpp"

namespace hestia::controller {

using kb::Value;

std::vector<Target> route_targets(kb::Engine& e, const std::string& from, const std::string& to) {
  // A node without waypoint/4 is existence_error(waypoint, Node): the
  // boundary reports it as no_waypoint (errors.hpp).
  const std::optional<Value> sol = kb::api::route_poses(e, from, to);
  if (!sol)
    throw NoAnswer("no_route", "no route from " + from + " to " + to,
                   "`hestia route " + from + " " + to + "` tells which doors block it", {{"from", from}, {"to", to}});
  std::vector<Target> targets;
  for (const Value& p : sol->as_list()) {
    const auto& args = p.args();
    targets.push_back({args.at(0).as_atom(), {args.at(1).as_double(), args.at(2).as_double(), args.at(3).as_double()}});
  }
  return targets;
}

json hazards_json(kb::KnowledgeBase& kb, double now, std::optional<double> ttl, bool expire) {
  kb::Engine& e = kb.engine();
  const Value opts = ttl ? Value::list({Value::compound("ttl", {Value::real(*ttl)})}) : Value::list({});
  json list = json::array();
  for (const auto& z : kb::api::marked_hazards(e)) {
    json j = marked_hazard_json(z.id, z.kind, z.room, z.shape);
    j["age_s"] = nullptr;
    j["status"] = "marked";
    j["expires_in_s"] = nullptr;
    list.push_back(j);
  }
  if (const kb::StateStore* store = kb.store()) {
    for (const kb::HazardRecord& h : store->hazards()) {
      json j = observed_hazard_json(h);
      j["age_s"] = now - h.time;
      std::string status = "not_loaded";  // kept in the store, refused by the facts (see warnings)
      json left = nullptr;
      if (const auto st = kb::api::hazard_status(e, h.id, h.time, now, opts)) {
        const Value& v = *st;
        if (v.is_atom()) {
          status = v.as_atom();
        } else {
          status = "live";
          left = v.args().at(0).as_double();
        }
      }
      if (status == "expired" && expire) {
        kb.remove_hazard(h.id, "expiry", now);
        status = "removed";
      }
      j["status"] = status;
      j["expires_in_s"] = left;
      list.push_back(j);
    }
  }
  return list;
}

json log_json(const kb::StateStore* store, double since, std::size_t limit) {
  json list = json::array();
  if (!store) return list;
  for (const kb::Event& ev : store->events(since, limit)) list.push_back(event_json(ev));  // as /events sends it
  return list;
}

json QuerySolutions::to_json() const {
  json answers = json::array();
  for (const auto& row : rows) {
    json obj = json::object();
    for (const auto& [name, value] : row) obj[name] = controller::to_json(value);
    answers.push_back(std::move(obj));
  }
  return answers;
}

QuerySolutions run_query(kb::Engine& e, const std::string& goal, const kb::QueryLimits& limits,
                         std::size_t max_solutions) {
  QuerySolutions s;
  try {
    kb::Query q = e.query(goal, {}, limits);
    while (auto sol = q.next()) {
      s.rows.emplace_back(sol->bindings().begin(), sol->bindings().end());
      if (s.rows.size() >= max_solutions) {
        s.truncated = true;
        break;
      }
    }
  } catch (const kb::PrologError& pe) {
    throw LimitedGoalError(pe, limits);  // its report names the limits that stopped it
  }
  return s;
}

std::map<std::string, std::string> display_names(kb::KnowledgeBase& kb) {
  std::map<std::string, std::string> names;
  if (const kb::StateStore* store = kb.store())
    for (const auto& pr : store->persons()) names[pr.id] = pr.name;
  for (const auto& [id, name] : kb::api::people(kb.engine())) names[id] = name;
  return names;
}

json people_json(kb::KnowledgeBase& kb, bool biometric) {
  json people = json::array();
  if (const kb::StateStore* store = kb.store()) {
    const std::map<std::string, std::string> names = display_names(kb);
    std::map<std::string, std::set<std::string>> extractors;
    if (biometric)
      for (const auto& s : store->person_samples()) extractors[s.person].insert(s.extractor);
    for (const auto& p : store->persons()) {
      json where = nullptr;
      if (auto l = kb::api::person_location(kb.engine(), p.id)) where = l->room;
      json j{{"person", p.id}, {"name", names.at(p.id)}};
      if (biometric) {
        j["samples"] = p.samples;
        j["extractors"] = extractors[p.id];
      }
      j["enrolled"] = iso_time(p.time);
      j["room"] = where;
      people.push_back(std::move(j));
    }
  }
  return people;
}

namespace {

// The controller's decisions on tasks that say where a task stands (the
// scheduler's decide(task, ...)), logged as "decision" events whose subject
// is the task; what GET /api/v1/tasks calls each.
const std::map<std::string, std::string>& task_outcomes() {
  static const std::map<std::string, std::string> m{{"serve", "serving"},     {"done", "done"},
                                                     {"missed", "missed"},    {"unserved", "unserved"},
                                                     {"unfinished", "unfinished"}};
  return m;
}

}  // namespace

json tasks_json(kb::KnowledgeBase& kb, double now) {
  kb::Engine& e = kb.engine();
  const std::string zone = kb::api::house_zone(e);
  const double local_day = std::floor((now + static_cast<double>(kb::utc_offset(zone, now))) / 86400.0) * 86400.0;
  const double day = kb::local_to_utc(zone, local_day), next_day = kb::local_to_utc(zone, local_day + 86400.0);
  // The day's decisions on tasks, by task, in time order.
  std::map<std::string, std::vector<std::pair<double, std::string>>> decided;
  if (const kb::StateStore* store = kb.store())
    for (const kb::Event& ev : store->events(day)) {
      if (ev.kind != "decision" || ev.time >= next_day) continue;
      const json d = json::parse(ev.detail, nullptr, /*allow_exceptions=*/false);
      if (!d.is_object() || !d.contains("decision") || !d["decision"].is_string()) continue;
      const auto o = task_outcomes().find(d["decision"].get<std::string>());
      if (o != task_outcomes().end()) decided[ev.subject].push_back({ev.time, o->second});
    }
  std::vector<std::pair<double, json>> rows;
  for (const kb::api::TaskFact& t : kb::api::tasks(e)) {
    const std::string& id = t.id;
    std::vector<std::pair<double, double>> windows;
    // Each occurrence not ended at `at`, from the day's start on.
    double at = day;
    for (int guard = 0; guard < 1440; ++guard) {
      const auto w = kb::api::task_window(e, id, at);
      if (!w || w->first >= next_day || w->second <= at) break;
      if (w->first >= day) windows.push_back(*w);
      at = w->second;
    }
    for (std::size_t i = 0; i < windows.size(); ++i) {
      const auto [start, end] = windows[i];
      // An occurrence's decisions: from the previous one's end (a reminder
      // sets out before the window opens) to the next one's start.
      const double from = i > 0 ? windows[i - 1].second : day;
      const double until = i + 1 < windows.size() ? windows[i + 1].first : next_day;
      std::string status = now < start ? "upcoming" : now < end ? "due" : "ended";
      for (const auto& [when, what] : decided[id])
        // (now + 0.5 ms: the API shows times to the millisecond, so a
        // `now` copied from the log takes in the event it was copied from.)
        if (when >= from && when < until && when <= now + 0.0005) status = what;
      rows.push_back({start, {{"task", id}, {"person", t.person}, {"activity", to_json(t.activity)},
                              {"room", t.room}, {"start", iso_time(start)}, {"end", iso_time(end)},
                              {"status", status}}});
    }
  }
  std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  json tasks = json::array();
  for (auto& [start, j] : rows) tasks.push_back(std::move(j));
  return {{"date", iso_time(local_day).substr(0, 10)}, {"zone", zone}, {"now", iso_time(now)}, {"tasks", tasks}};
}

json diagnostics_json(const std::vector<kb::Diagnostic>& diags) {
  json list = json::array();
  for (const auto& d : diags) list.push_back(diagnostic_json(d));
  return list;
}

}  // namespace hestia::controller
