// hestia perceive hazards | door | objects: point clouds through
// hestia::perception, results into the knowledge base through the state
// store (kb::KnowledgeBase: commit first, assert second).
#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "hestia/kb/api.hpp"
#include "subcommand.hpp"

#if HESTIA_FULL_BINARY
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <optional>
#include <numbers>
#include <set>
#include <sstream>

#include "perceive_run.hpp"
#include "hestia/perception/cloud.hpp"
#include "hestia/perception/doors.hpp"
#include "hestia/perception/detections_io.hpp"
#include "hestia/perception/object_map.hpp"
#include "hestia/perception/obstacles.hpp"
#include "hestia/perception/superficial.hpp"
#include "text_width.hpp"
#endif

namespace hestia::controller::commands::perceive {
namespace {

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

void add_pose_options(CLI::App* c, PerceiveArgs& a) {
  c->add_option("--pose", a.pose,
                "sensor pose in the map frame: x,y,z,roll,pitch,yaw (metres, radians; default: the PCD's VIEWPOINT)");
  c->add_flag("--optical", a.optical,
              "the cloud is in a camera optical frame (x right, y down, z forward) and --pose is the camera body's");
  c->add_flag("--dry-run", a.dry_run, "only print: change nothing in the state file");
}

}  // namespace

#if HESTIA_FULL_BINARY
namespace hp = hestia::perception;
using kb::Value;

namespace {

constexpr const char* kSource = kPerceptionSource;

hp::SensorPose pose_of(const PerceiveArgs& a, const std::string& cloud) {
  return sensor_pose(a.pose, "--pose", a.optical, cloud);
}

hp::Cloud cloud_of(const std::string& file) { return read_cloud(file); }

std::string num(double v) { return zone_number(v); }

std::string shape_term(const hp::Zone& z) {
  if (z.shape == hp::Zone::Shape::Sphere)
    return "sphere(" + num(z.cx) + "," + num(z.cy) + "," + num(z.cz) + "," + num(z.radius) + ")";
  return "box(" + num(z.cx) + "," + num(z.cy) + "," + num(z.cz) + "," + num(z.sx) + "," + num(z.sy) + "," +
         num(z.sz) + "," + num(z.yaw) + ")";
}

std::vector<hp::Detection> load_detections(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError("detections_error", "detections '" + file + "': cannot be opened; give a JSON file");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  try {
    return hp::parse_detections(text, file);
  } catch (const hp::InputFormatError& e) {
    throw InputError("detections_error", e.what());
  }
}

int perceive_hazards(Command& c, const PerceiveArgs& a) {
  const hp::SensorPose pose = pose_of(a, a.cloud);
  const hp::Cloud cloud = cloud_of(a.cloud);
  hp::OgtParams p;
  const auto& t = a.tuning;
  p.floor_threshold = t.floor_threshold;
  p.floor_max_offset = t.floor_max_offset;
  p.floor_max_tilt = t.floor_max_tilt_deg * std::numbers::pi / 180.0;
  p.cluster_tolerance = t.cluster_tolerance;
  p.min_cluster_points = t.min_cluster_points;
  p.max_height = t.max_height;
  p.max_range = t.max_range;
  p.stride = t.stride;
  const std::vector<hp::Detection> dets =
      a.detections.empty() ? std::vector<hp::Detection>{} : load_detections(a.detections);
  const DetectedZones found = detect_zones(cloud, pose, p, a.baseline, a.cloud, dets, a.detections, t.sod_scale);
  const hp::OgtResult& ogt = found.ogt;

  kb::KnowledgeBase& kb = c.kb(/*writes=*/!a.dry_run);
  const SavedZones saved = save_zones(kb, found, a.ttl, a.dry_run, kSource);
  const json& list = saved.list;

  for (const auto& n : found.notes) c.err() << "hestia: note: " << n << "\n";
  const bool nothing = !ogt.floor_found && list.empty();
  if (c.json_mode()) {
    c.out() << list.dump() << "\n";
  } else {
    c.out() << list.size() << " zone" << (list.size() == 1 ? "" : "s") << " from " << a.cloud;
    if (ogt.floor_found)
      c.out() << " (floor " << num(ogt.plane[0]) << " x + " << num(ogt.plane[1]) << " y + " << num(ogt.plane[2])
              << " z + " << num(ogt.plane[3]) << " = 0; " << ogt.obstacle_points << " of " << ogt.finite_points
              << " points above it)";
    c.out() << (a.dry_run ? ", not saved (--dry-run)" : "") << "\n";
    for (const auto& [z, room, status] : saved.shown)
      c.out() << "  " << pad(z.id, 14) << pad(z.kind, 10) << pad(room, 14) << pad(status, 8)
              << shape_term(z) << "  confidence " << std::fixed << std::setprecision(2) << z.confidence << "\n";
    for (const auto& id : saved.removed) c.out() << "  " << id << " merged into another zone\n";
    for (const auto& id : saved.expired) c.out() << "  " << id << " expired" << (a.dry_run ? " (would be removed)" : ", removed") << "\n";
  }
  return nothing ? kNoAnswer : kOk;
}

int perceive_door(Command& c, const PerceiveArgs& a) {
  kb::KnowledgeBase& kb = c.kb(/*writes=*/!a.dry_run);
  const DoorToSee d = door_to_see(kb.engine(), a.door, c.err());
  const hp::SensorPose pose = pose_of(a, a.cloud);
  const hp::Cloud cloud = cloud_of(a.cloud);
  const SeenDoor s = see_door(kb, a.door, d, cloud, pose, a.dry_run, kSource);
  const hp::DoorObservation& o = s.seen;
  if (c.json_mode()) {
    c.out() << s.to_json(a.door, d.previous, kSource, !a.dry_run).dump() << "\n";
  } else {
    c.out() << a.door << ": " << o.state << " (confidence " << std::fixed << std::setprecision(2) << o.confidence
            << "; " << o.reason << "; rays: " << o.closed_rays << " stop in the doorway, " << o.open_rays
            << " pass, " << o.occluded_rays << " hidden)" << (a.dry_run ? ", not saved (--dry-run)" : "") << "\n";
    if (!a.dry_run) c.out() << "  was " << d.previous << "; saved as event " << s.seq << "\n";
  }
  return kOk;
}

int perceive_objects(Command& c, const PerceiveArgs& a);

}  // namespace

int cmd_perceive(const PerceiveArgs& a, std::ostream& out, std::ostream& err) {
  Command c(a.kb, out, err);
  if (a.which == "hazards") return perceive_hazards(c, a);
  if (a.which == "door") return perceive_door(c, a);
  return perceive_objects(c, a);
}

namespace {

int perceive_objects(Command& c, const PerceiveArgs& a) {
  std::ifstream in(a.frames);
  if (!in) throw InputError("frames_error", "frames '" + a.frames + "': cannot be opened; give a JSONL file");
  const std::filesystem::path base = std::filesystem::path(a.frames).parent_path();
  hp::ObjectMap map;
  std::string line;
  int n = 0, frames = 0;
  while (std::getline(in, line)) {
    ++n;
    std::optional<hp::FrameLine> f;
    try {
      f = hp::parse_frame_line(line, a.frames, n, a.optical);
    } catch (const hp::InputFormatError& e) {
      throw InputError("frames_error", e.what());
    }
    if (!f) continue;
    std::filesystem::path cloud = f->cloud;
    if (cloud.is_relative()) cloud = base / cloud;
    map.add_frame(cloud_of(cloud.string()), f->pose, f->labels);
    ++frames;
  }
  kb::KnowledgeBase& kbase = c.kb(/*writes=*/!a.dry_run);
  kb::Engine& e = kbase.engine();
  json list = json::array();
  std::ostringstream facts;
  std::vector<kb::ObjectRecord> records;
  const double now = kb::KnowledgeBase::now();
  for (const auto& o : map.objects()) {
    const std::string id = id_stem(o.label) + "_" + std::to_string(o.instance);
    const double cx = (o.min.x + o.max.x) / 2.0, cy = (o.min.y + o.max.y) / 2.0;
    std::string room = "unknown";
    if (auto r = kb::api::room_at(e, cx, cy)) room = *r;
    list.push_back({{"id", id}, {"label", o.label}, {"room", room}, {"min", {o.min.x, o.min.y, o.min.z}},
                    {"max", {o.max.x, o.max.y, o.max.z}}, {"points", o.points}});
    records.push_back({id, o.label, room, o.min.x, o.min.y, o.min.z, o.max.x, o.max.y, o.max.z,
                       static_cast<std::int64_t>(o.points), kSource, now});
    facts << "object(" << Value::atom(id).to_prolog() << ", " << Value::atom(o.label).to_prolog() << ", "
          << Value::atom(room).to_prolog() << ", aabb(" << num(o.min.x) << ", " << num(o.min.y) << ", "
          << num(o.min.z) << ", " << num(o.max.x) << ", " << num(o.max.y) << ", " << num(o.max.z) << ")).\n";
  }
  // The new map replaces the stored one (also when it is empty: the
  // objects are no longer there).
  std::int64_t seq = 0;
  if (!a.dry_run) {
    seq = kbase.set_objects(records, kSource, now);
  }
  if (c.json_mode())
    c.out() << list.dump() << "\n";
  else
    c.out() << "% " << list.size() << " objects from " << frames << " frames of " << a.frames
            << (a.dry_run ? ", not saved (--dry-run)" : "; saved as event " + std::to_string(seq)) << "\n"
            << facts.str();
  return list.empty() ? kNoAnswer : kOk;
}

}  // namespace
#endif

Registered add(CLI::App& cmd) {
  auto a = std::make_shared<PerceiveArgs>();

  cmd.require_subcommand(1);

  auto* hz = cmd.add_subcommand("hazards", "Obstacles on the floor (OGT) and detected objects (SOD) as hazard zones");
  hz->add_option("CLOUD", a->cloud, "a PCD point cloud (organized or not)")->required();
  add_pose_options(hz, *a);
  hz->add_option("--detections", a->detections,
                 "SOD: a JSON file of 2D detections in the registered image: "
                 "[{\"label\":\"knife\",\"score\":0.9,\"box\":[x0,y0,x1,y1]}, ...]");
  hz->add_flag("--baseline", a->baseline, "use the plain PCL pipeline (RANSAC, KdTree clustering) instead of the fast one");
  hz->add_option("--ttl", a->ttl, "seconds an observed hazard lives unless seen again (default: hazard_ttl/2)")
      ->check(CLI::NonNegativeNumber);
  auto& t = a->tuning;
  hz->add_option("--floor-threshold", t.floor_threshold, "m: points this close above the floor are floor")
      ->check(CLI::PositiveNumber)->capture_default_str();
  hz->add_option("--floor-max-offset", t.floor_max_offset, "m: the floor must be this close to z = 0")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  hz->add_option("--floor-max-tilt", t.floor_max_tilt_deg, "degrees: the floor's allowed tilt")
      ->check(CLI::Range(0.0, 89.0))->capture_default_str();
  hz->add_option("--cluster-tolerance", t.cluster_tolerance, "m: points closer than this join a cluster")
      ->check(CLI::PositiveNumber)->capture_default_str();
  hz->add_option("--min-cluster-points", t.min_cluster_points, "smaller clusters are noise")
      ->check(CLI::PositiveNumber)->capture_default_str();
  hz->add_option("--max-height", t.max_height, "m above the floor: higher points are ignored")
      ->check(CLI::PositiveNumber)->capture_default_str();
  hz->add_option("--max-range", t.max_range, "m from the sensor: farther points are ignored")
      ->check(CLI::PositiveNumber)->capture_default_str();
  hz->add_option("--stride", t.stride, "use every Nth row and column (0: every point, the default)")
      ->check(CLI::Range(0, 16))->capture_default_str();
  hz->add_option("--sod-scale", t.sod_scale, "SOD sphere radius = largest extent / 2 x this")
      ->check(CLI::PositiveNumber)->capture_default_str();
  add_kb_options(hz, a->kb);
  hz->footer("Zones are merged with the observed hazards they overlap and written to the state file\n"
             "(expired ones are removed first). --json: a list of zones, each the hazard object of\n"
             "`hestia hazards --json` plus \"cloud_points\" and \"status\" (new or updated), e.g.\n"
             "  {\"id\",\"kind\",\"room\",\"origin\",\"source\",\"shape\":\"box\",\"center\":[x,y,z],\"size\":[sx,sy,sz],\n"
             "   \"yaw\",\"confidence\",\"time\",\"cloud_points\",\"status\"}\n"
             "Exit code 2 when no floor was found and nothing was detected.\n"
             "Example: hestia perceive hazards scan.pcd --pose 1,0,1.2,0,0.7,0 --optical --json");
  hz->callback([a] { a->which = "hazards"; });

  auto* door = cmd.add_subcommand("door", "Whether a door is open, closed or unknown, from the points in its doorway");
  door->add_option("DOOR", a->door, "the door, e.g. door_one (its waypoint and door_width/2 give the doorway)")
      ->required();
  door->add_option("CLOUD", a->cloud, "a PCD point cloud")->required();
  add_pose_options(door, *a);
  add_kb_options(door, a->kb);
  door->footer("The state is set with source perception (unless --dry-run); routing honours it.\n"
               "Example: hestia perceive door door_one scan.pcd --pose -1.5,0,1.2,0,0.2,0 --optical");
  door->callback([a] { a->which = "door"; });

  auto* obj = cmd.add_subcommand("objects", "A semantic object map from per-frame labels (thesis Algorithms 2-4)");
  obj->add_option("FRAMES", a->frames,
                  "a JSONL file, one frame per line: {\"cloud\":\"f.pcd\",\"pose\":[x,y,z,roll,pitch,yaw],"
                  "\"labels\":{\"microwave\":0.8,...}}")
      ->required();
  obj->add_flag("--optical", a->optical, "the clouds are in a camera optical frame");
  obj->add_flag("--dry-run", a->dry_run, "only print: leave the stored object map as it is");
  add_kb_options(obj, a->kb);
  obj->footer("The map replaces the stored object map (unless --dry-run): objects:object/4 for the rules and the\n"
              "console. Prints object(Id, Label, Room, aabb(MinX,MinY,MinZ,MaxX,MaxY,MaxZ)) facts, map frame, metres\n"
              "(--json: a list of {\"id\",\"label\",\"room\",\"min\",\"max\",\"points\"}). Exit code 2: no object found.");
  obj->callback([a] { a->which = "objects"; });
  return HESTIA_HEAVY_REGISTERED(a, cmd_perceive);
}

}  // namespace hestia::controller::commands::perceive
