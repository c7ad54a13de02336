// The metric plan shared by `hestia plan` and GET /api/v1/plan: see plan_answer.hpp.
#include "plan_answer.hpp"

#include <ostream>
#include <stdexcept>

#include "house_picture.hpp"

namespace hestia::controller {

namespace nav = hestia::navigation;

json PlanAnswer::to_json() const {
  if (!route.found) return route.to_json();
  json segs = json::array();
  for (const auto& s : segments) {
    json poses = json::array();
    for (const auto& p : s.poses) poses.push_back({{"x", p.x}, {"y", p.y}, {"yaw", p.yaw}});
    segs.push_back({{"from", s.from}, {"to", s.to}, {"passed", s.passed}, {"poses", poses},
                    {"length_m", s.length_m}, {"planning_ms", s.planning_ms}});
  }
  return {{"route", route.to_json()}, {"segments", segs}, {"length_m", length_m}, {"planning_ms", planning_ms}};
}

PlanAnswer plan_answer(kb::Engine& e, const PlanRequest& r, const std::function<const nav::OccupancyMap&()>& map,
                       std::ostream& warn) {
  PlanAnswer a;
  a.route = find_route(e, r.from, r.to);
  if (!a.route.found) return a;
  const std::vector<std::string>& path = a.route.route.path;
  std::vector<nav::Waypoint> waypoints;
  for (std::size_t i = 0; i < path.size(); ++i) {
    auto w = waypoint_of(e, path[i]);
    if (w) {
      waypoints.push_back(*w);
    } else if (i == 0 || i + 1 == path.size()) {
      throw InputError("no_waypoint", "node " + path[i] + " has no waypoint",
                       "add waypoint(" + path[i] + ", X, Y, Yaw) to the facts", {{"node", path[i]}});
    } else {
      warn << "hestia: warning: node " << path[i] << " has no waypoint; the path goes straight past it\n";
    }
  }
  const nav::OccupancyMap& grid = map();
  a.scene = scene_of(warn, e);
  // A room the route only crosses (not its start or goal) is a way through,
  // not a place to visit: the path goes straight from door to door when
  // that is free, instead of detouring to the room's centre waypoint.
  for (std::size_t i = 1; i + 1 < waypoints.size(); ++i)
    for (const auto& n : a.scene.nodes)
      if (n.name == waypoints[i].node && n.kind == nav::SceneNode::Kind::Room) waypoints[i].pass_through = true;
  nav::PlanOptions opt;
  opt.robot_radius = r.robot_radius;
  opt.unknown_is_free = r.unknown_free;
  opt.time_budget_s = r.time_budget;
  opt.attempts = r.attempts;
  try {
    a.segments = nav::plan_route(grid, waypoints, a.scene.hazards, opt);
  } catch (const nav::BlockedWaypointError& be) {
    throw InputError("waypoint_blocked", be.what(), {}, {{"node", be.node()}, {"reason", be.reason()}});
  } catch (const nav::NoPathError& ne) {
    throw InputError("no_path", ne.what(), {}, {{"from", ne.from()}, {"to", ne.to()}});
  } catch (const std::invalid_argument& ie) {
    throw UsageError(ie.what());
  }
  for (const auto& s : a.segments) {
    a.length_m += s.length_m;
    a.planning_ms += s.planning_ms;
  }
  return a;
}

}  // namespace hestia::controller
