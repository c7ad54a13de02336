// Every use of PCL's segmentation templates, in one translation unit
// (PCL's headers are slow to compile). The point type is pcl::PointXYZ, for
// which the Debian PCL ships precompiled instantiations.
#include <pcl/ModelCoefficients.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "internal.hpp"

namespace hestia::perception::detail {

namespace {

pcl::PointCloud<pcl::PointXYZ>::Ptr to_pcl(const std::vector<Point3>& points) {
  auto c = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  c->points.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) c->points[i] = pcl::PointXYZ(points[i].x, points[i].y, points[i].z);
  c->width = static_cast<std::uint32_t>(points.size());
  c->height = 1;
  c->is_dense = true;
  return c;
}

PlaneFit fit(const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud, double distance, int iterations, bool axis_z,
             double eps_angle, std::vector<int>* inliers_out) {
  PlaneFit r;
  if (cloud->size() < 3) return r;
  // PCL seeds its RANSAC generators with 12345 unless asked for a random
  // seed: results are repeatable and no global state is touched.
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(axis_z ? pcl::SACMODEL_PERPENDICULAR_PLANE : pcl::SACMODEL_PLANE);
  if (axis_z) {
    seg.setAxis(Eigen::Vector3f(0, 0, 1));
    seg.setEpsAngle(eps_angle);
  }
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(distance);
  seg.setMaxIterations(iterations);
  seg.setInputCloud(cloud);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coeffs;
  seg.segment(inliers, coeffs);
  if (inliers.indices.empty() || coeffs.values.size() != 4) return r;
  double a = coeffs.values[0], b = coeffs.values[1], c = coeffs.values[2], d = coeffs.values[3];
  const double n = std::sqrt(a * a + b * b + c * c);
  if (!(n > 0) || !std::isfinite(n)) return r;
  r.ok = true;
  r.coeffs = {a / n, b / n, c / n, d / n};
  r.inliers = inliers.indices.size();
  if (inliers_out) *inliers_out = std::move(inliers.indices);
  return r;
}

}  // namespace

PlaneFit ransac_plane(const std::vector<Point3>& points, double distance, int iterations, bool axis_z,
                      double eps_angle, std::vector<int>* inliers) {
  return fit(to_pcl(points), distance, iterations, axis_z, eps_angle, inliers);
}

PlaneFit refit_plane(const std::vector<Point3>& points, const std::array<double, 4>& plane, double distance) {
  // What SampleConsensusModelPlane::selectWithinDistance and
  // optimizeModelCoefficients compute (the normal: the covariance's
  // eigenvector of the smallest eigenvalue), in one pass without copying the
  // points into a PCL cloud, in double precision.
  PlaneFit r;
  Eigen::Matrix3d sum_sq = Eigen::Matrix3d::Zero();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (const auto& p : points) {
    const double h = plane[0] * p.x + plane[1] * p.y + plane[2] * p.z + plane[3];
    if (std::abs(h) > distance) continue;
    const Eigen::Vector3d v(p.x, p.y, p.z);
    sum += v;
    sum_sq += v * v.transpose();
    ++n;
  }
  if (n < 3) return r;
  const Eigen::Vector3d mean = sum / static_cast<double>(n);
  const Eigen::Matrix3d cov = sum_sq / static_cast<double>(n) - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  if (eig.info() != Eigen::Success) return r;
  Eigen::Vector3d normal = eig.eigenvectors().col(0);
  if (normal.dot(Eigen::Vector3d(plane[0], plane[1], plane[2])) < 0) normal = -normal;
  r.ok = true;
  r.coeffs = {normal[0], normal[1], normal[2], -normal.dot(mean)};
  r.inliers = n;
  return r;
}

std::vector<Point3> extract_outliers(const std::vector<Point3>& points, const std::vector<int>& inliers) {
  auto cloud = to_pcl(points);
  auto idx = pcl::make_shared<pcl::PointIndices>();
  idx->indices = inliers;
  pcl::ExtractIndices<pcl::PointXYZ> extract;
  extract.setInputCloud(cloud);
  extract.setIndices(idx);
  extract.setNegative(true);
  pcl::PointCloud<pcl::PointXYZ> rest;
  extract.filter(rest);
  std::vector<Point3> out(rest.size());
  for (std::size_t i = 0; i < rest.size(); ++i) out[i] = {rest[i].x, rest[i].y, rest[i].z};
  return out;
}

std::vector<std::vector<int>> euclidean_clusters(const std::vector<Point3>& points, double tolerance,
                                                 std::size_t min_size) {
  std::vector<std::vector<int>> out;
  if (points.empty()) return out;
  auto cloud = to_pcl(points);
  auto tree = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
  tree->setInputCloud(cloud);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(tolerance);
  ec.setMinClusterSize(static_cast<pcl::uindex_t>(min_size));
  ec.setMaxClusterSize(std::numeric_limits<pcl::uindex_t>::max());
  ec.setSearchMethod(tree);
  ec.setInputCloud(cloud);
  std::vector<pcl::PointIndices> clusters;
  ec.extract(clusters);
  for (auto& c : clusters) out.push_back(std::move(c.indices));
  return out;
}

std::vector<Point3> voxel_downsample(const std::vector<Point3>& points, double leaf) {
  if (points.empty()) return {};
  auto cloud = to_pcl(points);
  pcl::VoxelGrid<pcl::PointXYZ> vg;
  vg.setInputCloud(cloud);
  const float l = static_cast<float>(leaf);
  vg.setLeafSize(l, l, l);
  pcl::PointCloud<pcl::PointXYZ> out;
  vg.filter(out);
  std::vector<Point3> r(out.size());
  for (std::size_t i = 0; i < out.size(); ++i) r[i] = {out[i].x, out[i].y, out[i].z};
  return r;
}

}  // namespace hestia::perception::detail
