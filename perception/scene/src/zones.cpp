// Zone geometry (OpenCV's minAreaRect and rotatedRectangleIntersection) and
// the merging of fresh zones with known ones.
#include "hestia/perception/zones.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "internal.hpp"

namespace hestia::perception {

namespace {

constexpr double kPi = std::numbers::pi;

cv::RotatedRect rotated(const Zone& z) {
  if (z.shape == Zone::Shape::Sphere)
    return cv::RotatedRect(cv::Point2f(static_cast<float>(z.cx), static_cast<float>(z.cy)),
                           cv::Size2f(static_cast<float>(2 * z.radius), static_cast<float>(2 * z.radius)), 0.0f);
  return cv::RotatedRect(cv::Point2f(static_cast<float>(z.cx), static_cast<float>(z.cy)),
                         cv::Size2f(static_cast<float>(z.sx), static_cast<float>(z.sy)),
                         static_cast<float>(z.yaw * 180.0 / kPi));
}

double zmin(const Zone& z) { return z.shape == Zone::Shape::Sphere ? z.cz - z.radius : z.cz - z.sz / 2; }
double zmax(const Zone& z) { return z.shape == Zone::Shape::Sphere ? z.cz + z.radius : z.cz + z.sz / 2; }

}  // namespace

void normalise_box(Zone& b) {
  if (b.sy > b.sx) {
    std::swap(b.sx, b.sy);
    b.yaw += kPi / 2;
  }
  b.yaw = std::remainder(b.yaw, kPi);  // (-pi/2, pi/2]
  if (b.yaw >= kPi / 2) b.yaw -= kPi;
}

std::vector<double> footprint(const Zone& z) {
  const double hx = z.shape == Zone::Shape::Sphere ? z.radius : z.sx / 2;
  const double hy = z.shape == Zone::Shape::Sphere ? z.radius : z.sy / 2;
  const double yaw = z.shape == Zone::Shape::Sphere ? 0.0 : z.yaw;
  const double c = std::cos(yaw), s = std::sin(yaw);
  std::vector<double> out;
  const double sgn[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  for (const auto& g : sgn) {
    out.push_back(z.cx + c * g[0] * hx - s * g[1] * hy);
    out.push_back(z.cy + s * g[0] * hx + c * g[1] * hy);
  }
  return out;
}

bool overlaps(const Zone& a, const Zone& b) {
  if (zmax(a) < zmin(b) || zmax(b) < zmin(a)) return false;
  if (a.shape == Zone::Shape::Sphere && b.shape == Zone::Shape::Sphere)
    return std::hypot(a.cx - b.cx, a.cy - b.cy, a.cz - b.cz) <= a.radius + b.radius;
  std::vector<cv::Point2f> inter;
  return cv::rotatedRectangleIntersection(rotated(a), rotated(b), inter) != cv::INTERSECT_NONE;
}

Zone united(const Zone& a, const Zone& b) {
  std::vector<float> xy;
  for (const Zone* z : {&a, &b})
    for (double v : footprint(*z)) xy.push_back(static_cast<float>(v));
  const detail::Rect2 r = detail::min_area_rect(xy);
  Zone u = a;
  u.shape = Zone::Shape::Box;
  u.cx = r.cx;
  u.cy = r.cy;
  u.sx = r.w;
  u.sy = r.h;
  u.yaw = r.angle;
  const double lo = std::min(zmin(a), zmin(b)), hi = std::max(zmax(a), zmax(b));
  u.cz = (lo + hi) / 2;
  u.sz = hi - lo;
  u.radius = 0;
  u.confidence = std::max(a.confidence, b.confidence);
  u.points = a.points + b.points;
  normalise_box(u);
  return u;
}

MergeResult merge_zones(const std::vector<Zone>& known, const std::vector<Zone>& fresh) {
  // Groups by union-find over known + fresh; an edge joins two overlapping
  // zones of the same kind when at least one of them is fresh.
  const std::size_t nk = known.size(), n = nk + fresh.size();
  std::vector<const Zone*> all;
  for (const auto& z : known) all.push_back(&z);
  for (const auto& z : fresh) all.push_back(&z);
  std::vector<std::size_t> parent(n);
  for (std::size_t i = 0; i < n; ++i) parent[i] = i;
  auto find = [&](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (std::size_t i = nk; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i || (j >= nk && j < i) || all[j]->shape != all[i]->shape || all[j]->kind != all[i]->kind)
        continue;
      if (overlaps(*all[i], *all[j])) parent[find(i)] = find(j);
    }
  }
  MergeResult r;
  std::vector<std::vector<std::size_t>> groups(n);
  for (std::size_t i = 0; i < n; ++i) groups[find(i)].push_back(i);
  for (const auto& g : groups) {
    if (g.empty()) continue;
    // The group's name: the smallest id among its known zones.
    std::size_t named = n;
    for (std::size_t i : g)
      if (i < nk && (named == n || all[i]->id < all[named]->id)) named = i;
    Zone u = *all[named == n ? g.front() : named];
    if (u.shape == Zone::Shape::Sphere) {
      // A semantic object seen again: its latest observation, under its old name.
      u = *all[g.back()];
    } else {
      for (std::size_t i : g)
        if (i != (named == n ? g.front() : named)) u = united(u, *all[i]);
    }
    if (named != n) {
      u.id = all[named]->id;
      u.kind = all[named]->kind;
      if (g.size() > 1) r.changed.push_back(u.id);
      for (std::size_t i : g)
        if (i < nk && i != named) r.removed.push_back(all[i]->id);
    } else {
      u.id.clear();
    }
    r.zones.push_back(std::move(u));
  }
  std::sort(r.changed.begin(), r.changed.end());
  std::sort(r.removed.begin(), r.removed.end());
  return r;
}

namespace detail {

Rect2 min_area_rect(const std::vector<float>& xy) {
  std::vector<cv::Point2f> pts(xy.size() / 2);
  for (std::size_t i = 0; i < pts.size(); ++i) pts[i] = {xy[2 * i], xy[2 * i + 1]};
  if (pts.empty()) return {};
  const cv::RotatedRect r = cv::minAreaRect(pts);
  return {r.center.x, r.center.y, r.size.width, r.size.height, r.angle * kPi / 180.0};
}

}  // namespace detail

}  // namespace hestia::perception
