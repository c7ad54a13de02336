// The metric plan of `hestia plan --json` and GET /api/v1/plan (internal to
// the `hestia` application; hestia-full only: hestia::navigation, so OMPL
// and OpenCV). Both ask plan_answer(); each says where the map comes from
// (the CLI loads it per run, the server keeps it loaded).
#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "command.hpp"
#include "hestia/navigation/map.hpp"
#include "hestia/navigation/planner.hpp"
#include "hestia/navigation/render.hpp"
#include "route_answer.hpp"

namespace hestia::controller {

// What `hestia plan` takes (its options of the same names).
struct PlanRequest {
  std::string from, to;
  double robot_radius = 0.25;  // metres
  bool unknown_free = false;
  double time_budget = 1.0;    // seconds per segment (the planner's hard bound for it)
  int attempts = 1;            // RRTConnect runs per segment, the shortest kept
};

struct PlanAnswer {
  RouteAnswer route;                           // !route.found: no route, nothing planned
  std::vector<navigation::Segment> segments;   // when found
  navigation::Scene scene;                     // the house as planned around (for a picture)
  double length_m = 0, planning_ms = 0;        // sums over the segments

  // {"route": route_json, "segments": [{"from","to","passed","poses":[{"x","y","yaw"}],
  // "length_m","planning_ms"}], "length_m", "planning_ms"} when found;
  // else the no-route object (RouteAnswer::to_json()).
  json to_json() const;
};

// The route from the knowledge base, then the metric path along its
// waypoints over the map `map()` gives (asked only when there is a
// route), around the house's hazards. Warnings (a node without a
// waypoint passed straight, a hazard shape it cannot plan around) go to
// `warn`, one "hestia: warning: ..." line each.
// Throws InputError no_waypoint (the route's first or last node has no
// waypoint), waypoint_blocked {node, reason}, no_path {from, to}; UsageError
// for bad options; what find_route throws (kb::PrologError for an unknown
// node) and what `map` throws.
PlanAnswer plan_answer(kb::Engine& e, const PlanRequest& r,
                       const std::function<const navigation::OccupancyMap&()>& map, std::ostream& warn);

}  // namespace hestia::controller
