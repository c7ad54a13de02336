// InsertMethod::RayCache (Hestia's default) against OctoMap's plain
// insertPointCloud with the same 4 m range, on frame sequences: at least
// 98 % of the voxels known (free or occupied) in either map must have the
// same state in both (compare_voxels(), at the finest resolution). Speed is
// measured in bench/nav_bench.cpp, not here.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "depth_room.hpp"
#include "hestia/navigation/octomap.hpp"
#include "test_util.hpp"

namespace hestia::navigation {
namespace {

namespace fs = std::filesystem;

InsertOptions plain() {
  InsertOptions o;  // the default 4 m range
  o.method = InsertMethod::OctoMap;
  o.discretize = false;
  return o;
}

std::string describe(const VoxelAgreement& a) {
  return "union " + std::to_string(a.union_known) + ", same " + std::to_string(a.same) + " (" +
         std::to_string(a.fraction()) + "), plain known " + std::to_string(a.reference_known) + ", ray cache known " +
         std::to_string(a.other_known) + ", flipped " + std::to_string(a.flipped) + ", plain only " +
         std::to_string(a.reference_only) + ", ray cache only " + std::to_string(a.other_only);
}

// 320 x 240 noisy frames of the furnished room along the robot's walk,
// every third pose of living_room_walk (12 cm apart), 10 frames.
std::vector<test::DepthFrame> walk_frames() {
  std::vector<test::DepthFrame> out;
  const auto poses = test::living_room_walk(30);
  for (std::size_t i = 0; i < poses.size(); i += 3)
    out.push_back(test::render(test::living_room(), poses[i], 320, 240, true, 1000 + static_cast<unsigned>(i)));
  return out;
}

VoxelAgreement agreement_after(const std::vector<test::DepthFrame>& frames, const InsertOptions& fast) {
  OctoMap3D reference(0.05), other(0.05);
  for (const auto& f : frames) {
    reference.insert(f.points, f.pose, plain());
    other.insert(f.points, f.pose, fast);
  }
  return compare_voxels(reference, other);
}

TEST(OctoMapAgreement, RayCacheMarksWhatPlainInsertionMarksOnAFurnishedRoomWalk) {
  const VoxelAgreement a = agreement_after(walk_frames(), InsertOptions{});
  EXPECT_GT(a.union_known, 150000u) << describe(a);  // the walk sees a third of the room
  EXPECT_LT(a.flipped, a.union_known / 1000) << describe(a);
  EXPECT_GE(a.fraction(), 0.98) << describe(a);
  EXPECT_GE(a.of_reference(), 0.98) << describe(a);
}

TEST(OctoMapAgreement, RayCacheWithoutStoppingIsPlainInsertion) {
  // Every beam traced whole: the bit grid and the one-pass tree update
  // alone, which must change nothing (a beam traced backwards can differ
  // from OctoMap's forward trace only where it grazes a voxel corner).
  InsertOptions whole;
  whole.ray_cache_stop = 0;
  const VoxelAgreement a = agreement_after(walk_frames(), whole);
  EXPECT_GE(a.fraction(), 0.999) << describe(a);
}

TEST(OctoMapAgreement, RayCacheUpdatesAMapLoadedFromBt) {
  // writeBinary() leaves a pruned, maximum-likelihood tree: the one-pass
  // update must split pruned nodes where an update changes them.
  const auto frames = walk_frames();
  OctoMap3D first(0.05);
  for (std::size_t i = 0; i < frames.size() / 2; ++i) first.insert(frames[i].points, frames[i].pose, plain());
  const fs::path bt = fs::temp_directory_path() / ("hestia_nav_agreement_" + std::to_string(::getpid()) + ".bt");
  first.save(bt);
  OctoMap3D reference = OctoMap3D::load(bt), other = OctoMap3D::load(bt);
  fs::remove(bt);
  // The first frames again (their free space is clamped and pruned by now),
  // then the rest.
  for (const auto& f : frames) {
    reference.insert(f.points, f.pose, plain());
    other.insert(f.points, f.pose, InsertOptions{});
  }
  const VoxelAgreement a = compare_voxels(reference, other);
  EXPECT_GE(a.fraction(), 0.98) << describe(a);
}

TEST(OctoMapAgreement, RayCacheMarksWhatPlainInsertionMarksOnARealKinectFrame) {
  // capture0001.pcd: a real 640 x 480 organized Kinect frame (PCL's test
  // data), every second row and column (320 x 240), seen from five poses of
  // a camera 1.1 m up moving forward and turning (the same frame: a robot
  // looking at the same scene while it moves).
  const fs::path pcd = fs::path(HESTIA_SOURCE_DIR) / ".." / "shared" / "data" / "pcl" / "capture0001.pcd";
  if (!fs::exists(pcd)) GTEST_SKIP() << "../shared/data/pcl/capture0001.pcd absent";
  const std::vector<Point3> full = read_pcd(pcd);
  ASSERT_EQ(full.size(), 640u * 480u);
  std::vector<Point3> qvga;
  for (int v = 0; v < 480; v += 2)
    for (int u = 0; u < 640; u += 2) qvga.push_back(full[static_cast<std::size_t>(v * 640 + u)]);
  OctoMap3D reference(0.05), other(0.05);
  for (int i = 0; i < 5; ++i) {
    const SensorPose pose = test::camera_pose(0.1 * i, 0.02 * i, 1.1, 0.03 * i, 0.1);
    reference.insert(qvga, pose, plain());
    other.insert(qvga, pose, InsertOptions{});
  }
  const VoxelAgreement a = compare_voxels(reference, other);
  EXPECT_GT(a.union_known, 20000u) << describe(a);
  EXPECT_GE(a.fraction(), 0.98) << describe(a);
  EXPECT_GE(a.of_reference(), 0.98) << describe(a);
}

TEST(OctoMapAgreement, CompareVoxelsCountsEveryKindOfDifference) {
  // One beam along x ending in the voxel at 1 m, and one ending at 0.5 m:
  // the shorter beam's end voxel is occupied where the longer beam's is
  // free, and its map knows nothing beyond.
  OctoMap3D a(0.1), b(0.1);
  a.insert({{1.05f, 0.05f, 0.05f}}, {}, plain());
  b.insert({{0.55f, 0.05f, 0.05f}}, {}, plain());
  const VoxelAgreement v = compare_voxels(a, b);
  // a: free x voxels 0..9, occupied 10. b: free 0..4, occupied 5.
  EXPECT_EQ(v.reference_known, 11u);
  EXPECT_EQ(v.other_known, 6u);
  EXPECT_EQ(v.same, 5u);
  EXPECT_EQ(v.flipped, 1u);
  EXPECT_EQ(v.reference_only, 5u);
  EXPECT_EQ(v.other_only, 0u);
  EXPECT_EQ(v.union_known, 11u);
  EXPECT_NEAR(v.fraction(), 5.0 / 11, 1e-12);
  EXPECT_THROW(compare_voxels(a, OctoMap3D(0.05)), std::invalid_argument);
}

}  // namespace
}  // namespace hestia::navigation
