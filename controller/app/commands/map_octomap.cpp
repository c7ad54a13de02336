// hestia map octomap: point clouds into hestia::navigation::OctoMap3D, then
// .bt and a 2D map_server projection.
#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "subcommand.hpp"

#if HESTIA_FULL_BINARY
#include <cmath>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "hestia/navigation/map.hpp"
#include "hestia/navigation/octomap.hpp"
#endif

namespace hestia::controller::commands::map_octomap {
namespace {

struct MapOctomapArgs {
  std::vector<std::string> clouds;  // PCD files
  std::vector<std::string> poses;   // "x,y,z,roll,pitch,yaw": one for all clouds, or one per cloud
  std::string in;                   // .bt to start from
  double resolution = 0.05;         // metres (a new map only)
  double max_range = 4.0;           // metres; <= 0: whole beams
  std::string out;                  // .bt to write
  std::string project;              // map_server YAML to write
  std::string band = "0.1,1.2";     // "z_min,z_max", metres
  bool plain = false;               // OctoMap's own insertPointCloud instead of the ray cache
  bool json = false;
};

}  // namespace

#if HESTIA_FULL_BINARY
namespace nav = hestia::navigation;

namespace {

nav::SensorPose pose_of(const std::string& text) {
  const auto v = parse_number_list(text, 6);
  if (!v)
    throw UsageError("--pose '" + text +
                     "' is not six numbers x,y,z,roll,pitch,yaw (metres, radians), e.g. 0,0,1.1,0,0,0");
  return {(*v)[0], (*v)[1], (*v)[2], (*v)[3], (*v)[4], (*v)[5]};
}

int run(const MapOctomapArgs& a, std::ostream& out, std::ostream& err) {
  if (a.clouds.empty() && a.in.empty())
    throw UsageError("hestia map octomap needs point clouds (CLOUD.pcd ...) or --in MAP.bt");
  if (!a.clouds.empty() && a.poses.empty())
    throw UsageError("give the sensor pose of the clouds: --pose x,y,z,roll,pitch,yaw (metres, radians)");
  if (a.poses.size() > 1 && a.poses.size() != a.clouds.size())
    throw UsageError(std::to_string(a.poses.size()) + " poses for " + std::to_string(a.clouds.size()) +
                              " clouds: give one --pose for all clouds, or one per cloud");
  std::vector<nav::SensorPose> poses;
  for (const auto& p : a.poses) poses.push_back(pose_of(p));
  std::optional<std::vector<double>> band;
  if (!a.project.empty()) {
    band = parse_number_list(a.band, 2);
    if (!band || !((*band)[0] < (*band)[1]))
      throw UsageError("--band '" + a.band + "' must be z_min,z_max in metres with z_min < z_max, e.g. 0.1,1.2");
  }

  std::optional<nav::OctoMap3D> map;
  try {
    map.emplace(a.in.empty() ? nav::OctoMap3D(a.resolution) : nav::OctoMap3D::load(a.in));
  } catch (const nav::MapError& e) {
    throw InputError("map_error", e.what(), {}, {{"file", e.file().string()}});
  }
  if (!a.in.empty() && a.resolution != 0.05 && std::abs(a.resolution - map->resolution()) > 1e-9)
    err << "hestia: warning: --resolution ignored: " << a.in << " has its own (" << map->resolution() << " m)\n";

  nav::InsertOptions opt;
  opt.max_range = a.max_range;
  if (a.plain) {
    opt.method = nav::InsertMethod::OctoMap;
    opt.discretize = false;
  }
  json clouds = json::array();
  std::size_t points = 0, inserted = 0;
  double ms = 0;
  for (std::size_t i = 0; i < a.clouds.size(); ++i) {
    std::vector<nav::Point3> pts;
    try {
      pts = nav::read_pcd(a.clouds[i]);
    } catch (const nav::MapError& e) {
      throw InputError("cloud_error", e.what(), {}, {{"file", e.file().string()}});
    }
    const nav::SensorPose& pose = poses.size() == 1 ? poses[0] : poses[i];
    const nav::InsertStats st = map->insert(pts, pose, opt);
    points += st.points;
    inserted += st.inserted;
    ms += st.ms;
    clouds.push_back({{"file", a.clouds[i]}, {"points", st.points}, {"inserted", st.inserted}, {"ms", st.ms}});
  }
  if (!a.out.empty()) {
    try {
      map->save(a.out);
    } catch (const nav::MapError& e) {
      throw InputError("write_error", e.what(), {}, {{"file", e.file().string()}});
    }
  }
  json projection = nullptr;
  int occupied = 0, free_cells = 0;
  if (band) {
    const nav::OccupancyMap grid = map->project((*band)[0], (*band)[1]);
    for (int r = 0; r < grid.rows(); ++r)
      for (int c = 0; c < grid.cols(); ++c) {
        const auto s = grid.state({r, c});
        occupied += s == nav::CellState::Occupied;
        free_cells += s == nav::CellState::Free;
      }
    try {
      nav::save_map_yaml(grid, a.project);
    } catch (const nav::MapError& e) {
      throw InputError("write_error", e.what(), {}, {{"file", e.file().string()}});
    }
    projection = {{"yaml", a.project}, {"rows", grid.rows()}, {"cols", grid.cols()},
                  {"resolution", grid.resolution()}, {"origin", {grid.origin().x, grid.origin().y, 0.0}},
                  {"occupied_cells", occupied}, {"free_cells", free_cells}, {"band", *band}};
  }
  nav::Point3 lo, hi;
  const bool known = map->bounds(lo, hi);
  if (a.json) {
    json j{{"resolution", map->resolution()}, {"clouds", clouds},   {"points", points},
           {"inserted", inserted},            {"insert_ms", ms},   {"leaves", map->leaf_count()}};
    j["insertion"] = a.plain ? "plain" : "ray_cache";
    j["bounds"] = known ? json{{lo.x, lo.y, lo.z}, {hi.x, hi.y, hi.z}} : json(nullptr);
    j["out"] = a.out.empty() ? json(nullptr) : json(a.out);
    j["projection"] = projection;
    out << j.dump() << "\n";
    return kOk;
  }
  out << std::fixed << std::setprecision(2);
  out << "octomap: " << map->leaf_count() << " leaves at " << map->resolution() << " m";
  if (known)
    out << ", known space x " << lo.x << ".." << hi.x << ", y " << lo.y << ".." << hi.y << ", z " << lo.z << ".."
        << hi.z << " m";
  out << "\n";
  for (const auto& c : clouds)
    out << "  " << c["file"].get<std::string>() << ": " << c["inserted"].get<std::size_t>() << " of "
        << c["points"].get<std::size_t>() << " points inserted in " << std::setprecision(1) << c["ms"].get<double>()
        << " ms\n"
        << std::setprecision(2);
  if (!a.out.empty()) out << "saved: " << a.out << "\n";
  if (band)
    out << "projection: " << a.project << " (" << projection["cols"].get<int>() << " x " << projection["rows"].get<int>()
        << " cells over z " << (*band)[0] << ".." << (*band)[1] << " m: " << occupied << " occupied, " << free_cells
        << " free); plan with hestia plan FROM TO --map " << a.project << "\n";
  return kOk;
}

}  // namespace

int cmd_map_octomap(const MapOctomapArgs& a, std::ostream& out, std::ostream& err) {
  try {
    return run(a, out, err);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}
#endif

Registered add(CLI::App& cmd) {
  auto a = std::make_shared<MapOctomapArgs>();

  cmd.add_option("CLOUD", a->clouds, "PCD point clouds, each inserted from its sensor pose");
  cmd.add_option("--pose", a->poses,
                  "x,y,z,roll,pitch,yaw of the cloud's frame in the map frame (metres, radians); once for "
                  "every cloud, or once per cloud in order. A camera optical frame looking along x from 1 m "
                  "up: 0,0,1,-1.5708,0,-1.5708");
  cmd.add_option("--in", a->in, "start from this OctoMap (.bt) instead of an empty map");
  cmd.add_option("--resolution", a->resolution, "metres per voxel of a new map")
      ->check(CLI::Range(0.001, 10.0))
      ->capture_default_str();
  cmd.add_option("--max-range", a->max_range, "metres: longer beams are cut there and mark no obstacle; 0: none")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--out", a->out, "write the OctoMap here (.bt, binary OctoMap)");
  cmd.add_option("--project", a->project,
                  "write the 2D occupancy grid over the height band as a map_server YAML (+ PGM beside it), "
                  "for hestia plan --map");
  cmd.add_option("--band", a->band, "z_min,z_max in metres: the robot's height band for --project")
      ->capture_default_str();
  cmd.add_flag("--plain", a->plain,
               "insert with OctoMap's own insertPointCloud, every beam traced whole (slower; the ray cache "
               "used by default marks at least 98 % of voxels the same way: docs/benchmarks.md)");
  cmd.add_flag("--json", a->json, "print the result as one JSON object");
  cmd.footer(
      "Exit code 1 for a missing or unreadable file, a bad pose or band.\n"
      "Example: hestia map octomap scan.pcd --pose 0,0,1.1,-1.5708,0,-1.5708 --out house.bt \\\n"
      "           --project house.yaml --band 0.1,1.2\n"
      "         hestia map octomap --in house.bt --project house.yaml");
  return HESTIA_HEAVY_REGISTERED(a, cmd_map_octomap);
}

}  // namespace hestia::controller::commands::map_octomap
