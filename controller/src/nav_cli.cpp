// Registration of hestia plan | map. Kept apart from nav_commands.cpp so
// that the light `hestia` binary can offer these commands (and their
// --help) without linking hestia::navigation: see heavy.hpp.
#include <CLI/CLI.hpp>
#include "nav_commands.hpp"

namespace hestia::controller {

CLI::App* add_plan_subcommand(CLI::App& app, PlanArgs& a) {
  auto* cmd = app.add_subcommand("plan", "Metric path along the route between two nodes, over an occupancy map");
  cmd->add_option("FROM", a.from, "start node, e.g. kitchen")->required();
  cmd->add_option("TO", a.to, "goal node, e.g. bedroom")->required();
  cmd->add_option("--map", a.map, "occupancy map: a ROS map_server YAML (image, resolution, origin); default: the facts' map/1");
  cmd->add_option("--png", a.png, "also draw the map, the route graph and the path into this PNG");
  cmd->add_option("--robot-radius", a.robot_radius, "metres the robot's centre keeps from obstacles and hazards")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("--unknown-free", a.unknown_free, "plan through unknown map cells (default: they are obstacles)");
  cmd->add_option("--attempts", a.attempts,
                  "RRTConnect runs per segment, the shortest kept (8: fewer detours, ~10x the time)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--time-budget", a.time_budget, "seconds the planner may spend per segment")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  add_kb_options(cmd, a.kb);
  cmd->footer(
      "Exit code 1 also for a waypoint on an obstacle or hazard (naming the node) and a segment without a\n"
      "path (naming it); 2 when there is no route.\n"
      "Example: hestia plan bedroom kitchen --facts examples/aws_small_house/house.pl --png plan.png --json");
  return cmd;
}

CLI::App* add_map_subcommand(CLI::App& app, MapArgs& a) {
  auto* cmd = app.add_subcommand(
      "map", "Draw the house: map, rooms, doors by state, hazards, connections; `map rooms`: propose rooms; "
             "`map octomap`: maps from point clouds");
  cmd->add_option("--png", a.png, "the PNG to write (required when drawing the house)");
  cmd->add_option("--map", a.map, "occupancy map (map_server YAML); default: the facts' map/1, else a blank canvas");
  add_kb_options(cmd, a.kb);
  cmd->require_subcommand(0, 1);
  a.rooms_cmd = add_map_rooms_subcommand(*cmd, a.rooms);
  a.octomap_cmd = add_map_octomap_subcommand(*cmd, a.octomap);
  cmd->footer("Example: hestia map --png house.png --facts examples/aws_small_house/house.pl\n"
              "         hestia map rooms MAP.yaml --out draft.pl --png rooms.png\n"
              "         hestia map octomap scan.pcd --pose 0,0,1.1,-1.5708,0,-1.5708 --project map.yaml");
  return cmd;
}

}  // namespace hestia::controller
