// Door state from the rays that cross a doorway (see doors.hpp).
#include "hestia/perception/doors.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hestia::perception {

namespace {

void check(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

}  // namespace

DoorObservation observe_door(const Cloud& cloud, const SensorPose& pose, const Doorway& door,
                             const DoorParams& p) {
  check(std::isfinite(door.x) && std::isfinite(door.y) && std::isfinite(door.yaw), "doorway pose must be finite");
  check(std::isfinite(door.width) && door.width > 2 * p.margin, "doorway width must be > 2 x margin");
  check(std::isfinite(door.height) && door.height > 2 * p.margin, "doorway height must be > 2 x margin");
  check(std::isfinite(p.slab) && p.slab > 0, "door parameter slab must be > 0 metres");
  check(std::isfinite(p.margin) && p.margin >= 0, "door parameter margin must be >= 0 metres");
  check(p.min_evidence >= 1, "door parameter min_evidence must be >= 1");
  check(p.decide_share > 0.5 && p.decide_share <= 1, "door parameter decide_share must be in (0.5, 1]");
  check(p.stride >= 0 && p.stride <= 16, "door parameter stride must be between 0 and 16");

  const Transform t = to_transform(pose);
  const Point3 s = t.origin();
  const double nx = std::cos(door.yaw), ny = std::sin(door.yaw);  // the plane's normal
  const double tx = -ny, ty = nx;                                  // along the doorway
  // Signed distance of the sensor from the plane: its side is "before".
  const double su = (s.x - door.x) * nx + (s.y - door.y) * ny;
  const double side = su >= 0 ? 1.0 : -1.0;
  const double half = door.width / 2 - p.margin, zlo = p.margin, zhi = door.height - p.margin;

  const int stride = p.stride != 0 ? p.stride : (cloud.points.size() >= 100000 ? 2 : 1);
  const std::size_t weight = static_cast<std::size_t>(stride) * stride;
  std::size_t closed = 0, open = 0, occluded = 0;
  auto visit = [&](const Point3& q0) {
    if (!finite(q0)) return;
    const Point3 q = t.apply(q0);
    const double qu = ((q.x - door.x) * nx + (q.y - door.y) * ny) * side;  // > 0: on the sensor's side
    const double s_u = su * side;                                          // >= 0
    if (s_u - qu < 1e-9) return;  // the ray runs away from the plane
    // Where the ray (extended past q when q is before the plane) crosses u = 0.
    const double k = s_u / (s_u - qu);
    const double cx = s.x + k * (q.x - s.x), cy = s.y + k * (q.y - s.y), cz = s.z + k * (q.z - s.z);
    const double v = (cx - door.x) * tx + (cy - door.y) * ty;
    if (std::abs(v) > half || cz < zlo || cz > zhi) return;
    if (qu > p.slab)
      ++occluded;
    else if (qu >= -p.slab)
      ++closed;
    else
      ++open;
  };
  if (cloud.organized()) {
    for (std::uint32_t r = 0; r < cloud.height; r += static_cast<std::uint32_t>(stride))
      for (std::uint32_t c = 0; c < cloud.width; c += static_cast<std::uint32_t>(stride)) visit(cloud.at(c, r));
  } else {
    for (std::size_t i = 0; i < cloud.points.size(); i += weight) visit(cloud.points[i]);
  }
  DoorObservation o;
  o.closed_rays = closed * weight;
  o.open_rays = open * weight;
  o.occluded_rays = occluded * weight;
  const std::size_t evidence = o.closed_rays + o.open_rays;
  if (evidence < p.min_evidence) {
    o.state = "unknown";
    o.confidence = 0;
    o.reason = std::to_string(evidence) + " rays cross the doorway (" + std::to_string(o.occluded_rays) +
               " hidden by something in front), fewer than " + std::to_string(p.min_evidence) +
               ": the doorway is out of view or occluded";
    return o;
  }
  const double cs = static_cast<double>(o.closed_rays) / static_cast<double>(evidence);
  if (cs >= p.decide_share) {
    o.state = "closed";
    o.confidence = cs;
    o.reason = "a surface fills the doorway plane";
  } else if (1 - cs >= p.decide_share) {
    o.state = "open";
    o.confidence = 1 - cs;
    o.reason = "rays pass through the doorway";
  } else {
    o.state = "unknown";
    o.confidence = std::max(cs, 1 - cs);
    o.reason = "the doorway is partly filled (a door ajar, or clutter)";
  }
  return o;
}

}  // namespace hestia::perception
