// Localization in the knowledge base's terms (see localization.hpp).
#include "hestia/controller/localization.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

namespace hestia::controller {

bool contains(const std::vector<Point2>& poly, Point2 p) {
  const std::size_t n = poly.size();
  if (n < 3) return false;
  bool inside = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Point2 a = poly[i], b = poly[j];
    // On the edge a-b (within a micrometre): inside.
    const double cross = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    if (std::abs(cross) <= 1e-6 * std::max(len, 1.0) && p.x >= std::min(a.x, b.x) - 1e-6 &&
        p.x <= std::max(a.x, b.x) + 1e-6 && p.y >= std::min(a.y, b.y) - 1e-6 && p.y <= std::max(a.y, b.y) + 1e-6)
      return true;
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) inside = !inside;
  }
  return inside;
}

Location localize(const Pose& pose, const std::vector<Region>& regions, const std::vector<NodePoint>& waypoints,
                  double at_tolerance) {
  const NodePoint* nearest = nullptr;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& w : waypoints) {
    const double d = std::hypot(w.at.x - pose.x, w.at.y - pose.y);
    if (d < best || (d == best && nearest && w.node < nearest->node)) {
      best = d;
      nearest = &w;
    }
  }
  if (nearest && best <= at_tolerance) return {nearest->node, Location::How::AtWaypoint, best};
  const Region* in = nullptr;
  for (const auto& r : regions)
    if (contains(r.polygon, {pose.x, pose.y}) && (!in || r.room < in->room)) in = &r;
  if (in) return {in->room, Location::How::InRegion, 0};
  if (nearest) return {nearest->node, Location::How::Nearest, best};
  return {};
}

std::string describe(const Location& l) {
  switch (l.how) {
    case Location::How::AtWaypoint: return l.node + " (at its waypoint)";
    case Location::How::InRegion: return l.node + " (inside its region)";
    case Location::How::Nearest: {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.2f", l.distance);
      return l.node + " (the nearest waypoint, " + buf + " m away)";
    }
    case Location::How::None: break;
  }
  return "nowhere known";
}

}  // namespace hestia::controller
