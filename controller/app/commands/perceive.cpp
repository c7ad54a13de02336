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

#include "hazard_shapes.hpp"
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

constexpr const char* kSource = "perception";

hp::SensorPose pose_of(const PerceiveArgs& a, const std::string& cloud) {
  hp::SensorPose p;
  if (a.pose.empty()) {
    try {
      p = hp::pcd_viewpoint(cloud);
    } catch (const hp::CloudError& e) {
      throw InputError("cloud_error", e.what());
    }
  } else {
    const auto n = parse_number_list(a.pose, 6);
    if (!n)
      throw InputError("bad_pose", "--pose '" + a.pose +
                                       "': expected six numbers x,y,z,roll,pitch,yaw (metres, radians), e.g. 1,0,1.2,0,0.7,0");
    const auto& v = *n;
    p = {v[0], v[1], v[2], v[3], v[4], v[5], false};
  }
  p.optical = a.optical;
  return p;
}

hp::Cloud cloud_of(const std::string& file) {
  try {
    return hp::load_pcd(file);
  } catch (const hp::CloudError& e) {
    throw InputError("cloud_error", e.what());
  }
}

std::string num(double v) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(4) << (std::abs(v) < 5e-5 ? 0.0 : v);
  return o.str();
}

std::string shape_term(const hp::Zone& z) {
  if (z.shape == hp::Zone::Shape::Sphere)
    return "sphere(" + num(z.cx) + "," + num(z.cy) + "," + num(z.cz) + "," + num(z.radius) + ")";
  return "box(" + num(z.cx) + "," + num(z.cy) + "," + num(z.cz) + "," + num(z.sx) + "," + num(z.sy) + "," +
         num(z.sz) + "," + num(z.yaw) + ")";
}

// The stored shape of a zone, rounded as shape_term() prints it (0.1 mm).
kb::HazardShape shape_of(const hp::Zone& z) {
  auto r = [](double v) { return std::abs(v) < 5e-5 ? 0.0 : std::round(v * 1e4) / 1e4; };
  if (z.shape == hp::Zone::Shape::Sphere) return kb::hazard::Sphere{{r(z.cx), r(z.cy), r(z.cz)}, r(z.radius)};
  return kb::hazard::Box{{r(z.cx), r(z.cy), r(z.cz)}, {r(z.sx), r(z.sy), r(z.sz)}, r(z.yaw)};
}

std::optional<hp::Zone> zone_of(const kb::HazardShape& s) {
  hp::Zone z;
  if (const auto* b = std::get_if<kb::hazard::Box>(&s)) {
    z.shape = hp::Zone::Shape::Box;
    z.cx = b->center[0], z.cy = b->center[1], z.cz = b->center[2];
    z.sx = b->size[0], z.sy = b->size[1], z.sz = b->size[2], z.yaw = b->yaw;
    return z;
  }
  if (const auto* sp = std::get_if<kb::hazard::Sphere>(&s)) {
    z.shape = hp::Zone::Shape::Sphere;
    z.cx = sp->center[0], z.cy = sp->center[1], z.cz = sp->center[2], z.radius = sp->radius;
    return z;
  }
  return std::nullopt;
}

// The id's name part: an atom-safe version of the kind.
std::string id_stem(const std::string& kind) {
  std::string s;
  for (char ch : kind) s += std::isalnum(static_cast<unsigned char>(ch)) ? static_cast<char>(std::tolower(ch)) : '_';
  if (s.empty() || !std::islower(static_cast<unsigned char>(s[0]))) s = "hazard_" + s;
  return s;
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

// The hazard object of `hestia hazards --json` (hazard_shapes.hpp) of the
// record the zone is saved as, plus the cloud points it holds and whether
// it is new or updated. ("cloud_points", not "points": that is a polygon's
// corners in the one shape form.)
json zone_json(const kb::HazardRecord& h, std::size_t cloud_points, const std::string& status) {
  json j = observed_hazard_json(h);
  j["cloud_points"] = cloud_points;
  j["status"] = status;
  return j;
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
  hp::OgtResult ogt;
  try {
    ogt = a.baseline ? hp::detect_obstacles_baseline(cloud, pose, p) : hp::detect_obstacles(cloud, pose, p);
  } catch (const std::invalid_argument& e) {
    throw InputError("bad_option", e.what());
  }
  std::vector<hp::Zone> fresh = ogt.zones;
  std::vector<std::string> notes;
  if (!ogt.floor_found || ogt.zones.empty()) notes.push_back(a.cloud + ": " + ogt.message);
  if (!a.detections.empty()) {
    const auto dets = load_detections(a.detections);
    hp::SodParams sp;
    sp.scale = t.sod_scale;
    try {
      hp::SodResult sod = hp::detect_superficial(cloud, pose, dets, sp);
      for (auto& z : sod.zones) fresh.push_back(std::move(z));
      for (auto& s : sod.skipped) notes.push_back(a.detections + ": " + s);
    } catch (const std::invalid_argument& e) {
      throw InputError("bad_cloud", a.cloud + ": " + e.what());
    }
  }

  kb::KnowledgeBase& kb = c.kb(/*writes=*/!a.dry_run);
  kb::Engine& e = kb.engine();
  const double now = kb::KnowledgeBase::now();
  const Value opts = a.ttl >= 0 ? Value::list({Value::compound("ttl", {Value::real(a.ttl)})}) : Value::list({});
  std::vector<std::string> expired;
  std::vector<hp::Zone> known;
  // Expired hazards go first, so that nothing merges with them.
  if (const kb::StateStore* store = kb.store()) {
    for (const kb::HazardRecord& h : store->hazards()) {
      const auto st = kb::api::hazard_status(e, h.id, h.time, now, opts);
      if (st && st->is_atom() && st->as_atom() == "expired") {
        expired.push_back(h.id);
        if (!a.dry_run) kb.remove_hazard(h.id, "expiry", now);
        continue;
      }
      if (h.source != kSource || !st) continue;
      if (auto z = zone_of(h.shape)) {
        z->id = h.id;
        z->kind = h.kind;
        z->confidence = h.confidence;
        known.push_back(*z);
      }
    }
  }
  const hp::MergeResult m = hp::merge_zones(known, fresh);
  std::set<std::string> ids;
  for (const auto& z : kb::api::hazard_zones(e)) ids.insert(z.id);
  if (const kb::StateStore* store = kb.store())
    for (const auto& h : store->hazards()) ids.insert(h.id);
  const std::set<std::string> changed(m.changed.begin(), m.changed.end());
  json list = json::array();
  std::vector<std::pair<hp::Zone, std::string>> shown;  // zone, room
  std::vector<std::string> statuses;
  for (hp::Zone z : m.zones) {
    std::string status;
    if (z.id.empty()) {
      const std::string stem = id_stem(z.kind);
      for (int k = 1;; ++k)
        if (!ids.count(stem + "_" + std::to_string(k))) {
          z.id = stem + "_" + std::to_string(k);
          break;
        }
      ids.insert(z.id);
      status = "new";
    } else if (changed.count(z.id)) {
      status = "updated";
    } else {
      continue;  // known, not seen in this frame
    }
    const auto r = kb::api::room_at(e, z.cx, z.cy);
    if (!r)
      throw InputError("no_room", "no room for the zone at " + num(z.cx) + ", " + num(z.cy) +
                                      ": the house has neither regions nor waypoints");
    const std::string room = *r;
    const kb::HazardRecord record{z.id, z.kind, room, shape_of(z), std::clamp(z.confidence, 0.0, 1.0), kSource, now};
    if (!a.dry_run) kb.add_hazard(record);
    list.push_back(zone_json(record, z.points, status));
    shown.emplace_back(z, room);
    statuses.push_back(status);
  }
  for (const auto& id : m.removed)
    if (!a.dry_run) kb.remove_hazard(id, kSource, now);

  for (const auto& n : notes) c.err() << "hestia: note: " << n << "\n";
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
    for (std::size_t i = 0; i < shown.size(); ++i) {
      const auto& [z, room] = shown[i];
      c.out() << "  " << pad(z.id, 14) << pad(z.kind, 10) << pad(room, 14) << pad(statuses[i], 8)
              << shape_term(z) << "  confidence " << std::fixed << std::setprecision(2) << z.confidence << "\n";
    }
    for (const auto& id : m.removed) c.out() << "  " << id << " merged into another zone\n";
    for (const auto& id : expired) c.out() << "  " << id << " expired" << (a.dry_run ? " (would be removed)" : ", removed") << "\n";
  }
  return nothing ? kNoAnswer : kOk;
}

int perceive_door(Command& c, const PerceiveArgs& a) {
  kb::KnowledgeBase& kb = c.kb(/*writes=*/!a.dry_run);
  kb::Engine& e = kb.engine();
  // existence_error(door, D) with suggestions for an unknown door
  const std::string previous = kb::api::door_state(e, a.door).state;
  const auto wp = kb::api::waypoint(e, a.door);
  if (!wp)
    throw InputError("no_waypoint", "door '" + a.door + "' has no waypoint/4: its doorway pose is unknown",
                     "add one to the facts");
  hp::Doorway d;
  d.x = wp->x;
  d.y = wp->y;
  d.yaw = wp->yaw;
  if (auto w = kb::api::door_width(e, a.door)) d.width = *w;
  else c.err() << "hestia: note: door " << a.door << " has no door_width/2; assuming " << d.width << " m\n";
  const hp::SensorPose pose = pose_of(a, a.cloud);
  const hp::Cloud cloud = cloud_of(a.cloud);
  hp::DoorObservation o;
  try {
    o = hp::observe_door(cloud, pose, d);
  } catch (const std::invalid_argument& ex) {
    throw InputError("bad_door", "door '" + a.door + "': " + ex.what());
  }
  std::int64_t seq = 0;
  const double now = kb::KnowledgeBase::now();
  if (!a.dry_run) seq = kb.set_door_state(a.door, o.state, kSource, now);
  if (c.json_mode()) {
    json j{{"door", a.door}, {"state", o.state}, {"previous", previous}, {"confidence", o.confidence},
           {"closed_rays", o.closed_rays}, {"open_rays", o.open_rays}, {"occluded_rays", o.occluded_rays},
           {"reason", o.reason}, {"source", kSource}, {"saved", !a.dry_run}};
    if (!a.dry_run) j["seq"] = seq;
    c.out() << j.dump() << "\n";
  } else {
    c.out() << a.door << ": " << o.state << " (confidence " << std::fixed << std::setprecision(2) << o.confidence
            << "; " << o.reason << "; rays: " << o.closed_rays << " stop in the doorway, " << o.open_rays
            << " pass, " << o.occluded_rays << " hidden)" << (a.dry_run ? ", not saved (--dry-run)" : "") << "\n";
    if (!a.dry_run) c.out() << "  was " << previous << "; saved as event " << seq << "\n";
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
