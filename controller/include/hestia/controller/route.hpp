// A route's one JSON form, and how it reads in text.
//
// kb::api::route (routing:route/4) finds the route and breaks its cost
// down: unknown doors and observed hazards passed. route_json() is the
// route object of every output that shows a route: `hestia route --json`,
// the console's route, `hestia plan`'s "route" field, `hestia run`'s route
// entries (and, later, the service), so they cannot drift apart.
//
// Contract: costs are in the facts' cost units (the thesis: 100 per edge),
// integers when the rules gave integers. Nothing here throws but
// std::bad_alloc. Pure functions: call them from any thread.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hestia/controller/sim_base.hpp"
#include "hestia/kb/api.hpp"

namespace hestia::controller {

// {"from","to","path","actions","directions","cost","distance",
//  "penalties":[{"kind":"unknown_door","node":"door_two","cost":100},
//               {"kind":"hazard","node":"corridor","hazard":"basket",
//                "hazard_kind":"obstacle","cost":200}]}
// ("penalties":[] when there are none; distance = cost less penalties).
nlohmann::ordered_json route_json(const std::string& from, const std::string& to, const kb::api::Route& route);
nlohmann::ordered_json penalty_json(const kb::api::RoutePenalty& penalty);

// The poses a base drives to along a route, in their one JSON form
// (`hestia waypoints --json`, `hestia run`'s waypoints entries):
// {"from","to","frame_id":"map","poses":[{"node","x","y","yaw",
//  "orientation":{"x":0,"y":0,"z","w"}}]}: metres and radians in the map
// frame, the orientation the quaternion of the yaw (REP-103).
nlohmann::ordered_json waypoints_json(const std::string& from, const std::string& to,
                                      const std::vector<Target>& poses);

// "100 for door_two, whose state is unknown", "200 for the hazard basket
// (obstacle) in corridor"; `at_start` adds ", where the route starts".
std::string penalty_text(const kb::api::RoutePenalty& penalty, bool at_start = false);
// "cost 800: 700 distance + 100 for door_two, whose state is unknown";
// "cost 700" when there are no penalties.
std::string route_cost_text(const std::string& from, const kb::api::Route& route);

// A cost as people read it: 700, or 700.5.
std::string cost_number_text(const kb::Value& v);

}  // namespace hestia::controller
