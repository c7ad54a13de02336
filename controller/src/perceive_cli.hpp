// hestia perceive hazards | door | objects: the CLI registration (CLI11 only;
// the work is in perceive_commands.cpp, which needs PCL through
// hestia::perception).
#pragma once

#include "cli_fwd.hpp"
#include <cstddef>
#include <iosfwd>
#include <string>

#include "command.hpp"

namespace hestia::controller {

// Options of the OGT and SOD (defaults as hestia::perception::OgtParams / SodParams).
struct PerceiveTuning {
  double floor_threshold = 0.03, floor_max_offset = 0.10, floor_max_tilt_deg = 10.0;
  double cluster_tolerance = 0.05, max_height = 2.0, max_range = 8.0;
  std::size_t min_cluster_points = 200;
  int stride = 0;
  double sod_scale = 1.2;
};

struct PerceiveArgs {
  KbOptions kb;
  std::string which;  // hazards | door | objects (set by the parser)
  std::string cloud;
  std::string pose;  // x,y,z,roll,pitch,yaw; empty: the PCD's VIEWPOINT
  bool optical = false;
  bool dry_run = false;
  std::string detections;  // hazards: SOD detections, a JSON file
  bool baseline = false;   // hazards: the plain PCL pipeline
  double ttl = -1;         // hazards: seconds; < 0: hazard_ttl/2
  std::string door;        // door
  std::string frames;      // objects: JSONL
  PerceiveTuning tuning;
};

CLI::App* add_perceive_subcommand(CLI::App& app, PerceiveArgs& a);
int cmd_perceive(const PerceiveArgs& a, std::ostream& out, std::ostream& err);

}  // namespace hestia::controller
