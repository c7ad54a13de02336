#include <CLI/CLI.hpp>
#include "map_rooms_cli.hpp"

namespace hestia::controller {

CLI::App* add_map_rooms_subcommand(CLI::App& map, MapRoomsArgs& a) {
  auto* cmd = map.add_subcommand(
      "rooms", "Propose rooms, doorways and a draft facts file from an occupancy map (names room_1, door_1, ...)");
  cmd->add_option("MAP", a.map, "occupancy map: a ROS map_server YAML")->required();
  cmd->add_option("--out", a.out, "write the draft facts file here (default: print it on stdout)");
  cmd->add_option("--png", a.png, "also draw the rooms, doorways and connections into this PNG");
  cmd->add_option("--door-width", a.door_width, "metres: the widest passage that still separates two rooms")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--min-persistence", a.min_persistence,
                  "metres: how much more clearance a room's middle has than half its doorway's width")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--min-core-area", a.min_core_area,
                  "square metres: floor a room needs with more clearance than half its doorway's width")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--min-door-width", a.min_door_width, "metres: shorter boundaries between rooms are not doorways")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--small-obstacle", a.small_obstacle,
                  "metres: obstacles that fit in a square this size (chair legs) do not cut rooms; 0: all do")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("--json", a.json, "print the rooms and doorways as one JSON object");
  cmd->footer(
      "The draft passes `hestia check`; rename room_1, door_1, ... to the household's names.\n"
      "Exit code 1 for a bad map or an unwritable file, 2 when no room is found.\n"
      "Example: hestia map rooms examples/aws_small_house/map.yaml --out draft.pl --png rooms.png");
  return cmd;
}

}  // namespace hestia::controller
