// The answers several surfaces give to the same question (internal to the
// `hestia` application): each builds its JSON once, for the CLI's --json
// and the service's endpoints (docs/json.md, docs/serve.md), so the two
// cannot drift apart.
//
// Thread safety: as kb::KnowledgeBase and kb::Engine (any thread).
// Errors: what the knowledge base throws, and the CommandErrors named below.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "command.hpp"
#include "hestia/controller/sim_base.hpp"
#include "hestia/kb/engine.hpp"
#include "hestia/kb/knowledge_base.hpp"
#include "hestia/kb/value.hpp"

namespace hestia::controller {

// The poses along the route from `from` to `to` (api:route_poses/3), for
// waypoints_json() (route.hpp) or the YAML of `hestia waypoints`. Throws
// NoAnswer "no_route" {"from","to"} when there is none, and what the engine
// throws for an unknown node or one without a waypoint.
std::vector<Target> route_targets(kb::Engine& e, const std::string& from, const std::string& to);

// What `hestia hazards --json` prints: every marked hazard (status
// "marked"), then every observed one in the store with "age_s", "status"
// (live, expired, not_loaded, or removed when `expire` removed it) and
// "expires_in_s". `ttl` (seconds) overrides hazard_ttl/2. `expire` writes:
// the knowledge base must be writable then.
json hazards_json(kb::KnowledgeBase& kb, double now, std::optional<double> ttl, bool expire);

// What `hestia log --json` prints: [{"seq","time","kind","subject","detail"}],
// at most `limit` events at or after `since` (epoch seconds); [] without a store.
json log_json(const kb::StateStore* store, double since, std::size_t limit);

// The solutions of a read-only goal, each its bindings in order, at most
// `max_solutions` of them (`truncated` says the goal had more). Runs under
// `limits`; a Prolog error is rethrown as LimitedGoalError, whose report
// names the limit that stopped it.
struct QuerySolutions {
  std::vector<std::vector<std::pair<std::string, kb::Value>>> rows;
  bool truncated = false;
  // What `hestia query --json` prints: [{"Var": value, ...}] (json_value.hpp).
  json to_json() const;
};
// The limits of `hestia query` (its defaults) and of POST /api/v1/query.
inline constexpr double kQuerySeconds = 2.0;
inline constexpr std::int64_t kQueryInferences = 10'000'000;
inline constexpr std::size_t kQueryMaxSolutions = 1000;
QuerySolutions run_query(kb::Engine& e, const std::string& goal, const kb::QueryLimits& limits,
                         std::size_t max_solutions);

// Each person's display name: the enrolled name, then the facts' person/2.
std::map<std::string, std::string> display_names(kb::KnowledgeBase& kb);

// What `hestia people list --json` prints: [{"person","name","samples",
// "extractors","enrolled","room"}]. Without `biometric` (a viewer of the
// service) the fields about a person's face samples ("samples",
// "extractors") are left out.
json people_json(kb::KnowledgeBase& kb, bool biometric = true);

// Today's schedule for GET /api/v1/tasks: the day of `now` (epoch seconds)
// in the house's time zone (api::house_zone), {"date":"YYYY-MM-DD" (local),
// "zone","now":iso,"tasks":[{"task","person","activity","room","start",
// "end","status"}]}, every occurrence of every task/5 whose window
// (tasks:task_window/4) starts that day, by start. status: what the
// controller's last decision on the task up to `now` says, from the event
// log (an occurrence's decisions: from the previous one's end, or the
// day's start, to the next one's start): "serving"
// (it went to serve it), "done", "missed", "unserved" or "unfinished";
// without one, by the clock: "upcoming" (now < start), "due" (start <= now
// < end) or "ended". Reads the state store's events of that day (none
// without a store). Throws what the engine and the store throw.
json tasks_json(kb::KnowledgeBase& kb, double now);

// The diagnostics as `hestia check --json` prints them: [diagnostic_json()].
json diagnostics_json(const std::vector<kb::Diagnostic>& diags);

}  // namespace hestia::controller
