// The shared answers: see answers.hpp.
#include "answers.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "hazard_shapes.hpp"
#include "hestia/kb/api.hpp"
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

json tasks_json(kb::Engine& e, double now) {
  const double day = std::floor(now / 86400.0) * 86400.0, next_day = day + 86400.0;
  std::vector<std::pair<double, json>> rows;
  for (const kb::api::TaskFact& t : kb::api::tasks(e)) {
    const std::string& id = t.id;
    // Each occurrence not ended at `at`, from the day's start on.
    double at = day;
    for (int guard = 0; guard < 1440; ++guard) {
      const auto w = kb::api::task_window(e, id, at);
      if (!w || w->first >= next_day || w->second <= at) break;
      if (w->first >= day) {
        const char* status = now < w->first ? "upcoming" : now < w->second ? "due" : "ended";
        rows.push_back({w->first, {{"task", id}, {"person", t.person}, {"activity", to_json(t.activity)},
                                   {"room", t.room}, {"start", iso_time(w->first)},
                                   {"end", iso_time(w->second)}, {"status", status}}});
      }
      at = w->second;
    }
  }
  std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  json tasks = json::array();
  for (auto& [start, j] : rows) tasks.push_back(std::move(j));
  return {{"date", iso_time(day).substr(0, 10)}, {"now", iso_time(now)}, {"tasks", tasks}};
}

json diagnostics_json(const std::vector<kb::Diagnostic>& diags) {
  json list = json::array();
  for (const auto& d : diags) list.push_back(diagnostic_json(d));
  return list;
}

}  // namespace hestia::controller
