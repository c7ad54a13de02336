// Obstacles over the Ground Tracker (OGT, thesis 4.3.2.1): hazard boxes for
// everything that stands on the floor, from one point cloud.
//
// Steps: the cloud is moved to the map frame with the sensor pose; the floor
// plane is found by a search over level planes on a subsample of the band
// around z = 0, refined by least squares, and checked to be near horizontal
// and near z = 0; points within floor_threshold of it (and below
// it) are dropped, as are points above max_height; the rest are projected on
// the floor and grouped into clusters; each cluster of at least
// min_cluster_points points becomes an oriented rectangle (OpenCV
// minAreaRect) extruded from the floor to the cluster's top.
//
// Two implementations give the same zones, on the synthetic scenes and on
// real cluttered clouds (docs/perception.md, docs/benchmarks.md):
// - detect_obstacles: the fast one. Euclidean clustering at cluster_tolerance (the same components as the
//   baseline's) on a hash grid of cubes instead of a KdTree. Optional
//   strided subsampling of organized clouds (stride; off by default).
// - detect_obstacles_baseline: the straightforward PCL pipeline after the
//   floor (ExtractIndices, KdTree EuclideanClusterExtraction at full
//   resolution), kept as the reference and for the benchmark.
// Both find the floor with the same search, a function of the band alone, so
// that they cut it at the same plane.
//
// Contract: units metres, zones in the map frame (or, with
// FloorPrior::DominantPlane, in the plane's frame: see below). Never throws
// for bad data: an empty cloud, all NaN, or no acceptable floor gives a
// result with floor_found false, no zones and a message. Throws
// std::invalid_argument for invalid parameters (naming the parameter).
// Reentrant: no shared state; detect_obstacles keeps per-thread scratch
// buffers (a few MB for a 640x480 frame) between calls.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "hestia/perception/cloud.hpp"
#include "hestia/perception/zones.hpp"

namespace hestia::perception {

struct OgtParams {
  enum class FloorPrior {
    // The floor is the plane near z = 0 in the map frame, tilted at most
    // floor_max_tilt; the sensor pose must be right.
    MapFloor,
    // The largest plane, whatever its pose (for clouds without a pose, such
    // as the PCL sample scenes): "up" is the plane normal towards the sensor
    // origin, zones are given in a frame whose z is that normal, whose
    // origin is the sensor's foot on the plane, and whose x is the sensor's
    // forward axis (z) projected onto the plane.
    DominantPlane,
  };
  FloorPrior floor_prior = FloorPrior::MapFloor;
  double floor_threshold = 0.03;   // m: points at most this high above the floor are floor
  double floor_max_offset = 0.10;  // m: |height of the floor plane at the sensor's foot| allowed
  double floor_max_tilt = 0.175;   // rad (10 degrees): allowed angle of the floor's normal to z
  double ransac_distance = 0.02;   // m: RANSAC inlier distance (FloorPrior::DominantPlane)
  int ransac_iterations = 200;     // (FloorPrior::DominantPlane)
  std::size_t ransac_sample = 4000;  // points the floor is searched on (and DominantPlane's RANSAC)
  double cluster_tolerance = 0.05;   // m: Euclidean clustering tolerance (both paths)
  std::size_t min_cluster_points = 200;  // at full resolution (thesis: 200)
  double max_height = 2.0;  // m above the floor: higher points (ceilings, lamps) are ignored
  double max_range = 8.0;   // m from the sensor, horizontally: farther points are ignored
  // Fast path: use every stride-th column and row of an organized cloud
  // (every stride^2-th point of an unorganized one); 0 (the default) is 1,
  // every point. Faster, but on real clouds stride 2 already splits or joins
  // some clusters the baseline does not.
  int stride = 0;
  std::string kind = "obstacle";
};

struct OgtResult {
  bool floor_found = false;
  std::string message;                     // why no floor / zero zones, for people
  std::array<double, 4> plane{0, 0, 1, 0};  // a x + b y + c z + d = 0 (unit normal, up), map frame
  std::size_t input_points = 0, finite_points = 0, floor_points = 0, obstacle_points = 0;
  std::vector<Zone> zones;  // boxes, sorted by x then y of their centres
};

void validate(const OgtParams& params);  // throws std::invalid_argument

OgtResult detect_obstacles(const Cloud& cloud, const SensorPose& pose, const OgtParams& params = {});
OgtResult detect_obstacles_baseline(const Cloud& cloud, const SensorPose& pose, const OgtParams& params = {});

// The plane a x + b y + c z + d = 0 (unit normal) through most of `points`
// (RANSAC, inliers within `distance` metres, coefficients refined on the
// inliers; PCL's fixed seed, so repeatable), in the points' frame; nullopt
// for fewer than 3 points or no plane.
std::optional<std::array<double, 4>> fit_plane(const std::vector<Point3>& points, double distance = 0.01);

// The sensor pose a robot's TF would give if `plane` (in the sensor's frame,
// as fit_plane gives it) were the floor: the map's z is the plane's normal
// towards the sensor, its origin the sensor's foot on the plane, its x the
// sensor's forward axis (z, as in an optical frame) projected on the plane.
// The pose is of the cloud's own frame (optical false). Throws
// std::invalid_argument if the sensor lies on the plane.
SensorPose pose_from_plane(const std::array<double, 4>& plane);

}  // namespace hestia::perception
