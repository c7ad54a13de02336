#include "hestia/navigation/octomap.hpp"

#include <octomap/OcTree.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_set>

namespace hestia::navigation {

namespace {

std::unique_ptr<octomap::OcTree> make_tree(double resolution) {
  if (!(resolution > 0 && resolution <= 10) || !std::isfinite(resolution))
    throw std::invalid_argument("octomap resolution must be in (0, 10] metres, e.g. 0.05");
  return std::make_unique<octomap::OcTree>(resolution);
}

bool finite(double v) { return std::isfinite(v); }

}  // namespace

OctoMap3D::OctoMap3D(double resolution) : tree_(make_tree(resolution)) {}
OctoMap3D::OctoMap3D(std::unique_ptr<octomap::OcTree> tree) : tree_(std::move(tree)) {}
OctoMap3D::OctoMap3D(OctoMap3D&&) noexcept = default;
OctoMap3D& OctoMap3D::operator=(OctoMap3D&&) noexcept = default;
OctoMap3D::~OctoMap3D() = default;

OctoMap3D OctoMap3D::load(const std::filesystem::path& bt) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(bt, ec))
    throw MapError(bt, "no such OctoMap file: check the path (a .bt file written by hestia map octomap --out)");
  // readBinary prints to stderr and returns false on a bad file; it does
  // not throw. A 1 cm tree is replaced by the file's own resolution.
  auto tree = std::make_unique<octomap::OcTree>(0.01);
  if (!tree->readBinary(bt.string()))
    throw MapError(bt, "not a binary OctoMap (.bt): write one with hestia map octomap --out FILE.bt");
  return OctoMap3D(std::move(tree));
}

void OctoMap3D::save(const std::filesystem::path& bt) const {
  // writeBinary prunes a copy's worth of structure in place: it is const in
  // spirit (the same occupancy), so cast away const for it.
  if (!const_cast<octomap::OcTree&>(*tree_).writeBinary(bt.string()))
    throw MapError(bt, "cannot write the OctoMap: check that the folder exists and is writable");
}

InsertStats OctoMap3D::insert(const std::vector<Point3>& points, const SensorPose& pose, const InsertOptions& o) {
  for (double v : {pose.x, pose.y, pose.z, pose.roll, pose.pitch, pose.yaw})
    if (!finite(v)) throw std::invalid_argument("sensor pose must be six finite numbers (x, y, z, roll, pitch, yaw)");
  if (!finite(o.max_range)) throw std::invalid_argument("max range must be a finite number (metres; <= 0: none)");
  if (!(o.downsample >= 0) || !finite(o.downsample))
    throw std::invalid_argument("downsample must be a finite number >= 0 (metres)");
  const auto t0 = std::chrono::steady_clock::now();
  InsertStats st;
  st.points = points.size();
  octomap::Pointcloud cloud;
  cloud.reserve(points.size());
  if (o.downsample > 0) {
    // One point per cube, keyed by the cube's integer coordinates.
    const double inv = 1.0 / o.downsample;
    std::unordered_set<std::uint64_t> seen;
    seen.reserve(points.size() / 4 + 16);
    for (const auto& p : points) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
      const auto k = [&](float v) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v * inv)) & 0x1FFFFF); };
      const std::uint64_t key = k(p.x) | (k(p.y) << 21) | (k(p.z) << 42);
      if (seen.insert(key).second) cloud.push_back(p.x, p.y, p.z);
    }
  } else {
    for (const auto& p : points)
      if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) cloud.push_back(p.x, p.y, p.z);
  }
  st.inserted = cloud.size();
  const octomap::pose6d frame(pose.x, pose.y, pose.z, pose.roll, pose.pitch, pose.yaw);
  if (o.discretize && o.free_ray_cube > tree_->getResolution()) {
    insert_coarse_rays(cloud, frame, o);
  } else {
    // lazy_eval: inner nodes are updated once at the end instead of after
    // every voxel (same leaves, measured faster: docs/benchmarks.md).
    tree_->insertPointCloud(cloud, octomap::point3d(0, 0, 0), frame, o.max_range > 0 ? o.max_range : -1.0, true,
                            o.discretize);
    tree_->updateInnerOccupancy();
  }
  st.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

void OctoMap3D::insert_coarse_rays(const octomap::Pointcloud& cloud, const octomath::Pose6D& frame,
                                   const InsertOptions& o) {
  octomap::OcTree& t = *tree_;
  const octomap::point3d origin = frame.trans();
  const double max_range = o.max_range > 0 ? o.max_range : std::numeric_limits<double>::infinity();
  octomap::KeySet occupied, free_cells, cubes;
  const double inv = 1.0 / o.free_ray_cube;
  octomap::KeyRay ray;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const octomap::point3d p = frame.transform(cloud[i]);
    const octomap::point3d d = p - origin;
    const double range = d.norm();
    octomap::point3d end = p;
    if (range > max_range) {
      end = origin + d * static_cast<float>(max_range / range);
    } else {
      octomap::OcTreeKey k;
      if (t.coordToKeyChecked(p, k)) occupied.insert(k);
    }
    // One beam per coarse cube of beam ends (cube keys reuse OcTreeKey's
    // three 16-bit fields, offset so that negative cubes fit).
    const auto cube = [&](float v) { return static_cast<octomap::key_type>(static_cast<int>(std::floor(v * inv)) + 32768); };
    if (!cubes.insert(octomap::OcTreeKey(cube(end.x()), cube(end.y()), cube(end.z()))).second) continue;
    if (t.computeRayKeys(origin, end, ray)) free_cells.insert(ray.begin(), ray.end());
    if (range > max_range) {
      octomap::OcTreeKey k;
      if (t.coordToKeyChecked(end, k)) free_cells.insert(k);
    }
  }
  for (const auto& k : free_cells)
    if (!occupied.count(k)) t.updateNode(k, false, true);
  for (const auto& k : occupied) t.updateNode(k, true, true);
  t.updateInnerOccupancy();
}

double OctoMap3D::free_volume() const {
  double v = 0;
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it)
    if (!tree_->isNodeOccupied(*it)) v += std::pow(it.getSize(), 3);
  return v;
}

double OctoMap3D::occupied_volume() const {
  double v = 0;
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it)
    if (tree_->isNodeOccupied(*it)) v += std::pow(it.getSize(), 3);
  return v;
}

double OctoMap3D::resolution() const { return tree_->getResolution(); }
std::size_t OctoMap3D::leaf_count() const { return tree_->getNumLeafNodes(); }
std::size_t OctoMap3D::memory_bytes() const { return tree_->memoryUsage(); }

bool OctoMap3D::bounds(Point3& min, Point3& max) const {
  if (tree_->size() == 0) return false;
  double x0 = 0, y0 = 0, z0 = 0, x1 = 0, y1 = 0, z1 = 0;
  tree_->getMetricMin(x0, y0, z0);
  tree_->getMetricMax(x1, y1, z1);
  min = {static_cast<float>(x0), static_cast<float>(y0), static_cast<float>(z0)};
  max = {static_cast<float>(x1), static_cast<float>(y1), static_cast<float>(z1)};
  return true;
}

CellState OctoMap3D::state(double x, double y, double z) const {
  const octomap::OcTreeNode* n = tree_->search(x, y, z);
  if (!n) return CellState::Unknown;
  return tree_->isNodeOccupied(n) ? CellState::Occupied : CellState::Free;
}

OccupancyMap OctoMap3D::project(double z_min, double z_max) const {
  if (!finite(z_min) || !finite(z_max) || !(z_min < z_max))
    throw std::invalid_argument("height band must be two finite numbers z_min < z_max (metres)");
  const double res = tree_->getResolution();
  MapMetadata meta;
  meta.resolution = res;
  Point3 lo, hi;
  if (!bounds(lo, hi)) return OccupancyMap(cv::Mat(1, 1, CV_8SC1, cv::Scalar(-1)), meta);
  // The grid's cells are the octree's voxel columns: align the origin with
  // a voxel boundary (OctoMap voxels are [k * res, (k + 1) * res)).
  const double ox = std::floor(lo.x / res + 1e-6) * res, oy = std::floor(lo.y / res + 1e-6) * res;
  const int cols = std::max(1, static_cast<int>(std::lround((hi.x - ox) / res + 0.49)));
  const int rows = std::max(1, static_cast<int>(std::lround((hi.y - oy) / res + 0.49)));
  meta.origin = {ox, oy, 0};
  cv::Mat v(rows, cols, CV_8SC1, cv::Scalar(-1));
  const octomap::point3d bmin(static_cast<float>(lo.x + res / 4), static_cast<float>(lo.y + res / 4),
                              static_cast<float>(std::max(static_cast<double>(lo.z), z_min)));
  const octomap::point3d bmax(static_cast<float>(hi.x - res / 4), static_cast<float>(hi.y - res / 4),
                              static_cast<float>(std::min(static_cast<double>(hi.z), z_max)));
  if (bmin.z() > bmax.z()) return OccupancyMap(v, meta);
  for (auto it = tree_->begin_leafs_bbx(bmin, bmax), end = tree_->end_leafs_bbx(); it != end; ++it) {
    const double half = it.getSize() / 2;
    const double cz = it.getZ();
    if (cz + half <= z_min || cz - half >= z_max) continue;
    const bool occ = tree_->isNodeOccupied(*it);
    const int c0 = static_cast<int>(std::floor((it.getX() - half - ox) / res + 1e-6));
    const int c1 = static_cast<int>(std::floor((it.getX() + half - ox) / res - 1e-6));
    const int r0 = static_cast<int>(std::floor((it.getY() - half - oy) / res + 1e-6));
    const int r1 = static_cast<int>(std::floor((it.getY() + half - oy) / res - 1e-6));
    for (int r = std::max(0, r0); r <= std::min(rows - 1, r1); ++r)
      for (int c = std::max(0, c0); c <= std::min(cols - 1, c1); ++c) {
        std::int8_t& cell = v.at<std::int8_t>(rows - 1 - r, c);  // row 0 at the top (largest y)
        if (occ)
          cell = 100;
        else if (cell == -1)
          cell = 0;
      }
  }
  return OccupancyMap(v, meta);
}

}  // namespace hestia::navigation
