// A route as the knowledge base answers it (internal to the `hestia`
// application): route, plan, the console and run share it.
#pragma once

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <optional>
#include <vector>

#include "hestia/controller/route.hpp"
#include "hestia/kb/api.hpp"
#include "hestia/kb/engine.hpp"
#include "hestia/kb/value.hpp"

namespace hestia::controller {

using json = nlohmann::ordered_json;

// The knowledge base's answer to "a route from `from` to `to`": the route,
// or, when there is none, the smallest set of doors whose opening would
// give one. One piece serves `hestia route`, `hestia plan` and the console.
struct RouteAnswer {
  std::string from, to;
  bool found = false;
  kb::api::Route route;                 // when found, with its cost's breakdown
  std::vector<std::string> blocked_by;  // when not found
  // When not found only because of observed hazards to avoid on the way
  // (route_hazard_blockers/4): those hazards, blocked_by then [].
  std::vector<kb::HazardRecord> hazards;

  // route_json() (what `hestia route --json` prints), or the one no-route
  // object of the CLI and the service (GET /api/v1/route's 422):
  // {"error":"no_route","message":no_route_text(),"from","to","blocked_by"},
  // with "hazards":[{"id","kind","room"}] when hazards are why.
  json to_json() const;
  // no_route_message() with the advice of `hestia route`: "; opening it
  // (them) gives a route" after the doors.
  std::string no_route_text() const;
  // "no route from A to B: blocked by door D", "...: blocked by the hazard
  // H (spill) in corridor, which routes avoid" or "...: they are not
  // connected, even with every door open". `advice` follows a list of doors.
  std::string no_route_message(const std::string& advice) const;
  // "A -> B: cost C, N steps", one numbered line per step and, when the
  // cost has penalties, its breakdown (route_cost_text()).
  void print_steps(std::ostream& out) const;
};

// Asks route/4 (and route_blockers/4 when there is no route) with Options,
// a list of route options as Values. Throws kb::PrologError (unknown names).
RouteAnswer find_route(kb::Engine& engine, const std::string& from, const std::string& to,
                       const kb::Value& options = kb::Value::list({}));

// Names as a Prolog list of atoms ([door_one, door_two]).
kb::Value atom_list(const std::vector<std::string>& names);

// The options of route/4 that `hestia route` and GET /api/v1/route take:
// closed(Doors), unknown_doors(allow|forbid), then avoid(Nodes) if any and
// unknown_door_penalty(P) if given, as one list for find_route().
kb::Value route_options(const std::vector<std::string>& closed, const std::string& unknown_doors,
                        const std::vector<std::string>& avoid, std::optional<double> unknown_door_penalty = {});

// What the robot does for a Table 4.1 action: cd, fc.
std::string action_phrase(const std::string& action);

}  // namespace hestia::controller
