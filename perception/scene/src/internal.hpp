// Pieces shared by the scene algorithms (internal to hestia_perception_scene).
// PCL is used only in pcl_ops.cpp and pcd_io.cpp; OpenCV only in zones.cpp.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "hestia/perception/cloud.hpp"
#include "hestia/perception/zones.hpp"

namespace hestia::perception::detail {

struct PlaneFit {
  bool ok = false;
  std::array<double, 4> coeffs{0, 0, 1, 0};  // unit normal, a x + b y + c z + d = 0
  std::size_t inliers = 0;
};

// RANSAC plane (PCL SACSegmentation, coefficients refined on the inliers).
// With `axis_z`, only planes whose normal is within eps_angle of z
// (SACMODEL_PERPENDICULAR_PLANE). PCL's fixed seed: repeatable.
PlaneFit ransac_plane(const std::vector<Point3>& points, double distance, int iterations, bool axis_z,
                      double eps_angle, std::vector<int>* inliers = nullptr);

// PCL ExtractIndices (negative) of the plane's inliers, then KdTree
// EuclideanClusterExtraction: indices into `points` per cluster.
std::vector<std::vector<int>> euclidean_clusters(const std::vector<Point3>& points, double tolerance,
                                                 std::size_t min_size);

// What SACSegmentation's refinement does to its model, on any plane: the
// least-squares plane (as PCL SampleConsensusModelPlane::optimizeModelCoefficients)
// of the points within `distance` of `plane`, its normal on the same side.
// Not ok with fewer than 3.
PlaneFit refit_plane(const std::vector<Point3>& points, const std::array<double, 4>& plane, double distance);
// PCL ExtractIndices with setNegative(true).
std::vector<Point3> extract_outliers(const std::vector<Point3>& points, const std::vector<int>& inliers);

// The components of the graph that joins points at most `tolerance` apart
// (the clusters of PCL's EuclideanClusterExtraction, before its size limits),
// on a hash grid (euclidean_grid.cpp): labels[i] in [0, n) for each point,
// numbered in no particular order; returns n.
int euclidean_labels(const std::vector<Point3>& points, double tolerance, std::vector<int>& labels);

// PCL VoxelGrid: one point (the centroid) per occupied voxel of `leaf` metres.
std::vector<Point3> voxel_downsample(const std::vector<Point3>& points, double leaf);

// The minimum-area rectangle of 2D points (x0, y0, x1, y1, ...), OpenCV
// minAreaRect: centre, sides and angle (radians).
struct Rect2 {
  double cx = 0, cy = 0, w = 0, h = 0, angle = 0;
};
Rect2 min_area_rect(const std::vector<float>& xy);

}  // namespace hestia::perception::detail
