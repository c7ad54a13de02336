// Perception of one cloud into the knowledge base: see perceive_run.hpp.
#include "perceive_run.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iomanip>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "hazard_shapes.hpp"
#include "hestia/kb/api.hpp"
#include "hestia/perception/superficial.hpp"

namespace hestia::controller {

namespace hp = hestia::perception;
using kb::Value;

namespace {

// The stored shape of a zone, rounded as zone_number() prints it (0.1 mm).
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

}  // namespace

std::string id_stem(const std::string& kind) {
  std::string s;
  for (char ch : kind) s += std::isalnum(static_cast<unsigned char>(ch)) ? static_cast<char>(std::tolower(ch)) : '_';
  if (s.empty() || !std::islower(static_cast<unsigned char>(s[0]))) s = "hazard_" + s;
  return s;
}

bool perceived(const std::string& source) {
  const std::string tail = std::string("/") + kPerceptionSource;
  return source == kPerceptionSource ||
         (source.size() > tail.size() && source.compare(source.size() - tail.size(), tail.size(), tail) == 0);
}

std::string zone_number(double v) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(4) << (std::abs(v) < 5e-5 ? 0.0 : v);
  return o.str();
}

hp::SensorPose sensor_pose(const std::string& pose_text, const std::string& option, bool optical,
                           const std::filesystem::path& cloud) {
  hp::SensorPose p;
  if (pose_text.empty()) {
    try {
      p = hp::pcd_viewpoint(cloud);
    } catch (const hp::CloudError& e) {
      throw InputError("cloud_error", e.what());
    }
  } else {
    const auto n = parse_number_list(pose_text, 6);
    if (!n)
      throw InputError("bad_pose", option + " '" + pose_text +
                                       "': expected six numbers x,y,z,roll,pitch,yaw (metres, radians), e.g. 1,0,1.2,0,0.7,0");
    const auto& v = *n;
    p = {v[0], v[1], v[2], v[3], v[4], v[5], false};
  }
  p.optical = optical;
  return p;
}

hp::Cloud read_cloud(const std::filesystem::path& file) {
  try {
    return hp::load_pcd(file);
  } catch (const hp::CloudError& e) {
    throw InputError("cloud_error", e.what());
  }
}

DetectedZones detect_zones(const hp::Cloud& cloud, const hp::SensorPose& pose, const hp::OgtParams& params,
                           bool baseline, const std::string& cloud_name, const std::vector<hp::Detection>& detections,
                           const std::string& detections_name, double sod_scale) {
  DetectedZones d;
  try {
    d.ogt = baseline ? hp::detect_obstacles_baseline(cloud, pose, params) : hp::detect_obstacles(cloud, pose, params);
  } catch (const std::invalid_argument& e) {
    throw InputError("bad_option", e.what());
  }
  d.zones = d.ogt.zones;
  if (!d.ogt.floor_found || d.ogt.zones.empty()) d.notes.push_back(cloud_name + ": " + d.ogt.message);
  if (!detections.empty()) {
    hp::SodParams sp;
    sp.scale = sod_scale;
    try {
      hp::SodResult sod = hp::detect_superficial(cloud, pose, detections, sp);
      for (auto& z : sod.zones) d.zones.push_back(std::move(z));
      for (auto& s : sod.skipped) d.notes.push_back(detections_name + ": " + s);
    } catch (const std::invalid_argument& e) {
      throw InputError("bad_cloud", cloud_name + ": " + e.what());
    }
  }
  return d;
}

SavedZones save_zones(kb::KnowledgeBase& kb, const DetectedZones& found, double ttl, bool dry_run,
                      const std::string& source) {
  SavedZones out;
  kb::Engine& e = kb.engine();
  const double now = kb::KnowledgeBase::now();
  const Value opts = ttl >= 0 ? Value::list({Value::compound("ttl", {Value::real(ttl)})}) : Value::list({});
  std::vector<hp::Zone> known;
  // Expired hazards go first, so that nothing merges with them.
  if (const kb::StateStore* store = kb.store()) {
    for (const kb::HazardRecord& h : store->hazards()) {
      const auto st = kb::api::hazard_status(e, h.id, h.time, now, opts);
      if (st && st->is_atom() && st->as_atom() == "expired") {
        out.expired.push_back(h.id);
        if (!dry_run) kb.remove_hazard(h.id, "expiry", now);
        continue;
      }
      if (!perceived(h.source) || !st) continue;
      if (auto z = zone_of(h.shape)) {
        z->id = h.id;
        z->kind = h.kind;
        z->confidence = h.confidence;
        known.push_back(*z);
      }
    }
  }
  const hp::MergeResult m = hp::merge_zones(known, found.zones);
  std::set<std::string> ids;
  for (const auto& z : kb::api::hazard_zones(e)) ids.insert(z.id);
  if (const kb::StateStore* store = kb.store())
    for (const auto& h : store->hazards()) ids.insert(h.id);
  const std::set<std::string> changed(m.changed.begin(), m.changed.end());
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
      throw InputError("no_room", "no room for the zone at " + zone_number(z.cx) + ", " + zone_number(z.cy) +
                                      ": the house has neither regions nor waypoints");
    const kb::HazardRecord record{z.id, z.kind, *r, shape_of(z), std::clamp(z.confidence, 0.0, 1.0), source, now};
    if (!dry_run) kb.add_hazard(record);
    out.list.push_back(zone_json(record, z.points, status));
    out.shown.push_back({z, *r, status});
  }
  out.removed = m.removed;
  for (const auto& id : m.removed)
    if (!dry_run) kb.remove_hazard(id, source, now);
  return out;
}

DoorToSee door_to_see(kb::Engine& e, const std::string& door, std::ostream& warn) {
  DoorToSee d;
  // existence_error(door, D) with suggestions for an unknown door
  d.previous = kb::api::door_state(e, door).state;
  const auto wp = kb::api::waypoint(e, door);
  if (!wp)
    throw InputError("no_waypoint", "door '" + door + "' has no waypoint/4: its doorway pose is unknown",
                     "add one to the facts");
  d.doorway.x = wp->x;
  d.doorway.y = wp->y;
  d.doorway.yaw = wp->yaw;
  if (auto w = kb::api::door_width(e, door)) d.doorway.width = *w;
  else warn << "hestia: note: door " << door << " has no door_width/2; assuming " << d.doorway.width << " m\n";
  return d;
}

SeenDoor see_door(kb::KnowledgeBase& kb, const std::string& door, const DoorToSee& d, const hp::Cloud& cloud,
                  const hp::SensorPose& pose, bool dry_run, const std::string& source) {
  SeenDoor s;
  try {
    s.seen = hp::observe_door(cloud, pose, d.doorway);
  } catch (const std::invalid_argument& ex) {
    throw InputError("bad_door", "door '" + door + "': " + ex.what());
  }
  if (!dry_run) s.seq = kb.set_door_state(door, s.seen.state, source, kb::KnowledgeBase::now());
  return s;
}

json SeenDoor::to_json(const std::string& door, const std::string& previous, const std::string& source,
                       bool saved) const {
  json j{{"door", door}, {"state", seen.state}, {"previous", previous}, {"confidence", seen.confidence},
         {"closed_rays", seen.closed_rays}, {"open_rays", seen.open_rays}, {"occluded_rays", seen.occluded_rays},
         {"reason", seen.reason}, {"source", source}, {"saved", saved}};
  if (saved) j["seq"] = seq;
  return j;
}

}  // namespace hestia::controller
