// Obstacles over the Ground Tracker: the fast path and the PCL baseline.
// No PCL headers here: PCL's RANSAC and clustering are behind internal.hpp.
#include <algorithm>
#include <iomanip>
#include <sstream>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "hestia/perception/obstacles.hpp"
#include "internal.hpp"

namespace hestia::perception {

namespace {

using detail::PlaneFit;

// m: the narrower side of the floor's inliers must be at least this wide.
constexpr double kMinFloorWidth = 0.2;

void check(bool ok, const char* name, const char* rule) {
  if (!ok) throw std::invalid_argument(std::string("OGT parameter ") + name + " must be " + rule);
}

bool pos(double v) { return std::isfinite(v) && v > 0; }

std::string fmt(double v, int digits = 2) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << v;
  return o.str();
}

double height_of(const std::array<double, 4>& pl, const Point3& p) {
  return pl[0] * p.x + pl[1] * p.y + pl[2] * p.z + pl[3];
}

// The floor's z under (x, y).
double floor_z(const std::array<double, 4>& pl, double x, double y) {
  return -(pl[0] * x + pl[1] * y + pl[3]) / pl[2];
}

// Orients the normal up (c > 0) and checks the plane is an acceptable floor.
bool accept_floor(PlaneFit& f, const OgtParams& p, const Point3& sensor, std::string& why) {
  auto& c = f.coeffs;
  if (c[2] < 0)
    for (double& v : c) v = -v;
  const double tilt = std::acos(std::clamp(c[2], -1.0, 1.0));
  if (tilt > p.floor_max_tilt + 1e-9) {
    why = "the largest plane is tilted " + fmt(tilt * 180 / std::numbers::pi, 1) +
          " degrees from horizontal (floor_max_tilt " + fmt(p.floor_max_tilt * 180 / std::numbers::pi, 1) +
          "); no floor in view, or the sensor pose is wrong";
    return false;
  }
  const double z0 = floor_z(c, sensor.x, sensor.y);
  if (std::abs(z0) > p.floor_max_offset) {
    why = "the floor plane found is at z = " + fmt(z0, 3) + " m under the sensor, not within " +
          fmt(p.floor_max_offset) + " m of z = 0; check the sensor pose (its z is the sensor's height)";
    return false;
  }
  return true;
}

struct Cluster {
  std::vector<float> xy;
  double top = 0;
  std::size_t count = 0;  // points sampled
};

Zone box_of(const Cluster& c, const std::array<double, 4>& plane, double weight, const OgtParams& p) {
  const detail::Rect2 r = detail::min_area_rect(c.xy);
  Zone z;
  z.kind = p.kind;
  z.shape = Zone::Shape::Box;
  z.cx = r.cx;
  z.cy = r.cy;
  z.sx = r.w;
  z.sy = r.h;
  z.yaw = r.angle;
  z.sz = c.top;
  z.cz = floor_z(plane, r.cx, r.cy) + c.top / 2;
  z.points = static_cast<std::size_t>(std::llround(static_cast<double>(c.count) * weight));
  z.confidence = static_cast<double>(z.points) / static_cast<double>(z.points + p.min_cluster_points);
  normalise_box(z);
  return z;
}

void sort_zones(std::vector<Zone>& zs) {
  std::sort(zs.begin(), zs.end(), [](const Zone& a, const Zone& b) {
    return a.cx != b.cx ? a.cx < b.cx : a.cy < b.cy;
  });
}

// Moves the points (map frame) into the dominant plane's frame; returns false
// if there is no plane.
bool to_plane_frame(std::vector<Point3>& pts, const Transform& sensor, const OgtParams& p, std::string& why) {
  std::vector<Point3> sample;
  const std::size_t step = std::max<std::size_t>(1, pts.size() / std::max<std::size_t>(p.ransac_sample, 1));
  for (std::size_t i = 0; i < pts.size(); i += step) sample.push_back(pts[i]);
  PlaneFit f = detail::ransac_plane(sample, p.ransac_distance, p.ransac_iterations, false, 0);
  if (!f.ok) {
    why = "no plane found";
    return false;
  }
  auto& c = f.coeffs;
  const Point3 o = sensor.origin();
  if (height_of(c, o) < 0)
    for (double& v : c) v = -v;
  const double n[3] = {c[0], c[1], c[2]};
  // x axis: the sensor's forward (its z) projected on the plane.
  double fwd[3] = {sensor.m[0][2], sensor.m[1][2], sensor.m[2][2]};
  double dot = fwd[0] * n[0] + fwd[1] * n[1] + fwd[2] * n[2];
  double ex[3] = {fwd[0] - dot * n[0], fwd[1] - dot * n[1], fwd[2] - dot * n[2]};
  double len = std::sqrt(ex[0] * ex[0] + ex[1] * ex[1] + ex[2] * ex[2]);
  if (len < 1e-6) {
    const double alt[3] = {std::abs(n[0]) < 0.9 ? 1.0 : 0.0, std::abs(n[0]) < 0.9 ? 0.0 : 1.0, 0.0};
    dot = alt[0] * n[0] + alt[1] * n[1];
    for (int i = 0; i < 3; ++i) ex[i] = alt[i] - dot * n[i];
    len = std::sqrt(ex[0] * ex[0] + ex[1] * ex[1] + ex[2] * ex[2]);
  }
  for (double& v : ex) v /= len;
  const double ey[3] = {n[1] * ex[2] - n[2] * ex[1], n[2] * ex[0] - n[0] * ex[2], n[0] * ex[1] - n[1] * ex[0]};
  const double h = height_of(c, o);
  const double foot[3] = {o.x - h * n[0], o.y - h * n[1], o.z - h * n[2]};
  for (auto& q : pts) {
    const double d[3] = {q.x - foot[0], q.y - foot[1], q.z - foot[2]};
    q = {static_cast<float>(d[0] * ex[0] + d[1] * ex[1] + d[2] * ex[2]),
         static_cast<float>(d[0] * ey[0] + d[1] * ey[1] + d[2] * ey[2]),
         static_cast<float>(d[0] * n[0] + d[1] * n[1] + d[2] * n[2])};
  }
  return true;
}

struct Scratch {
  std::vector<Point3> pts, low, obs;
  std::vector<float> heights;
  std::vector<unsigned char> mask;
  std::vector<int> cell_of, labels;
};

// The sensor's origin in the frame the zones are computed in.
Point3 sensor_in_frame(const Transform& t, const OgtParams& p) {
  return p.floor_prior == OgtParams::FloorPrior::DominantPlane ? Point3{0, 0, 0} : t.origin();
}

}  // namespace

void validate(const OgtParams& p) {
  check(pos(p.floor_threshold), "floor_threshold", "a number of metres > 0");
  check(std::isfinite(p.floor_max_offset) && p.floor_max_offset >= 0, "floor_max_offset", "a number of metres >= 0");
  check(std::isfinite(p.floor_max_tilt) && p.floor_max_tilt >= 0 && p.floor_max_tilt < std::numbers::pi / 2,
        "floor_max_tilt", "an angle in radians in [0, pi/2)");
  check(pos(p.ransac_distance), "ransac_distance", "a number of metres > 0");
  check(p.ransac_iterations > 0, "ransac_iterations", "> 0");
  check(p.ransac_sample >= 3, "ransac_sample", ">= 3");
  check(pos(p.cluster_tolerance), "cluster_tolerance", "a number of metres > 0");
  check(p.min_cluster_points >= 1, "min_cluster_points", ">= 1");
  check(pos(p.max_height) && p.max_height > p.floor_threshold, "max_height", "a number of metres > floor_threshold");
  check(pos(p.max_range), "max_range", "a number of metres > 0");
  check(p.stride >= 0 && p.stride <= 16, "stride", "between 0 (automatic) and 16");
  check(!p.kind.empty(), "kind", "a non-empty name");
}

OgtResult detect_obstacles(const Cloud& cloud, const SensorPose& pose, const OgtParams& p) {
  validate(p);
  OgtResult res;
  res.input_points = cloud.points.size();
  const Transform t = to_transform(pose);
  int stride = p.stride != 0 ? p.stride : (cloud.points.size() >= 100000 ? 2 : 1);
  // 1. Subsample (strided rows and columns of an organized cloud) and move
  //    the finite points to the map frame.
  // Scratch buffers kept per thread: allocating ~4 MB afresh on every frame
  // cost more in page faults than the work itself (measured: stride 1 at
  // 640x480 went from 47 ms to 7 ms of CPU).
  thread_local Scratch scratch;
  std::vector<Point3>& pts = scratch.pts;
  pts.clear();
  if (cloud.organized()) {
    pts.reserve(cloud.points.size() / (stride * stride) + 1);
    for (std::uint32_t r = 0; r < cloud.height; r += stride)
      for (std::uint32_t c = 0; c < cloud.width; c += stride) {
        const Point3& q = cloud.at(c, r);
        if (finite(q)) pts.push_back(t.apply(q));
      }
  } else {
    const std::size_t step = static_cast<std::size_t>(stride) * stride;
    pts.reserve(cloud.points.size() / step + 1);
    for (std::size_t i = 0; i < cloud.points.size(); i += step)
      if (finite(cloud.points[i])) pts.push_back(t.apply(cloud.points[i]));
  }
  // Each sampled point stands for this many points of the full cloud.
  const double weight = static_cast<double>(stride * stride);
  std::size_t finite_count = 0;
  for (const auto& q : cloud.points) finite_count += finite(q);
  res.finite_points = finite_count;
  if (pts.size() < 3) {
    res.message = cloud.points.empty() ? "the cloud has no points" : "the cloud has no finite points";
    return res;
  }
  if (p.floor_prior == OgtParams::FloorPrior::DominantPlane && !to_plane_frame(pts, t, p, res.message)) return res;
  const Point3 sensor = sensor_in_frame(t, p);

  // 2. The floor: RANSAC over a subsample of the points in a band around
  //    z = 0, planes within floor_max_tilt of horizontal only.
  const double band = p.floor_max_offset + p.ransac_distance + 0.05;
  std::vector<Point3>& low = scratch.low;
  low.clear();
  for (const auto& q : pts)
    if (std::abs(q.z) <= band) low.push_back(q);
  std::vector<Point3> sample;
  const std::size_t step = std::max<std::size_t>(1, low.size() / p.ransac_sample);
  for (std::size_t i = 0; i < low.size(); i += step) sample.push_back(low[i]);
  std::vector<int> inl;
  PlaneFit f = detail::ransac_plane(sample, p.ransac_distance, p.ransac_iterations, true, p.floor_max_tilt, &inl);
  // A floor is a large share of the sample, and a surface: a few stray
  // points, or the strip where a wall meets the band, are not one.
  bool surface = false;
  if (f.ok) {
    std::vector<float> xy;
    for (int i : inl) {
      xy.push_back(sample[static_cast<std::size_t>(i)].x);
      xy.push_back(sample[static_cast<std::size_t>(i)].y);
    }
    const detail::Rect2 r = detail::min_area_rect(xy);
    surface = std::min(r.w, r.h) >= kMinFloorWidth;
  }
  if (!f.ok || !surface || f.inliers < std::max<std::size_t>(30, sample.size() / 10)) {
    res.message = "no floor plane near z = 0 (within " + fmt(p.floor_max_offset) +
                  " m): no floor in view, or the sensor pose is wrong (--pose, --optical)";
    return res;
  }
  if (!accept_floor(f, p, sensor, res.message)) return res;
  res.floor_found = true;
  res.plane = f.coeffs;

  // 3. Obstacle points: above the floor threshold, below max_height, in range;
  //    projected on a 2D grid of cell cluster_tolerance.
  std::vector<Point3>& obs = scratch.obs;
  std::vector<float>& heights = scratch.heights;
  obs.clear();
  heights.clear();
  const double r2 = p.max_range * p.max_range;
  double minx = 1e300, miny = 1e300, maxx = -1e300, maxy = -1e300;
  std::size_t floor_count = 0;
  for (const auto& q : pts) {
    const double h = height_of(f.coeffs, q);
    if (h <= p.floor_threshold) {
      floor_count += h >= -p.floor_threshold;
      continue;
    }
    const double dx = q.x - sensor.x, dy = q.y - sensor.y;
    if (h > p.max_height || dx * dx + dy * dy > r2) continue;
    obs.push_back(q);
    heights.push_back(static_cast<float>(h));
    minx = std::min<double>(minx, q.x);
    maxx = std::max<double>(maxx, q.x);
    miny = std::min<double>(miny, q.y);
    maxy = std::max<double>(maxy, q.y);
  }
  res.floor_points = static_cast<std::size_t>(std::llround(floor_count * weight));
  res.obstacle_points = static_cast<std::size_t>(std::llround(obs.size() * weight));
  if (obs.empty()) {
    res.message = "nothing above the floor";
    return res;
  }
  // At most ~4 million cells (a tiny tolerance over a big room gets coarser cells).
  double cell = p.cluster_tolerance;
  const double ext = std::max(maxx - minx, maxy - miny);
  cell = std::max(cell, ext / 2000.0);
  const int gw = static_cast<int>((maxx - minx) / cell) + 3, gh = static_cast<int>((maxy - miny) / cell) + 3;
  std::vector<unsigned char>& mask = scratch.mask;
  mask.assign(static_cast<std::size_t>(gw) * gh, 0);
  std::vector<int>& cell_of = scratch.cell_of;
  cell_of.resize(obs.size());
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const int cx = static_cast<int>((obs[i].x - minx) / cell) + 1, cy = static_cast<int>((obs[i].y - miny) / cell) + 1;
    cell_of[i] = cy * gw + cx;
    mask[static_cast<std::size_t>(cell_of[i])] = 255;
  }
  std::vector<int>& labels = scratch.labels;
  const int n = detail::connected_components(mask, gw, gh, labels);
  std::vector<Cluster> clusters(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < obs.size(); ++i) {
    Cluster& c = clusters[static_cast<std::size_t>(labels[static_cast<std::size_t>(cell_of[i])])];
    ++c.count;
    c.top = std::max<double>(c.top, heights[i]);
  }
  for (std::size_t i = 0; i < obs.size(); ++i) {
    Cluster& c = clusters[static_cast<std::size_t>(labels[static_cast<std::size_t>(cell_of[i])])];
    if (static_cast<double>(c.count) * weight < static_cast<double>(p.min_cluster_points)) continue;
    c.xy.push_back(obs[i].x);
    c.xy.push_back(obs[i].y);
  }
  for (std::size_t l = 1; l < clusters.size(); ++l)
    if (!clusters[l].xy.empty()) res.zones.push_back(box_of(clusters[l], f.coeffs, weight, p));
  sort_zones(res.zones);
  if (res.zones.empty()) res.message = "no cluster above the floor reaches min_cluster_points";
  return res;
}

OgtResult detect_obstacles_baseline(const Cloud& cloud, const SensorPose& pose, const OgtParams& p) {
  validate(p);
  OgtResult res;
  res.input_points = cloud.points.size();
  const Transform t = to_transform(pose);
  std::vector<Point3> pts;
  pts.reserve(cloud.points.size());
  for (const auto& q : cloud.points)
    if (finite(q)) pts.push_back(t.apply(q));
  res.finite_points = pts.size();
  if (pts.size() < 3) {
    res.message = cloud.points.empty() ? "the cloud has no points" : "the cloud has no finite points";
    return res;
  }
  if (p.floor_prior == OgtParams::FloorPrior::DominantPlane && !to_plane_frame(pts, t, p, res.message)) return res;
  const Point3 sensor = sensor_in_frame(t, p);
  std::vector<int> inliers;
  PlaneFit f = detail::ransac_plane_full(pts, p.floor_threshold, 1000, inliers);
  if (!f.ok) {
    res.message = "no plane found";
    return res;
  }
  if (!accept_floor(f, p, sensor, res.message)) return res;
  res.floor_found = true;
  res.plane = f.coeffs;
  res.floor_points = inliers.size();
  std::vector<Point3> rest = detail::extract_outliers(pts, inliers);
  // Same filters as the fast path: above the floor, below max_height, in range.
  std::vector<Point3> obs;
  const double r2 = p.max_range * p.max_range;
  for (const auto& q : rest) {
    const double h = height_of(f.coeffs, q);
    const double dx = q.x - sensor.x, dy = q.y - sensor.y;
    if (h > p.floor_threshold && h <= p.max_height && dx * dx + dy * dy <= r2) obs.push_back(q);
  }
  res.obstacle_points = obs.size();
  for (const auto& idx : detail::euclidean_clusters(obs, p.cluster_tolerance, p.min_cluster_points)) {
    Cluster c;
    c.count = idx.size();
    for (int i : idx) {
      c.xy.push_back(obs[static_cast<std::size_t>(i)].x);
      c.xy.push_back(obs[static_cast<std::size_t>(i)].y);
      c.top = std::max(c.top, height_of(f.coeffs, obs[static_cast<std::size_t>(i)]));
    }
    res.zones.push_back(box_of(c, f.coeffs, 1.0, p));
  }
  sort_zones(res.zones);
  if (res.zones.empty()) res.message = obs.empty() ? "nothing above the floor" : "no cluster reaches min_cluster_points";
  return res;
}

}  // namespace hestia::perception
