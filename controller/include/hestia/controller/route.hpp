// A route as the rules answer it, and its one JSON form.
//
// routing:route/4 finds the route and breaks its cost down (the option
// penalties/1: unknown doors, observed hazards passed). Route holds that
// answer; to_json() is the route object of every output that shows a
// route: `hestia route --json`, the console's route, `hestia plan`'s
// "route" field, `hestia run`'s route entries (and, later, the service).
//
// Contract
// - Costs are in the house's own unit (the thesis: 100 per edge), kept as
//   the rules gave them: integers when the sum is whole, floats otherwise.
// - ask_route() asks the engine; it throws kb::PrologError for what the
//   rules reject (an unknown node or option) and nothing else of its own.
// - A Route is a plain value: copy it, read it from any thread.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hestia/kb/engine.hpp"
#include "hestia/kb/value.hpp"

namespace hestia::controller {

// One part of a route's cost that is not distance.
struct RoutePenalty {
  std::string kind;         // "unknown_door" or "hazard"
  std::string node;         // the door, or the node the hazard is at
  kb::Value cost;           // a number
  std::string hazard;       // kind == "hazard": its id
  std::string hazard_kind;  // kind == "hazard": e.g. obstacle

  // {"kind","node","cost"} and, for a hazard, "hazard" and "hazard_kind".
  nlohmann::ordered_json to_json() const;
  // "100 for door_two, whose state is unknown" or "200 for the hazard
  // basket (obstacle) in corridor", or "0 for the hazard wet (spill) in
  // corridor, where the route starts" when `at_start`.
  std::string text(bool at_start = false) const;
};

struct Route {
  std::string from, to;
  std::vector<std::string> path, actions, directions;  // actions, directions: one per step
  kb::Value cost;                                      // distance plus penalties
  std::vector<RoutePenalty> penalties;                 // in path order

  // From route(Path, Actions, Directions, Cost) and route/4's list of
  // unknown_door(Door, Cost) and hazard(Id, Kind, Node, Cost) terms.
  // Throws std::invalid_argument for terms of any other shape.
  static Route from_terms(std::string from, std::string to, const kb::Value& route, const kb::Value& penalties);

  // The cost less the penalties: an integer when every part is one.
  kb::Value distance() const;
  // {"from","to","path","actions","directions","cost","distance",
  //  "penalties":[...]} ("penalties":[] when there are none).
  nlohmann::ordered_json to_json() const;
  // "cost 800: 700 distance + 100 for door_two, whose state is unknown";
  // "cost 700" when there are no penalties.
  std::string cost_text() const;
};

// Asks routing:route/4 for the route from `from` to `to` with `options`
// (a list of route options as a Value), the breakdown included. nullopt:
// no route. Throws kb::PrologError.
std::optional<Route> ask_route(kb::Engine& engine, const std::string& from, const std::string& to,
                                const kb::Value& options = kb::Value::list({}));

// A cost as people read it: 700, or 700.5.
std::string cost_number_text(const kb::Value& v);

}  // namespace hestia::controller
