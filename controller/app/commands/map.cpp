// hestia map: a picture of the house (map, rooms, doors by state, hazards,
// connections); `map rooms` and `map octomap` are its subcommands
// (map_rooms.cpp, map_octomap.cpp). Heavy: see subcommand.hpp.
#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "command.hpp"
#include "subcommand.hpp"

#if HESTIA_FULL_BINARY
#include <iostream>

#include "house_picture.hpp"
#endif

namespace hestia::controller::commands::map {
namespace {

struct MapArgs {
  KbOptions kb;
  std::string map;  // empty: the facts' map/1, else the house on a blank canvas
  std::string png;  // required unless a subcommand runs
  // hestia map rooms | octomap ...
  CLI::App* rooms_cmd = nullptr;
  Registered rooms;
  CLI::App* octomap_cmd = nullptr;
  Registered octomap;
};

#if HESTIA_FULL_BINARY
namespace nav = hestia::navigation;

int cmd_map(const MapArgs& a, std::ostream& out, std::ostream& err) {
  if (a.rooms_cmd->parsed()) return a.rooms.run(out, err);
  if (a.octomap_cmd->parsed()) return a.octomap.run(out, err);
  Command c(a.kb, out, err);
  if (a.png.empty())
    throw UsageError("hestia map needs --png FILE (draw the house) or a subcommand: rooms, octomap",
                     "`hestia map --help` shows the options");
  kb::Engine& e = c.kb().engine();
  const nav::Scene scene = scene_of(c, e);
  const std::string map_file = map_path(e, a.map);
  const nav::OccupancyMap map = map_file.empty() ? nav::blank_map_for(scene) : load_map(map_file);
  int w = 0, h = 0;
  write_picture(c, map, scene, a.png, w, h);
  if (c.json_mode()) {
    out << json{{"png", a.png}, {"width", w}, {"height", h}, {"nodes", scene.nodes.size()},
                {"edges", scene.edges.size()}, {"hazards", scene.hazards.size()}}
               .dump()
        << "\n";
  } else {
    out << "picture: " << a.png << " (" << w << " x " << h << " px; " << scene.nodes.size() << " nodes, "
        << scene.edges.size() << " connections, " << scene.hazards.size() << " hazards)\n";
  }
  return kOk;
}
#endif

}  // namespace

Registered add(CLI::App& cmd) {
  auto a = std::make_shared<MapArgs>();

  cmd.add_option("--png", a->png, "the PNG to write (required when drawing the house)");
  cmd.add_option("--map", a->map, "occupancy map (map_server YAML); default: the facts' map/1, else a blank canvas");
  add_kb_options(&cmd, a->kb);
  cmd.require_subcommand(0, 1);
  a->rooms_cmd = cmd.add_subcommand(
      "rooms", "Propose rooms, doorways and a draft facts file from an occupancy map (names room_1, door_1, ...)");
  a->rooms = map_rooms::add(*a->rooms_cmd);
  a->octomap_cmd = cmd.add_subcommand(
      "octomap", "Build a 3D OctoMap from point clouds (PCD), save it (.bt), project a 2D map over a height band");
  a->octomap = map_octomap::add(*a->octomap_cmd);
  cmd.footer("Example: hestia map --png house.png --facts examples/aws_small_house/house.pl\n"
              "         hestia map rooms MAP.yaml --out draft.pl --png rooms.png\n"
              "         hestia map octomap scan.pcd --pose 0,0,1.1,-1.5708,0,-1.5708 --project map.yaml");
  return HESTIA_HEAVY_REGISTERED(a, cmd_map);
}

}  // namespace hestia::controller::commands::map
