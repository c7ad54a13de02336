// hestia map octomap: a 3D OctoMap from PCD point clouds with sensor poses,
// saved as .bt and projected to a 2D map_server map over the robot's height
// band. Registration only (CLI11, the standard library and command.hpp); the
// command itself is in map_octomap_commands.cpp.
#pragma once

#include "cli_fwd.hpp"
#include <iosfwd>
#include <string>
#include <vector>

#include "command.hpp"

namespace hestia::controller {

struct MapOctomapArgs {
  std::vector<std::string> clouds;  // PCD files
  std::vector<std::string> poses;   // "x,y,z,roll,pitch,yaw": one for all clouds, or one per cloud
  std::string in;                   // .bt to start from
  double resolution = 0.05;         // metres (a new map only)
  double max_range = 4.0;           // metres; <= 0: whole beams
  std::string out;                  // .bt to write
  std::string project;              // map_server YAML to write
  std::string band = "0.1,1.2";     // "z_min,z_max", metres
  bool json = false;
};

// Registers `octomap` under `map` (the `hestia map` subcommand).
CLI::App* add_map_octomap_subcommand(CLI::App& map, MapOctomapArgs& a);
int cmd_map_octomap(const MapOctomapArgs& a, std::ostream& out, std::ostream& err);

}  // namespace hestia::controller
