// Obstacles over the Ground Tracker: the fast path and the PCL baseline.
// No PCL headers here: PCL's RANSAC and clustering are behind internal.hpp.
#include <algorithm>
#include <iomanip>
#include <sstream>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <cstdint>
#include <limits>
#include <utility>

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

std::string no_floor_message(const OgtParams& p) {
  return "no floor plane near z = 0 (within " + fmt(p.floor_max_offset) +
         " m): no floor in view, or the sensor pose is wrong (--pose, --optical)";
}

// The floor both paths end with: the least-squares plane of the points
// within floor_threshold of the RANSAC plane, again on the points within
// floor_threshold of that one, until it stops moving. Both paths then cut the floor at floor_threshold of the same
// plane to a fraction of a millimetre; the planes of two RANSAC runs alone
// differ by millimetres, enough at a few metres to move floor noise across
// the threshold, where it joins clusters the other path keeps apart.
void refine_floor(const std::vector<Point3>& band, PlaneFit& f, const OgtParams& p) {
  // Passes on every 16th point bring the plane close (a change below 1e-5:
  // 0.05 mm at 5 m); at most three on every point settle it. A pass that
  // holds fewer points than the one before is drifting off the floor (onto
  // the foot of a wall, a rug): the plane before it is kept.
  thread_local std::vector<Point3> coarse;
  coarse.clear();
  for (std::size_t i = 0; i < band.size(); i += 16) coarse.push_back(band[i]);
  const std::vector<Point3>* sets[] = {&coarse, &band};
  for (int set = 0; set < 2; ++set) {
    const std::vector<Point3>* pts = sets[set];
    std::size_t held = 0;
    for (int pass = 0; pass < (set == 0 ? 20 : 3); ++pass) {
      const PlaneFit g = detail::refit_plane(*pts, f.coeffs, p.floor_threshold);
      if (!g.ok || g.inliers < held) break;
      held = g.inliers;
      double change = 0;
      for (int k = 0; k < 4; ++k) change = std::max(change, std::abs(g.coeffs[k] - f.coeffs[k]));
      f.coeffs = g.coeffs;
      if (change < 1e-5) break;
    }
  }
}

// For the level z + a x + b y = c: the c with the most points within
// distance (on bins of distance / 3), and how many.
std::pair<double, std::size_t> best_level(const std::vector<Point3>& pts, double a, double b, double distance,
                                          std::vector<std::uint32_t>& hist) {
  double lo = std::numeric_limits<double>::max(), hi = std::numeric_limits<double>::lowest();
  for (const auto& q : pts) {
    const double v = q.z + a * q.x + b * q.y;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  const double w = distance * std::sqrt(1 + a * a + b * b) / 3;
  const auto bins = static_cast<std::size_t>((hi - lo) / w) + 1;
  hist.assign(bins + 6, 0);
  for (const auto& q : pts) ++hist[static_cast<std::size_t>((q.z + a * q.x + b * q.y - lo) / w)];
  std::size_t best = 0, at = 0, run = 0;
  for (std::size_t k = 0; k < hist.size(); ++k) {
    run += hist[k];
    if (k >= 6) run -= hist[k - 6];
    if (run > best) {
      best = run;
      at = k;
    }
  }
  return {lo + (static_cast<double>(at) - 2.5) * w, best};
}

// The floor both paths use, a function of the band alone, so that both cut
// the floor at the same plane: the level plane within floor_max_tilt that
// holds the most points of an even sample of the band (ransac_sample points)
// within floor_threshold, by a search over slopes (coarse, then fine), then
// refine_floor on the band. Each path used to start refine_floor from its own
// RANSAC plane; where the floor's tilt is weakly held (the room scans, whose
// floor points lie mostly within half a metre of the scanner: planes 7
// degrees apart hold as many) the two settled on planes degrees apart, and
// floor noise crossed the threshold into a zone one path had and not the
// other (docs/perception.md).
PlaneFit find_floor(const std::vector<Point3>& band, const OgtParams& p, std::vector<Point3>& sample,
                    std::vector<int>& inliers) {
  thread_local std::vector<std::uint32_t> hist;
  sample.clear();
  inliers.clear();
  const std::size_t step = std::max<std::size_t>(1, band.size() / p.ransac_sample);
  for (std::size_t i = 0; i < band.size(); i += step) sample.push_back(band[i]);
  PlaneFit f;
  if (sample.size() < 3) return f;
  const double max_slope = std::tan(p.floor_max_tilt);
  double ba = 0, bb = 0, bc = 0;
  std::size_t bn = 0;
  auto search = [&](double ca, double cb, double half, double grid) {
    const int k = static_cast<int>(std::ceil(half / grid - 1e-9));
    for (int i = -k; i <= k; ++i)
      for (int j = -k; j <= k; ++j) {
        const double a = ca + i * grid, b = cb + j * grid;
        if (std::hypot(a, b) > max_slope + 1e-12) continue;
        const auto [c, n] = best_level(sample, a, b, p.floor_threshold, hist);
        if (n > bn) {
          bn = n;
          ba = a;
          bb = b;
          bc = c;
        }
      }
  };
  search(0, 0, max_slope, 0.02);
  search(ba, bb, 0.02, 0.004);
  const double norm = std::sqrt(1 + ba * ba + bb * bb);
  f.ok = true;
  f.coeffs = {ba / norm, bb / norm, 1 / norm, -bc / norm};
  refine_floor(band, f, p);
  for (std::size_t i = 0; i < sample.size(); ++i)
    if (std::abs(height_of(f.coeffs, sample[i])) <= p.floor_threshold) inliers.push_back(static_cast<int>(i));
  f.inliers = inliers.size();
  return f;
}

// A floor is a large share of the points it was fitted on, and a surface: a
// few stray points, or the strip where a wall meets the band, are not one.
bool is_floor_surface(const PlaneFit& f, const std::vector<Point3>& fitted, const std::vector<int>& inliers) {
  if (!f.ok || f.inliers < std::max<std::size_t>(30, fitted.size() / 10)) return false;
  std::vector<float> xy;
  for (int i : inliers) {
    xy.push_back(fitted[static_cast<std::size_t>(i)].x);
    xy.push_back(fitted[static_cast<std::size_t>(i)].y);
  }
  const detail::Rect2 r = detail::min_area_rect(xy);
  return std::min(r.w, r.h) >= kMinFloorWidth;
}

// The points near z = 0, where the floor is looked for.
void floor_band(const std::vector<Point3>& pts, const OgtParams& p, std::vector<Point3>& low) {
  const double band = p.floor_max_offset + p.ransac_distance + 0.05;
  low.clear();
  for (const auto& q : pts)
    if (std::abs(q.z) <= band) low.push_back(q);
}

// The floor of both paths: find_floor on the band around z = 0 (into low),
// checked to be a surface and an acceptable floor. False: no floor, the
// reason in res.message; true: f is the floor, res.floor_found and res.plane
// are set.
bool floor_step(const std::vector<Point3>& pts, const OgtParams& p, const Point3& sensor, std::vector<Point3>& low,
                PlaneFit& f, OgtResult& res) {
  floor_band(pts, p, low);
  std::vector<Point3> sample;
  std::vector<int> inliers;
  f = find_floor(low, p, sample, inliers);
  if (!is_floor_surface(f, sample, inliers)) {
    res.message = no_floor_message(p);
    return false;
  }
  if (!accept_floor(f, p, sensor, res.message)) return false;
  res.floor_found = true;
  res.plane = f.coeffs;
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

// A frame on a plane: z its unit normal towards the viewer, the origin the
// viewer's foot on the plane, x the viewer's forward axis projected on the
// plane (any horizontal axis if it looks straight along the normal).
struct PlaneFrame {
  double ex[3], ey[3], n[3], foot[3];
  Point3 apply(const Point3& q) const {
    const double d[3] = {q.x - foot[0], q.y - foot[1], q.z - foot[2]};
    return {static_cast<float>(d[0] * ex[0] + d[1] * ex[1] + d[2] * ex[2]),
            static_cast<float>(d[0] * ey[0] + d[1] * ey[1] + d[2] * ey[2]),
            static_cast<float>(d[0] * n[0] + d[1] * n[1] + d[2] * n[2])};
  }
};

PlaneFrame plane_frame(std::array<double, 4> c, const Point3& o, const double (&fwd)[3]) {
  if (height_of(c, o) < 0)
    for (double& v : c) v = -v;
  PlaneFrame f{};
  for (int i = 0; i < 3; ++i) f.n[i] = c[i];
  const double* n = f.n;
  double dot = fwd[0] * n[0] + fwd[1] * n[1] + fwd[2] * n[2];
  double* ex = f.ex;
  for (int i = 0; i < 3; ++i) ex[i] = fwd[i] - dot * n[i];
  double len = std::sqrt(ex[0] * ex[0] + ex[1] * ex[1] + ex[2] * ex[2]);
  if (len < 1e-6) {
    const double alt[3] = {std::abs(n[0]) < 0.9 ? 1.0 : 0.0, std::abs(n[0]) < 0.9 ? 0.0 : 1.0, 0.0};
    dot = alt[0] * n[0] + alt[1] * n[1];
    for (int i = 0; i < 3; ++i) ex[i] = alt[i] - dot * n[i];
    len = std::sqrt(ex[0] * ex[0] + ex[1] * ex[1] + ex[2] * ex[2]);
  }
  for (int i = 0; i < 3; ++i) ex[i] /= len;
  f.ey[0] = n[1] * ex[2] - n[2] * ex[1];
  f.ey[1] = n[2] * ex[0] - n[0] * ex[2];
  f.ey[2] = n[0] * ex[1] - n[1] * ex[0];
  const double h = height_of(c, o);
  f.foot[0] = o.x - h * n[0];
  f.foot[1] = o.y - h * n[1];
  f.foot[2] = o.z - h * n[2];
  return f;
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
  // x axis: the sensor's forward (its z) projected on the plane.
  const double fwd[3] = {sensor.m[0][2], sensor.m[1][2], sensor.m[2][2]};
  const PlaneFrame frame = plane_frame(f.coeffs, sensor.origin(), fwd);
  for (auto& q : pts) q = frame.apply(q);
  return true;
}

struct Scratch {
  std::vector<Point3> pts, low, obs;
  std::vector<float> heights;
  std::vector<int> labels;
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

std::optional<std::array<double, 4>> fit_plane(const std::vector<Point3>& points, double distance) {
  if (!pos(distance)) throw std::invalid_argument("fit_plane: distance must be a number of metres > 0");
  const PlaneFit f = detail::ransac_plane(points, distance, 1000, false, 0);
  if (!f.ok) return std::nullopt;
  return f.coeffs;
}

SensorPose pose_from_plane(const std::array<double, 4>& plane) {
  const double norm = std::sqrt(plane[0] * plane[0] + plane[1] * plane[1] + plane[2] * plane[2]);
  if (!(norm > 0) || !std::isfinite(norm) || !std::isfinite(plane[3]))
    throw std::invalid_argument("pose_from_plane: the plane's coefficients must be finite with a non-zero normal");
  const std::array<double, 4> c{plane[0] / norm, plane[1] / norm, plane[2] / norm, plane[3] / norm};
  if (std::abs(c[3]) < 1e-6) throw std::invalid_argument("pose_from_plane: the sensor lies on the plane");
  const PlaneFrame f = plane_frame(c, Point3{}, {0.0, 0.0, 1.0});
  // R's rows are the frame's axes; R = Rz(yaw) Ry(pitch) Rx(roll).
  SensorPose pose;
  pose.z = std::abs(c[3]);
  pose.pitch = -std::asin(std::clamp(f.n[0], -1.0, 1.0));
  pose.roll = std::atan2(f.n[1], f.n[2]);
  pose.yaw = std::atan2(f.ey[0], f.ex[0]);
  return pose;
}

OgtResult detect_obstacles(const Cloud& cloud, const SensorPose& pose, const OgtParams& p) {
  validate(p);
  OgtResult res;
  res.input_points = cloud.points.size();
  const Transform t = to_transform(pose);
  const int stride = p.stride != 0 ? p.stride : 1;
  // 1. Subsample if asked (strided rows and columns of an organized cloud)
  //    and move the finite points to the map frame. Full resolution by
  //    default: on real clouds stride 2 already splits and joins clusters
  //    the baseline does not (docs/perception.md).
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

  // 2. The floor: the step both paths share (floor_step).
  PlaneFit f;
  if (!floor_step(pts, p, sensor, scratch.low, f, res)) return res;

  // 3. Obstacle points: above the floor threshold, below max_height, in
  //    range; grouped as Euclidean clustering at cluster_tolerance groups
  //    them (in 3D, as the baseline), on a hash grid rather than a KdTree.
  std::vector<Point3>& obs = scratch.obs;
  std::vector<float>& heights = scratch.heights;
  obs.clear();
  heights.clear();
  const double r2 = p.max_range * p.max_range;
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
  }
  res.floor_points = static_cast<std::size_t>(std::llround(floor_count * weight));
  res.obstacle_points = static_cast<std::size_t>(std::llround(obs.size() * weight));
  if (obs.empty()) {
    res.message = "nothing above the floor";
    return res;
  }
  std::vector<int>& labels = scratch.labels;
  const int n = detail::euclidean_labels(obs, p.cluster_tolerance, labels);
  std::vector<Cluster> clusters(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < obs.size(); ++i) {
    Cluster& c = clusters[static_cast<std::size_t>(labels[i])];
    ++c.count;
    c.top = std::max<double>(c.top, heights[i]);
  }
  for (std::size_t i = 0; i < obs.size(); ++i) {
    Cluster& c = clusters[static_cast<std::size_t>(labels[i])];
    if (static_cast<double>(c.count) * weight < static_cast<double>(p.min_cluster_points)) continue;
    c.xy.push_back(obs[i].x);
    c.xy.push_back(obs[i].y);
  }
  for (const Cluster& c : clusters)
    if (!c.xy.empty()) res.zones.push_back(box_of(c, f.coeffs, weight, p));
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
  // The same floor as the fast path: the paths differ in what comes after.
  std::vector<Point3> low;
  PlaneFit f;
  if (!floor_step(pts, p, sensor, low, f, res)) return res;
  std::vector<int> inliers;
  // The floor: the points within floor_threshold of that plane.
  inliers.clear();
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (std::abs(height_of(f.coeffs, pts[i])) <= p.floor_threshold) inliers.push_back(static_cast<int>(i));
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
