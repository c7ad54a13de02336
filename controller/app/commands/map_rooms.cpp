// hestia map rooms: segments a map_server map into rooms and doorways
// (hestia::navigation::segment_rooms) and writes the draft facts file.
#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "subcommand.hpp"

#if HESTIA_FULL_BINARY
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <stdexcept>

#include "hestia/navigation/map.hpp"
#include "hestia/navigation/render.hpp"
#include "hestia/navigation/rooms.hpp"
#include "text_width.hpp"
#endif

namespace hestia::controller::commands::map_rooms {
namespace {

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

}  // namespace

#if HESTIA_FULL_BINARY
namespace nav = hestia::navigation;
namespace fs = std::filesystem;

namespace {

int error(const MapRoomsArgs& a, std::ostream& out, std::ostream& err, const std::string& code,
          const std::string& message, json extra = json::object(), int exit_code = kInputError) {
  err << "hestia: error: " << message << "\n";
  if (a.json) {
    json j{{"error", code}};
    for (auto& [k, v] : extra.items()) j[k] = v;
    j["message"] = message;
    out << j.dump() << "\n";
  }
  return exit_code;
}

// The map as the draft names it: relative to the draft's folder (map/1 is
// resolved against the facts file), or absolute when the draft goes to stdout.
std::string map_reference(const std::string& map, const std::string& draft) {
  std::error_code ec;
  const fs::path yaml = fs::weakly_canonical(fs::absolute(map), ec);
  if (draft.empty()) return yaml.string();
  const fs::path dir = fs::weakly_canonical(fs::absolute(draft), ec).parent_path();
  const fs::path rel = fs::relative(yaml, dir, ec);
  return ec || rel.empty() ? yaml.string() : rel.generic_string();
}

}  // namespace

int cmd_map_rooms(const MapRoomsArgs& a, std::ostream& out, std::ostream& err) {
  nav::OccupancyMap map;
  try {
    map = nav::load_map_yaml(a.map);
  } catch (const nav::MapError& e) {
    return error(a, out, err, "map_error", e.what(), {{"file", e.file().string()}});
  }
  nav::RoomOptions opt;
  opt.door_width = a.door_width;
  opt.min_core_area = a.min_core_area;
  opt.min_persistence = a.min_persistence;
  opt.small_obstacle = a.small_obstacle;
  opt.min_door_width = a.min_door_width;
  nav::RoomSegmentation seg;
  try {
    seg = nav::segment_rooms(map, opt);
  } catch (const std::invalid_argument& e) {
    return error(a, out, err, "usage", e.what());
  }
  if (seg.rooms.empty())
    return error(a, out, err, "no_rooms",
                 a.map + ": no room found: no free floor of at least --min-core-area; check the map's thresholds "
                     "(free cells must be free in the image)",
                 {{"file", a.map}}, kNoAnswer);

  nav::DraftOptions dopt;
  dopt.map_path = map_reference(a.map, a.out);
  dopt.source = fs::path(a.map).filename().string();
  const std::string facts = nav::draft_facts(seg, dopt);
  if (!a.out.empty()) {
    std::ofstream f(a.out, std::ios::binary);
    f << facts;
    f.close();
    if (!f)
      return error(a, out, err, "write_error",
                   a.out + ": cannot write the draft: check that the folder exists and is writable",
                   {{"file", a.out}});
  }

  int w = 0, h = 0;
  if (!a.png.empty()) {
    nav::Scene scene;
    scene.room_labels = seg.labels;
    for (const auto& r : seg.rooms)
      scene.nodes.push_back({r.name, nav::SceneNode::Kind::Room, r.waypoint.x, r.waypoint.y, ""});
    for (const auto& d : seg.doors) {
      scene.nodes.push_back({d.name, nav::SceneNode::Kind::Door, d.pose.x, d.pose.y, "open"});
      scene.edges.push_back({d.a, d.name});
      scene.edges.push_back({d.name, d.b});
    }
    const cv::Mat img = nav::render(map, scene, {}, err);
    try {
      nav::write_png(a.png, img);
    } catch (const nav::MapError& e) {
      return error(a, out, err, "png_error", e.what(), {{"file", a.png}});
    }
    w = img.cols;
    h = img.rows;
  }

  if (a.json) {
    json rooms = json::array(), doors = json::array();
    for (const auto& r : seg.rooms) {
      json region = json::array();
      for (const auto& p : r.region) region.push_back({p.x, p.y});
      rooms.push_back({{"name", r.name},
                       {"waypoint", {{"x", r.waypoint.x}, {"y", r.waypoint.y}, {"yaw", r.waypoint.yaw}}},
                       {"area_m2", r.area_m2},
                       {"clearance_m", r.clearance_m},
                       {"region", region}});
    }
    for (const auto& d : seg.doors)
      doors.push_back({{"name", d.name},
                       {"between", {d.a, d.b}},
                       {"pose", {{"x", d.pose.x}, {"y", d.pose.y}, {"yaw", d.pose.yaw}}},
                       {"width_m", d.width_m}});
    json j{{"map", a.map}, {"rooms", rooms}, {"doors", doors}};
    j["draft"] = a.out.empty() ? json(facts) : json(a.out);
    if (!a.png.empty()) j["png"] = a.png;
    out << j.dump() << "\n";
    return kOk;
  }

  // Without --out the draft is the output; the summary goes to stderr.
  std::ostream& sum = a.out.empty() ? err : out;
  if (a.out.empty()) out << facts;
  sum << a.map << ": " << seg.rooms.size() << (seg.rooms.size() == 1 ? " room, " : " rooms, ") << seg.doors.size()
      << (seg.doors.size() == 1 ? " doorway" : " doorways") << " (door width " << std::fixed << std::setprecision(2)
      << a.door_width << " m)\n";
  sum << "  room        area m2   waypoint x, y\n";
  for (const auto& r : seg.rooms)
    sum << "  " << pad(r.name, 10) << std::setw(9) << r.area_m2 << "   "
        << std::setw(6) << r.waypoint.x << ", " << std::setw(6) << r.waypoint.y << "\n";
  if (!seg.doors.empty()) sum << "  door        joins               width m   pose x, y, yaw\n";
  for (const auto& d : seg.doors)
    sum << "  " << pad(d.name, 10) << "  " << pad(d.a + " - " + d.b, 18) << std::setw(8) << d.width_m << "   " << std::setw(6) << d.pose.x << ", " << std::setw(6) << d.pose.y << ", "
        << std::setw(5) << d.pose.yaw << "\n";
  if (!a.out.empty()) sum << "draft: " << a.out << " (check it with `hestia check " << a.out << "`)\n";
  if (!a.png.empty()) sum << "picture: " << a.png << " (" << w << " x " << h << " px)\n";
  return kOk;
}
#endif

Registered add(CLI::App& cmd) {
  auto a = std::make_shared<MapRoomsArgs>();

  cmd.add_option("MAP", a->map, "occupancy map: a ROS map_server YAML")->required();
  cmd.add_option("--out", a->out, "write the draft facts file here (default: print it on stdout)");
  cmd.add_option("--png", a->png, "also draw the rooms, doorways and connections into this PNG");
  cmd.add_option("--door-width", a->door_width, "metres: the widest passage that still separates two rooms")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_option("--min-persistence", a->min_persistence,
                  "metres: how much more clearance a room's middle has than half its doorway's width")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--min-core-area", a->min_core_area,
                  "square metres: floor a room needs with more clearance than half its doorway's width")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--min-door-width", a->min_door_width, "metres: shorter boundaries between rooms are not doorways")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--small-obstacle", a->small_obstacle,
                  "metres: obstacles that fit in a square this size (chair legs) do not cut rooms; 0: all do")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_flag("--json", a->json, "print the rooms and doorways as one JSON object");
  cmd.footer(
      "The draft passes `hestia check`; rename room_1, door_1, ... to the household's names.\n"
      "Exit code 1 for a bad map or an unwritable file, 2 when no room is found.\n"
      "Example: hestia map rooms examples/aws_small_house/map.yaml --out draft.pl --png rooms.png");
  return HESTIA_HEAVY_REGISTERED(a, cmd_map_rooms);
}

}  // namespace hestia::controller::commands::map_rooms
