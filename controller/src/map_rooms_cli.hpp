// hestia map rooms: rooms, doorways and a draft facts file proposed from an
// occupancy map. Registration only (CLI11, the standard library and
// command.hpp); the command itself is in map_rooms_commands.cpp.
#pragma once

#include "cli_fwd.hpp"
#include <iosfwd>
#include <string>

#include "command.hpp"

namespace hestia::controller {

struct MapRoomsArgs {
  std::string map;  // map_server YAML, required
  std::string out;  // the draft facts file; empty: the draft goes to stdout
  std::string png;  // empty: no picture
  double door_width = 1.6;       // metres
  double min_persistence = 0.2;  // metres
  double min_core_area = 1.0;    // m²
  double min_door_width = 0.4;  // metres
  double small_obstacle = 0.4;  // metres
  bool json = false;
};

// Registers `rooms` under `map` (the `hestia map` subcommand).
CLI::App* add_map_rooms_subcommand(CLI::App& map, MapRoomsArgs& a);
int cmd_map_rooms(const MapRoomsArgs& a, std::ostream& out, std::ostream& err);

}  // namespace hestia::controller
