// hestia plan: the route from the knowledge base, its waypoints and
// hazards, planned over an occupancy map by hestia::navigation (heavy:
// the run is in hestia-full only, see subcommand.hpp).
#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "command.hpp"
#include "subcommand.hpp"

#if HESTIA_FULL_BINARY
#include <iomanip>
#include <iostream>
#include <stdexcept>

#include "house_picture.hpp"
#include "route_answer.hpp"
#include "text_width.hpp"
#endif

namespace hestia::controller::commands::plan {
namespace {

struct PlanArgs {
  KbOptions kb;
  std::string from, to;
  std::string map;  // map_server YAML; empty: the facts' map/1 (an error if none)
  std::string png;  // empty: no picture
  double robot_radius = 0.25;
  bool unknown_free = false;
  double time_budget = 1.0;  // seconds per segment
  int attempts = 1;          // RRTConnect runs per segment, the shortest kept
};

#if HESTIA_FULL_BINARY
namespace nav = hestia::navigation;

int cmd_plan(const PlanArgs& a, std::ostream& out, std::ostream& err) {
  Command c(a.kb, out, err);
  kb::Engine& e = c.kb().engine();
  const std::string map_file = map_path(e, a.map);
  if (map_file.empty()) throw InputError("no_map", "no map: pass --map MAP.yaml");
  json route;
  std::vector<std::string> path;
  const RouteAnswer r = find_route(e, a.from, a.to);
  if (!r.found) {
    c.err() << "hestia: " << r.no_route_text() << "\n";
    if (c.json_mode()) out << r.to_json().dump() << "\n";
    return kNoAnswer;
  }
  path = r.route.path;
  route = r.to_json();

  std::vector<nav::Waypoint> waypoints;
  for (std::size_t i = 0; i < path.size(); ++i) {
    auto w = waypoint_of(e, path[i]);
    if (w) {
      waypoints.push_back(*w);
    } else if (i == 0 || i + 1 == path.size()) {
      throw InputError("no_waypoint", "node " + path[i] + " has no waypoint",
                       "add waypoint(" + path[i] + ", X, Y, Yaw) to the facts", {{"node", path[i]}});
    } else {
      err << "hestia: warning: node " << path[i] << " has no waypoint; the path goes straight past it\n";
    }
  }
  const nav::OccupancyMap map = load_map(map_file);
  nav::Scene scene = scene_of(c, e);
  // A room the route only crosses (not its start or goal) is a way through,
  // not a place to visit: the path goes straight from door to door when
  // that is free, instead of detouring to the room's centre waypoint.
  for (std::size_t i = 1; i + 1 < waypoints.size(); ++i)
    for (const auto& n : scene.nodes)
      if (n.name == waypoints[i].node && n.kind == nav::SceneNode::Kind::Room) waypoints[i].pass_through = true;
  nav::PlanOptions opt;
  opt.robot_radius = a.robot_radius;
  opt.unknown_is_free = a.unknown_free;
  opt.time_budget_s = a.time_budget;
  opt.attempts = a.attempts;
  std::vector<nav::Segment> segments;
  try {
    segments = nav::plan_route(map, waypoints, scene.hazards, opt);
  } catch (const nav::BlockedWaypointError& be) {
    throw InputError("waypoint_blocked", be.what(), {}, {{"node", be.node()}, {"reason", be.reason()}});
  } catch (const nav::NoPathError& ne) {
    throw InputError("no_path", ne.what(), {}, {{"from", ne.from()}, {"to", ne.to()}});
  } catch (const std::invalid_argument& ie) {
    throw UsageError(ie.what());
  }

  double length = 0, ms = 0;
  json segs = json::array();
  for (const auto& s : segments) {
    length += s.length_m;
    ms += s.planning_ms;
    json poses = json::array();
    for (const auto& p : s.poses) poses.push_back({{"x", p.x}, {"y", p.y}, {"yaw", p.yaw}});
    segs.push_back({{"from", s.from}, {"to", s.to}, {"passed", s.passed}, {"poses", poses},
                    {"length_m", s.length_m}, {"planning_ms", s.planning_ms}});
  }
  int w = 0, h = 0;
  if (!a.png.empty()) {
    scene.segments = segments;
    write_picture(c, map, scene, a.png, w, h);
  }
  if (c.json_mode()) {
    out << json{{"route", route}, {"segments", segs}, {"length_m", length}, {"planning_ms", ms}}.dump() << "\n";
    return kOk;
  }
  out << a.from << " -> " << a.to << ": " << segments.size() << (segments.size() == 1 ? " segment, " : " segments, ")
      << std::fixed << std::setprecision(2) << length << " m (route cost " << route["cost"].dump() << "), planned in "
      << std::setprecision(1) << ms << " ms\n";
  // "from -> to", or "from -> to (past a, b)" when rooms were crossed.
  const auto step = [](const nav::Segment& s) {
    std::string t = s.from + " -> " + s.to;
    for (std::size_t k = 0; k < s.passed.size(); ++k) t += (k ? ", " : " (past ") + s.passed[k];
    return s.passed.empty() ? t : t + ")";
  };
  std::size_t width = 4;
  for (const auto& s : segments) width = std::max(width, display_width(step(s)));
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const auto& s = segments[i];
    out << "  " << std::setw(2) << i + 1 << ". " << pad(step(s), width) << std::setw(8) << std::setprecision(2)
        << s.length_m << " m  " << std::setw(3) << s.poses.size() << " poses\n";
  }
  if (!a.png.empty()) out << "picture: " << a.png << " (" << w << " x " << h << " px)\n";
  return kOk;
}
#endif

}  // namespace

Registered add(CLI::App& cmd) {
  auto a = std::make_shared<PlanArgs>();

  cmd.add_option("FROM", a->from, "start node, e.g. kitchen")->required();
  cmd.add_option("TO", a->to, "goal node, e.g. bedroom")->required();
  cmd.add_option("--map", a->map, "occupancy map: a ROS map_server YAML (image, resolution, origin); default: the facts' map/1");
  cmd.add_option("--png", a->png, "also draw the map, the route graph and the path into this PNG");
  cmd.add_option("--robot-radius", a->robot_radius, "metres the robot's centre keeps from obstacles and hazards")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_flag("--unknown-free", a->unknown_free, "plan through unknown map cells (default: they are obstacles)");
  cmd.add_option("--attempts", a->attempts,
                  "RRTConnect runs per segment, the shortest kept (8: fewer detours, ~10x the time)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd.add_option("--time-budget", a->time_budget, "seconds the planner may spend per segment")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  add_kb_options(&cmd, a->kb);
  cmd.footer(
      "Exit code 1 also for a waypoint on an obstacle or hazard (naming the node) and a segment without a\n"
      "path (naming it); 2 when there is no route.\n"
      "Example: hestia plan bedroom kitchen --facts examples/aws_small_house/house.pl --png plan.png --json");
  return HESTIA_HEAVY_REGISTERED(a, cmd_plan);
}

}  // namespace hestia::controller::commands::plan
