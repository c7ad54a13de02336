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

#include <optional>

#include "house_picture.hpp"
#include "plan_answer.hpp"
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
  std::optional<nav::OccupancyMap> map;
  const PlanRequest req{a.from, a.to, a.robot_radius, a.unknown_free, a.time_budget, a.attempts};
  PlanAnswer p = plan_answer(e, req, [&]() -> const nav::OccupancyMap& { return map.emplace(load_map(map_file)); },
                             c.err());
  if (!p.route.found) {
    c.err() << "hestia: " << p.route.no_route_text() << "\n";
    if (c.json_mode()) out << p.to_json().dump() << "\n";
    return kNoAnswer;
  }
  const json route = p.route.to_json();
  const std::vector<nav::Segment>& segments = p.segments;
  const double length = p.length_m, ms = p.planning_ms;
  nav::Scene& scene = p.scene;
  int w = 0, h = 0;
  if (!a.png.empty()) {
    scene.segments = segments;
    write_picture(c, *map, scene, a.png, w, h);
  }
  if (c.json_mode()) {
    out << p.to_json().dump() << "\n";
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
