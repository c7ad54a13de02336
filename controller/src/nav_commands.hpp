// hestia plan | map: metric paths along a route, and pictures of the house
// (internal to hestia::controller). The knowledge base is read here and
// handed to hestia::navigation as plain structs.
#pragma once

#include "cli_fwd.hpp"
#include <array>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "command.hpp"
#include "map_octomap_cli.hpp"
#include "map_rooms_cli.hpp"

namespace hestia::controller {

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
int cmd_plan(const PlanArgs& a, std::ostream& out, std::ostream& err);

struct MapArgs {
  KbOptions kb;
  std::string map;  // empty: the facts' map/1, else the house on a blank canvas
  std::string png;  // required unless a subcommand runs
  // hestia map rooms | octomap ...: set by add_map_subcommand, run by cmd_map.
  MapRoomsArgs rooms;
  CLI::App* rooms_cmd = nullptr;
  MapOctomapArgs octomap;
  CLI::App* octomap_cmd = nullptr;
};
int cmd_map(const MapArgs& a, std::ostream& out, std::ostream& err);

// A path the robot drove, for pictures: poses (x, y, yaw) in metres and
// radians, map frame.
struct DrivenPath {
  std::string from, to;
  std::vector<std::array<double, 3>> poses;
};

// Draws the house (the facts' map/1, else a blank canvas) with doors by
// state, hazards and `paths` into `png`, as `hestia map` does. Returns the
// picture's width and height in pixels; errors are reported through `c`.
std::pair<int, int> draw_house(Command& c, const std::vector<DrivenPath>& paths, const std::string& png);

// Register the subcommands on `app`, binding their options to `a`.
CLI::App* add_plan_subcommand(CLI::App& app, PlanArgs& a);
CLI::App* add_map_subcommand(CLI::App& app, MapArgs& a);

}  // namespace hestia::controller
