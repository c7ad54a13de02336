// Superficial Object Detector: detections plus a registered cloud to spheres.
#include "hestia/perception/superficial.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hestia::perception {

namespace {

float median(std::vector<float>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

SodResult detect_superficial(const Cloud& cloud, const SensorPose& pose, const std::vector<Detection>& dets,
                             const SodParams& p) {
  if (!(std::isfinite(p.scale) && p.scale > 0)) throw std::invalid_argument("SOD parameter scale must be > 0");
  if (!(std::isfinite(p.gate) && p.gate > 0)) throw std::invalid_argument("SOD parameter gate must be > 0 metres");
  if (!(std::isfinite(p.min_radius) && p.min_radius >= 0))
    throw std::invalid_argument("SOD parameter min_radius must be >= 0 metres");
  if (!cloud.organized() && !dets.empty())
    throw std::invalid_argument("the SOD needs an organized cloud registered with the image (height > 1)");
  const Transform t = to_transform(pose);
  SodResult r;
  for (const auto& d : dets) {
    const std::string name = "detection " + d.label;
    if (d.score < p.min_score) {
      r.skipped.push_back(name + ": score below min_score");
      continue;
    }
    const int x0 = std::clamp(std::min(d.x0, d.x1), 0, static_cast<int>(cloud.width));
    const int x1 = std::clamp(std::max(d.x0, d.x1), 0, static_cast<int>(cloud.width));
    const int y0 = std::clamp(std::min(d.y0, d.y1), 0, static_cast<int>(cloud.height));
    const int y1 = std::clamp(std::max(d.y0, d.y1), 0, static_cast<int>(cloud.height));
    std::vector<Point3> pts;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        const Point3& q = cloud.at(static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y));
        if (finite(q)) pts.push_back(t.apply(q));
      }
    if (pts.size() < p.min_points) {
      r.skipped.push_back(name + ": " + std::to_string(pts.size()) + " finite points in its box, fewer than " +
                          std::to_string(p.min_points));
      continue;
    }
    std::vector<float> xs, ys, zs;
    for (const auto& q : pts) {
      xs.push_back(q.x);
      ys.push_back(q.y);
      zs.push_back(q.z);
    }
    const Point3 m{median(xs), median(ys), median(zs)};
    float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
    std::size_t kept = 0;
    for (const auto& q : pts) {
      const double dx = q.x - m.x, dy = q.y - m.y, dz = q.z - m.z;
      if (dx * dx + dy * dy + dz * dz > p.gate * p.gate) continue;
      ++kept;
      const float v[3] = {q.x, q.y, q.z};
      for (int i = 0; i < 3; ++i) {
        lo[i] = std::min(lo[i], v[i]);
        hi[i] = std::max(hi[i], v[i]);
      }
    }
    const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    Zone z;
    z.kind = d.label;
    z.shape = Zone::Shape::Sphere;
    z.cx = m.x;
    z.cy = m.y;
    z.cz = m.z;
    z.radius = std::max(p.min_radius, extent / 2 * p.scale);
    z.confidence = std::clamp(d.score, 0.0, 1.0);
    z.points = kept;
    r.zones.push_back(z);
  }
  return r;
}

}  // namespace hestia::perception
