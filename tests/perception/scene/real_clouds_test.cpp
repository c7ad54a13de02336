// The PCL sample clouds (../shared/data/pcl, BSD-3): the dominant plane and
// the clusters above it are found and plausible. What each file shows is
// written down in docs/perception.md.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "hestia/perception/obstacles.hpp"

namespace fs = std::filesystem;
namespace hp = hestia::perception;

namespace {

const fs::path kData = fs::path(HESTIA_SOURCE_DIR) / ".." / "shared" / "data" / "pcl";

// The sample clouds have no map pose: the plane is the dominant one.
hp::OgtResult run(const std::string& name, hp::Cloud* out = nullptr) {
  const hp::Cloud c = hp::load_pcd(kData / name);
  if (out) *out = c;
  hp::OgtParams p;
  p.floor_prior = hp::OgtParams::FloorPrior::DominantPlane;
  return hp::detect_obstacles(c, {}, p);
}

#define NEED_DATA() \
  if (!fs::exists(kData)) GTEST_SKIP() << "../shared/data/pcl absent"

void expect_plane_dominant(const hp::OgtResult& r, double share) {
  ASSERT_TRUE(r.floor_found) << r.message;
  EXPECT_GT(static_cast<double>(r.floor_points), share * static_cast<double>(r.finite_points));
  for (const auto& z : r.zones) {
    EXPECT_GT(z.sz, 0.03);
    EXPECT_LE(z.sz, 2.0 + 1e-6);
    EXPECT_GT(z.points, 199u);
  }
}

}  // namespace

TEST(RealClouds, TableSceneMugIsOneObjectOnTheTable) {
  NEED_DATA();
  hp::Cloud c;
  const auto r = run("table_scene_mug_stereo_textured.pcd", &c);
  EXPECT_TRUE(c.organized());
  EXPECT_EQ(c.width, 640u);
  expect_plane_dominant(r, 0.5);
  ASSERT_EQ(r.zones.size(), 1u);
  const auto& mug = r.zones[0];
  EXPECT_GT(mug.sz, 0.08);  // a mug: about 10 cm high, its handle out to the side
  EXPECT_LT(mug.sz, 0.20);
  EXPECT_GT(mug.sx, 0.06);
  EXPECT_LT(mug.sx, 0.25);
}

TEST(RealClouds, MilkCartonSceneHasTheTallProductsOnTheTable) {
  NEED_DATA();
  const auto r = run("milk_cartoon_all_small_clorox.pcd");
  expect_plane_dominant(r, 0.6);
  int tall = 0;
  for (const auto& z : r.zones)
    if (z.sz > 0.18 && z.sz < 0.35 && z.sx < 0.2) ++tall;
  EXPECT_EQ(tall, 3);  // the milk carton, the Clorox bottle and the third product
}

TEST(RealClouds, CaptureAndPersonStandOnTheFloor) {
  NEED_DATA();
  for (const char* f : {"capture0001.pcd", "person.pcd"}) {
    SCOPED_TRACE(f);
    const auto r = run(f);
    expect_plane_dominant(r, 0.2);
    ASSERT_FALSE(r.zones.empty());
    // The largest cluster is tall: furniture, or the person with the wall behind.
    const auto big = std::max_element(r.zones.begin(), r.zones.end(),
                                      [](const hp::Zone& a, const hp::Zone& b) { return a.points < b.points; });
    EXPECT_GT(big->sz, 1.0);
  }
}

TEST(RealClouds, RoomScansAreZUpWithTheFloorDominant) {
  NEED_DATA();
  for (const char* f : {"room_scan1.pcd", "room_scan2.pcd"}) {
    SCOPED_TRACE(f);
    hp::Cloud c;
    const auto r = run(f, &c);
    EXPECT_FALSE(c.organized());
    expect_plane_dominant(r, 0.2);
    EXPECT_GE(r.zones.size(), 3u);
    // The same scans with the map-frame prior: z is up already, and the
    // floor about 0.12 m below the scanner's origin; too far from z = 0 for
    // the default floor_max_offset, found with a wider one.
    EXPECT_FALSE(hp::detect_obstacles(c, {}).floor_found);
    hp::OgtParams p;
    p.floor_max_offset = 0.3;
    const auto m = hp::detect_obstacles(c, {}, p);
    ASSERT_TRUE(m.floor_found) << m.message;
    // Within the 10 degree prior; the refined plane (issue #17) comes out
    // 5.5-6.2 degrees from z on these scans (RANSAC alone: 2.6).
    EXPECT_LT(std::acos(m.plane[2]), p.floor_max_tilt);
    EXPECT_NEAR(m.plane[3], 0.12, 0.05);
  }
}
