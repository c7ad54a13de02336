#include <CLI/CLI.hpp>
#include "map_octomap_cli.hpp"

namespace hestia::controller {

CLI::App* add_map_octomap_subcommand(CLI::App& map, MapOctomapArgs& a) {
  auto* cmd = map.add_subcommand(
      "octomap", "Build a 3D OctoMap from point clouds (PCD), save it (.bt), project a 2D map over a height band");
  cmd->add_option("CLOUD", a.clouds, "PCD point clouds, each inserted from its sensor pose");
  cmd->add_option("--pose", a.poses,
                  "x,y,z,roll,pitch,yaw of the cloud's frame in the map frame (metres, radians); once for "
                  "every cloud, or once per cloud in order. A camera optical frame looking along x from 1 m "
                  "up: 0,0,1,-1.5708,0,-1.5708");
  cmd->add_option("--in", a.in, "start from this OctoMap (.bt) instead of an empty map");
  cmd->add_option("--resolution", a.resolution, "metres per voxel of a new map")
      ->check(CLI::Range(0.001, 10.0))
      ->capture_default_str();
  cmd->add_option("--max-range", a.max_range, "metres: longer beams are cut there and mark no obstacle; 0: none")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--out", a.out, "write the OctoMap here (.bt, binary OctoMap)");
  cmd->add_option("--project", a.project,
                  "write the 2D occupancy grid over the height band as a map_server YAML (+ PGM beside it), "
                  "for hestia plan --map");
  cmd->add_option("--band", a.band, "z_min,z_max in metres: the robot's height band for --project")
      ->capture_default_str();
  cmd->add_flag("--json", a.json, "print the result as one JSON object");
  cmd->footer(
      "Exit code 1 for a missing or unreadable file, a bad pose or band.\n"
      "Example: hestia map octomap scan.pcd --pose 0,0,1.1,-1.5708,0,-1.5708 --out house.bt \\\n"
      "           --project house.yaml --band 0.1,1.2\n"
      "         hestia map octomap --in house.bt --project house.yaml");
  return cmd;
}

}  // namespace hestia::controller
