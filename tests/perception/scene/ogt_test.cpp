// OGT on synthetic scenes with known ground truth: zones within 5 cm, the
// fast path and the PCL baseline agreeing, and clear results for bad clouds.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "hestia/perception/obstacles.hpp"
#include "synthetic_scene.hpp"

namespace hp = hestia::perception;
using hestia::testing::SynthBox;
using hestia::testing::SynthScene;

namespace {

hp::Zone truth(const SynthBox& b) {
  hp::Zone z;
  z.cx = b.cx;
  z.cy = b.cy;
  z.cz = b.sz / 2;
  z.sx = b.sx;
  z.sy = b.sy;
  z.sz = b.sz;
  z.yaw = b.yaw;
  hp::normalise_box(z);
  return z;
}

// The largest distance between matching footprint corners (corner order is
// fixed by the normal form, up to a half turn).
double corner_error(const hp::Zone& a, const hp::Zone& b) {
  const auto fa = hp::footprint(a), fb = hp::footprint(b);
  double best = 1e9;
  for (int shift : {0, 2}) {
    double worst = 0;
    for (int i = 0; i < 4; ++i) {
      const int j = (i + shift) % 4;
      worst = std::max(worst, std::hypot(fa[2 * i] - fb[2 * j], fa[2 * i + 1] - fb[2 * j + 1]));
    }
    best = std::min(best, worst);
  }
  return best;
}

void expect_recovered(const std::vector<hp::Zone>& zones, const std::vector<SynthBox>& boxes, double tol) {
  ASSERT_EQ(zones.size(), boxes.size());
  for (const auto& b : boxes) {
    const hp::Zone t = truth(b);
    const hp::Zone* best = nullptr;
    for (const auto& z : zones)
      if (!best || std::hypot(z.cx - t.cx, z.cy - t.cy) < std::hypot(best->cx - t.cx, best->cy - t.cy)) best = &z;
    SCOPED_TRACE("box at " + std::to_string(b.cx) + ", " + std::to_string(b.cy));
    EXPECT_NEAR(best->cx, t.cx, tol);
    EXPECT_NEAR(best->cy, t.cy, tol);
    EXPECT_NEAR(best->cz, t.cz, tol);
    EXPECT_NEAR(best->sx, t.sx, tol);
    EXPECT_NEAR(best->sy, t.sy, tol);
    EXPECT_NEAR(best->sz, t.sz, tol);
    EXPECT_LT(corner_error(*best, t), tol);
    EXPECT_EQ(best->kind, "obstacle");
    EXPECT_GT(best->confidence, 0.5);
    EXPECT_LE(best->confidence, 1.0);
  }
}

}  // namespace

TEST(Ogt, ThreeBoxesWithin5cm) {
  const SynthScene s = hestia::testing::three_boxes();
  const hp::Cloud c = hestia::testing::render(s);
  const hp::OgtResult r = hp::detect_obstacles(c, s.pose);
  ASSERT_TRUE(r.floor_found) << r.message;
  EXPECT_NEAR(r.plane[2], 1.0, 1e-3);
  EXPECT_NEAR(r.plane[3], 0.0, 0.01);
  expect_recovered(r.zones, s.boxes, 0.05);
}

TEST(Ogt, BaselineFindsTheSameZones) {
  SynthScene s = hestia::testing::three_boxes(320, 240);
  const hp::Cloud c = hestia::testing::render(s);
  const hp::OgtResult fast = hp::detect_obstacles(c, s.pose);
  const hp::OgtResult base = hp::detect_obstacles_baseline(c, s.pose);
  ASSERT_TRUE(base.floor_found) << base.message;
  expect_recovered(base.zones, s.boxes, 0.05);
  ASSERT_EQ(fast.zones.size(), base.zones.size());
  for (std::size_t i = 0; i < fast.zones.size(); ++i) EXPECT_LT(corner_error(fast.zones[i], base.zones[i]), 0.03);
}

TEST(Ogt, SmallerFrameAndOtherPoseWithin5cm) {
  SynthScene s = hestia::testing::three_boxes(320, 240);
  // The robot stands at (5, 2) facing north-west; the boxes move with it.
  s.pose = {5.0, 2.0, 1.0, 0.0, 0.6, 2.3, true};
  const double c = std::cos(2.3), sn = std::sin(2.3);
  for (auto& b : s.boxes) {
    const double x = b.cx, y = b.cy;
    b.cx = 5.0 + c * x - sn * y;
    b.cy = 2.0 + sn * x + c * y;
    b.yaw += 2.3;
  }
  s.seed = 7;
  const hp::OgtResult r = hp::detect_obstacles(hestia::testing::render(s), s.pose);
  ASSERT_TRUE(r.floor_found) << r.message;
  expect_recovered(r.zones, s.boxes, 0.05);
}

TEST(Ogt, UnorganizedCloudGivesTheSameZones) {
  const SynthScene s = hestia::testing::three_boxes(320, 240);
  hp::Cloud c = hestia::testing::render(s);
  c.height = 1;
  c.width = static_cast<std::uint32_t>(c.points.size());
  const hp::OgtResult r = hp::detect_obstacles(c, s.pose);
  expect_recovered(r.zones, s.boxes, 0.05);
}

TEST(Ogt, MinClusterSizeDropsSmallThings) {
  SynthScene s = hestia::testing::three_boxes(320, 240);
  s.boxes.push_back({1.5, 0.9, 0.06, 0.06, 0.08, 0.0});  // a small bottle: few points
  hp::OgtParams p;  // min_cluster_points 200, as the thesis
  const hp::OgtResult r = hp::detect_obstacles(hestia::testing::render(s), s.pose, p);
  EXPECT_EQ(r.zones.size(), 3u);
  p.min_cluster_points = 5;
  EXPECT_EQ(hp::detect_obstacles(hestia::testing::render(s), s.pose, p).zones.size(), 4u);
}

TEST(Ogt, FlatThingsBelowTheFloorThresholdAreFloor) {
  SynthScene s = hestia::testing::three_boxes(320, 240);
  s.boxes = {{1.6, 0.0, 0.4, 0.3, 0.015, 0.0}};  // a 1.5 cm mat
  const hp::OgtResult r = hp::detect_obstacles(hestia::testing::render(s), s.pose);
  EXPECT_TRUE(r.floor_found);
  EXPECT_TRUE(r.zones.empty());
}

TEST(Ogt, EmptyCloudIsAClearResult) {
  const hp::OgtResult r = hp::detect_obstacles(hp::Cloud{}, {});
  EXPECT_FALSE(r.floor_found);
  EXPECT_TRUE(r.zones.empty());
  EXPECT_EQ(r.message, "the cloud has no points");
  EXPECT_EQ(hp::detect_obstacles_baseline(hp::Cloud{}, {}).message, "the cloud has no points");
}

TEST(Ogt, AllNanIsAClearResult) {
  hp::Cloud c;
  c.width = 64;
  c.height = 48;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  c.points.assign(64 * 48, {nan, nan, nan});
  const hp::OgtResult r = hp::detect_obstacles(c, {});
  EXPECT_FALSE(r.floor_found);
  EXPECT_EQ(r.message, "the cloud has no finite points");
  EXPECT_EQ(hp::detect_obstacles_baseline(c, {}).message, "the cloud has no finite points");
}

TEST(Ogt, NoFloorInViewIsAClearResult) {
  SynthScene s = hestia::testing::three_boxes(320, 240);
  s.floor = false;
  s.boxes.clear();
  s.walls = {{1, 0, 3.0}};  // only a wall 3 m ahead
  s.pose.pitch = 0;
  const hp::OgtResult r = hp::detect_obstacles(hestia::testing::render(s), s.pose);
  EXPECT_FALSE(r.floor_found);
  EXPECT_TRUE(r.zones.empty());
  EXPECT_NE(r.message.find("no floor"), std::string::npos) << r.message;
  // The baseline looks for a floor with the same prior (issue #17): no
  // near-horizontal plane near z = 0, the same message.
  const hp::OgtResult b = hp::detect_obstacles_baseline(hestia::testing::render(s), s.pose);
  EXPECT_FALSE(b.floor_found);
  EXPECT_EQ(b.message, r.message);
}

TEST(Ogt, WrongSensorHeightIsReported) {
  SynthScene s = hestia::testing::three_boxes(320, 240);
  hp::SensorPose wrong = s.pose;
  wrong.z += 0.5;  // the floor then appears at z = 0.5
  const hp::OgtResult r = hp::detect_obstacles(hestia::testing::render(s), wrong);
  EXPECT_FALSE(r.floor_found);
  EXPECT_TRUE(r.zones.empty());
  // The baseline looks for the floor near z = 0 as the fast path does
  // (issue #17), so it finds none either.
  const hp::OgtResult b = hp::detect_obstacles_baseline(hestia::testing::render(s), wrong);
  EXPECT_FALSE(b.floor_found);
  EXPECT_NE(b.message.find("sensor pose"), std::string::npos) << b.message;
}

TEST(Ogt, InvalidParametersAreNamed) {
  hp::OgtParams p;
  p.cluster_tolerance = 0;
  try {
    hp::detect_obstacles(hp::Cloud{}, {}, p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cluster_tolerance"), std::string::npos);
  }
  p = {};
  p.max_height = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(hp::validate(p), std::invalid_argument);
}
