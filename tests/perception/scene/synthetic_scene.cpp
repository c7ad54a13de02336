#include "synthetic_scene.hpp"

#include <cmath>
#include <limits>
#include <random>

namespace hestia::testing {

namespace {

// Ray (o + t d) against a box standing on the floor: slab test in the box frame.
double hit_box(const SynthBox& b, const double o[3], const double d[3]) {
  const double c = std::cos(b.yaw), s = std::sin(b.yaw);
  const double ox = o[0] - b.cx, oy = o[1] - b.cy;
  const double lo[3] = {c * ox + s * oy, -s * ox + c * oy, o[2]};
  const double ld[3] = {c * d[0] + s * d[1], -s * d[0] + c * d[1], d[2]};
  const double mn[3] = {-b.sx / 2, -b.sy / 2, 0}, mx[3] = {b.sx / 2, b.sy / 2, b.sz};
  double t0 = 0, t1 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (std::abs(ld[i]) < 1e-12) {
      if (lo[i] < mn[i] || lo[i] > mx[i]) return -1;
      continue;
    }
    double a = (mn[i] - lo[i]) / ld[i], bb = (mx[i] - lo[i]) / ld[i];
    if (a > bb) std::swap(a, bb);
    t0 = std::max(t0, a);
    t1 = std::min(t1, bb);
    if (t0 > t1) return -1;
  }
  return t0 > 0 ? t0 : -1;
}

}  // namespace

perception::Cloud render(const SynthScene& sc) {
  perception::Cloud cloud;
  cloud.width = sc.width;
  cloud.height = sc.height;
  cloud.points.resize(std::size_t{sc.width} * sc.height);
  const double scale = sc.width / 640.0;
  const double fx = sc.fx * scale, fy = sc.fy * scale, cx = (sc.width - 1) / 2.0, cy = (sc.height - 1) / 2.0;
  const perception::Transform t = perception::to_transform(sc.pose);
  const double o[3] = {t.m[0][3], t.m[1][3], t.m[2][3]};
  std::mt19937 rng(sc.seed);
  std::normal_distribution<double> noise(0.0, sc.noise);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::uint32_t v = 0; v < sc.height; ++v) {
    for (std::uint32_t u = 0; u < sc.width; ++u) {
      const double r[3] = {(u - cx) / fx, (v - cy) / fy, 1.0};  // optical frame, z = 1
      double d[3];
      for (int i = 0; i < 3; ++i) d[i] = t.m[i][0] * r[0] + t.m[i][1] * r[1] + t.m[i][2] * r[2];
      double best = std::numeric_limits<double>::infinity();
      if (sc.floor && d[2] < -1e-9) best = -o[2] / d[2];
      for (const auto& w : sc.walls) {
        const double den = w.nx * d[0] + w.ny * d[1];
        if (std::abs(den) < 1e-12) continue;
        const double tw = (w.d - w.nx * o[0] - w.ny * o[1]) / den;
        if (!(tw > 0 && tw < best)) continue;
        const double hx = o[0] + tw * d[0], hy = o[1] + tw * d[1], hz = o[2] + tw * d[2];
        const double along = -w.ny * hx + w.nx * hy;
        if (hz < 0 || hz > w.height) continue;
        if (along >= w.gap_from && along <= w.gap_to && hz < w.gap_height) continue;
        best = tw;
      }
      for (const auto& b : sc.boxes) {
        const double tb = hit_box(b, o, d);
        if (tb > 0 && tb < best) best = tb;
      }
      perception::Point3& p = cloud.points[std::size_t{v} * sc.width + u];
      // t is the depth along the optical axis (r has z = 1).
      if (!(best < sc.max_depth) || uni(rng) < sc.dropout) {
        p = {nan, nan, nan};
        continue;
      }
      const double z = best + noise(rng);
      p = {static_cast<float>(r[0] * z), static_cast<float>(r[1] * z), static_cast<float>(z)};
    }
  }
  return cloud;
}

SynthScene doorway(DoorCase c, std::uint32_t width, std::uint32_t height) {
  SynthScene s;
  s.width = width;
  s.height = height;
  s.pose = {-1.5, 0.0, 1.2, 0.0, 0.15, 0.0, true};
  // The wall x = 0 with a 0.9 m doorway around y = 0, 2.0 m high; a far wall at x = 4.
  SynthWall wall{1, 0, 0};
  if (c != DoorCase::Closed) {
    wall.gap_from = -0.45;
    wall.gap_to = 0.45;
    wall.gap_height = 2.0;
  }
  s.walls = {wall, {1, 0, 4.0}};
  if (c == DoorCase::Occluded) s.boxes = {{-0.8, 0.0, 0.35, 1.4, 2.2, 0.0}};  // a wardrobe in front of it
  return s;
}

SynthScene three_boxes(std::uint32_t width, std::uint32_t height) {
  SynthScene s;
  s.width = width;
  s.height = height;
  s.boxes = {{1.8, 0.45, 0.60, 0.40, 0.50, 0.30},
             {2.4, -0.70, 0.50, 0.30, 0.30, -0.50},
             {1.3, -0.15, 0.35, 0.25, 0.20, 1.00}};
  return s;
}

}  // namespace hestia::testing
