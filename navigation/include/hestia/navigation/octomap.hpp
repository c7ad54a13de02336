// A 3D occupancy map (OctoMap) built from point clouds, saved and loaded as
// .bt files, and projected to a 2D occupancy grid over the robot's height
// band (which map.hpp's save_map_yaml() writes for `hestia plan --map`).
//
// Contract
// - Units and frames: metres and radians. Points are given in the frame of
//   the cloud (e.g. a camera's optical frame: z forward, x right, y down);
//   SensorPose is the pose of that frame in the map frame (REP-103: x east,
//   y north, z up), roll about x, then pitch about y, then yaw about z
//   (R = Rz(yaw) Ry(pitch) Rx(roll), as OctoMap's pose6d and ROS). The
//   sensor is at the frame's origin. A camera optical frame looking along
//   map x from height h is {0, 0, h, -pi/2, 0, -pi/2}.
// - insert(): each point is a beam end from the sensor: cells along the
//   beam become more likely free, the end cell more likely occupied
//   (OctoMap's default sensor model: hit 0.7, miss 0.4, clamped to
//   [0.12, 0.97]). Non-finite points (NaN in organized clouds) are skipped.
//   With max_range > 0, longer beams are cut there and mark no obstacle.
//   Within one insert() each voxel is updated at most once, occupied
//   winning over free (as OctoMap's insertPointCloud). The default method
//   (InsertMethod::RayCache) gives at least 98 % of the voxels the state
//   OctoMap's plain insertPointCloud gives them (measured by
//   compare_voxels(), pinned by tests/navigation/octomap_agreement_test.cpp).
// - project(z_min, z_max): a cell of the grid (the octree's resolution,
//   aligned with its voxels) is occupied when any occupied voxel in the band
//   lies over it, free when only free voxels do, unknown (-1) otherwise.
// - Errors: bad arguments throw std::invalid_argument; files that cannot be
//   read or written throw MapError naming the file and what to do.
// - Thread safety: const members may be called from several threads at
//   once; insert() needs exclusive access. OctoMap itself may use OpenMP
//   inside one insert().
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <vector>

#include "hestia/navigation/map.hpp"

namespace octomap {
class OcTree;
class Pointcloud;
class OcTreeKey;
}  // namespace octomap
namespace octomath {
class Pose6D;
}
namespace pcl {
struct PointXYZ;
template <typename PointT>
class PointCloud;
}  // namespace pcl

namespace hestia::navigation {

struct Point3 {
  float x = 0, y = 0, z = 0;
};

struct SensorPose {
  double x = 0, y = 0, z = 0;           // metres, map frame
  double roll = 0, pitch = 0, yaw = 0;  // radians
};

// How insert() traces the beams (measured in docs/benchmarks.md, "OctoMap
// at camera rate").
enum class InsertMethod {
  // Hestia's default. Each beam is traced back from its end towards the
  // sensor and stops after ray_cache_stop voxels in a row that other beams
  // of the same frame have already carved free (nearer the sensor the beams
  // of a frame overlap, so the rest of the way is carved already); the
  // carved voxels are kept in a bit grid around the sensor, and the octree
  // is updated in one pass over them in key (Morton) order, inner nodes and
  // pruning included. Ignores discretize and free_ray_cube. Memory: two bits
  // per voxel of the box the beams span (1 MB for a 4 m range at 0.05 m).
  // Falls back to InsertMethod::OctoMap when that box holds more than 2^28
  // voxels (whole beams of a huge scan at a fine resolution) or reaches the
  // edge of the tree's key range.
  RayCache,
  // OctoMap's own insertPointCloud (lazy evaluation, one
  // updateInnerOccupancy() after), with discretize and free_ray_cube below.
  OctoMap,
};

struct InsertOptions {
  double max_range = 4.0;  // metres; <= 0: whole beams
  bool discretize = true;  // InsertMethod::OctoMap: one ray per end voxel (computeDiscreteUpdate)
  // > 0: before inserting, keep one point (the first) per cube of this side
  // (metres, in the cloud's frame); 0: every point.
  double downsample = 0;
  // > 0 (and discretize): every end voxel is marked occupied, but free
  // space is traced only along one beam per cube of this side (metres, map
  // frame) around the beam ends: near the sensor the beams overlap anyway.
  // 0: one beam per end voxel (OctoMap's computeDiscreteUpdate). Measured
  // (docs/benchmarks.md): 0.15 m is 2.6x faster but loses half the free
  // space seen, so it is off by default.
  double free_ray_cube = 0;
  InsertMethod method = InsertMethod::RayCache;
  // InsertMethod::RayCache: a beam stops after this many voxels in a row
  // that the frame has already carved; 0: never (every beam traced whole,
  // the same free space as OctoMap's insertPointCloud, 2.5x slower). Fewer
  // lose free space: on a 320 x 240 frame at 0.05 m, 1 keeps 57 % of the
  // voxels plain insertion marks, 8 keeps 98.7 %, 12 99.7 %
  // (docs/benchmarks.md).
  int ray_cache_stop = 12;
};

struct InsertStats {
  std::size_t points = 0;    // given
  std::size_t inserted = 0;  // finite, after downsampling
  double ms = 0;             // wall time of the insertion
};

// Voxel by voxel (at the finest resolution, pruned leaves counted as the
// voxels they stand for), how two maps of the same resolution agree: over
// the voxels known (free or occupied) in either map, how many have the
// same state in both. Unknown in one and known in the other counts as a
// disagreement.
struct VoxelAgreement {
  std::size_t reference_known = 0;  // voxels free or occupied in the reference
  std::size_t other_known = 0;      // ... in the other map
  std::size_t union_known = 0;      // known in either
  std::size_t same = 0;             // known in both, with the same state
  std::size_t flipped = 0;          // free in one, occupied in the other
  std::size_t reference_only = 0;   // known in the reference, unknown in the other
  std::size_t other_only = 0;       // unknown in the reference, known in the other
  // same / union_known (1 when neither map knows anything).
  double fraction() const { return union_known ? static_cast<double>(same) / static_cast<double>(union_known) : 1.0; }
  // same / reference_known: the share of the reference's known voxels the
  // other map marks the same way (1 for an empty reference).
  double of_reference() const {
    return reference_known ? static_cast<double>(same) / static_cast<double>(reference_known) : 1.0;
  }
};

class OctoMap3D {
 public:
  // resolution: metres per voxel, in (0, 10]. Throws std::invalid_argument.
  explicit OctoMap3D(double resolution = 0.05);
  OctoMap3D(OctoMap3D&&) noexcept;
  OctoMap3D& operator=(OctoMap3D&&) noexcept;
  ~OctoMap3D();

  // Reads a binary OctoMap (.bt, as octomap's writeBinary / octomap_saver
  // write). Throws MapError.
  static OctoMap3D load(const std::filesystem::path& bt);
  // Throws MapError.
  void save(const std::filesystem::path& bt) const;

  InsertStats insert(const std::vector<Point3>& points, const SensorPose& pose, const InsertOptions& options = {});

  double resolution() const;
  std::size_t leaf_count() const;
  std::size_t memory_bytes() const;
  // Known volume (m³) of the free and of the occupied leaves.
  double free_volume() const;
  double occupied_volume() const;
  // Bounds of the known space; false when nothing is known yet.
  bool bounds(Point3& min, Point3& max) const;
  // Free, Occupied, or Unknown (never observed) at a point.
  CellState state(double x, double y, double z) const;

  // The 2D grid over z in [z_min, z_max] (z_min < z_max). An empty map
  // gives a 1 x 1 unknown grid.
  OccupancyMap project(double z_min, double z_max) const;

  // The underlying tree, for callers that need OctoMap's own API.
  const octomap::OcTree& tree() const { return *tree_; }

 private:
  explicit OctoMap3D(std::unique_ptr<octomap::OcTree> tree);
  void insert_coarse_rays(const octomap::Pointcloud& cloud, const octomath::Pose6D& frame, const InsertOptions& o);
  bool insert_ray_cache(const octomap::Pointcloud& cloud, const octomath::Pose6D& frame, const InsertOptions& o);
  std::unique_ptr<octomap::OcTree> tree_;
};

// Compares two maps voxel by voxel (VoxelAgreement). Throws
// std::invalid_argument when their resolutions differ. Cost: one lookup per
// known voxel of either map (about a second per million voxels).
VoxelAgreement compare_voxels(const OctoMap3D& reference, const OctoMap3D& other);

// Reads the x, y, z of every point of a PCD file (ascii, binary or
// binary_compressed; any point type with x, y, z). Throws MapError. PCL is
// used only in this function's translation unit (pcd_io.cpp).
std::vector<Point3> read_pcd(const std::filesystem::path& pcd);

// A frame from perception as points for insert() (NaNs kept: insert()
// skips them). Include <pcl/point_cloud.h> and <pcl/point_types.h> to call
// it; defined in pcd_io.cpp.
std::vector<Point3> to_points(const pcl::PointCloud<pcl::PointXYZ>& cloud);

}  // namespace hestia::navigation
