// Zone geometry and merging: overlap, union, ids kept across observations.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hestia/perception/zones.hpp"

namespace hp = hestia::perception;

namespace {

hp::Zone box(const std::string& id, double cx, double cy, double sx, double sy, double sz, double yaw = 0) {
  hp::Zone z;
  z.id = id;
  z.kind = "obstacle";
  z.cx = cx, z.cy = cy, z.cz = sz / 2, z.sx = sx, z.sy = sy, z.sz = sz, z.yaw = yaw;
  return z;
}

hp::Zone sphere(const std::string& id, const std::string& kind, double cx, double cy, double cz, double r) {
  hp::Zone z;
  z.id = id;
  z.kind = kind;
  z.shape = hp::Zone::Shape::Sphere;
  z.cx = cx, z.cy = cy, z.cz = cz, z.radius = r;
  return z;
}

}  // namespace

TEST(Zones, NormalFormHasTheLongSideAlongYaw) {
  hp::Zone z = box("", 0, 0, 0.2, 0.5, 1, 0.1);
  hp::normalise_box(z);
  EXPECT_DOUBLE_EQ(z.sx, 0.5);
  EXPECT_DOUBLE_EQ(z.sy, 0.2);
  EXPECT_NEAR(z.yaw, 0.1 + std::numbers::pi / 2 - std::numbers::pi, 1e-12);
  EXPECT_GE(z.yaw, -std::numbers::pi / 2);
  EXPECT_LT(z.yaw, std::numbers::pi / 2);
}

TEST(Zones, OverlapNeedsFootprintAndHeight) {
  EXPECT_TRUE(hp::overlaps(box("a", 0, 0, 1, 1, 1), box("b", 0.9, 0, 1, 1, 1)));
  EXPECT_FALSE(hp::overlaps(box("a", 0, 0, 1, 1, 1), box("b", 1.2, 0, 1, 1, 1)));
  // A rotated square reaches further along the diagonal.
  EXPECT_TRUE(hp::overlaps(box("a", 0, 0, 1, 1, 1, std::numbers::pi / 4), box("b", 1.15, 0, 1, 1, 1)));
  hp::Zone high = box("h", 0, 0, 1, 1, 0.2);
  high.cz = 1.5;
  EXPECT_FALSE(hp::overlaps(box("a", 0, 0, 1, 1, 1), high));
  EXPECT_TRUE(hp::overlaps(sphere("s", "knife", 0, 0, 0.5, 0.2), sphere("t", "knife", 0.3, 0, 0.5, 0.2)));
  EXPECT_FALSE(hp::overlaps(sphere("s", "knife", 0, 0, 0.5, 0.2), sphere("t", "knife", 0.5, 0, 0.5, 0.2)));
}

TEST(Zones, UnionHoldsBoth) {
  const hp::Zone u = hp::united(box("a", 0, 0, 1, 1, 1), box("b", 1.5, 0, 1, 1, 2));
  EXPECT_NEAR(u.cx, 0.75, 1e-5);
  EXPECT_NEAR(u.sx, 2.5, 1e-5);
  EXPECT_NEAR(u.sy, 1.0, 1e-5);
  EXPECT_NEAR(u.sz, 2.0, 1e-9);
  EXPECT_NEAR(u.cz, 1.0, 1e-9);
}

TEST(Zones, FreshZoneMergesIntoTheKnownOneAndKeepsItsId) {
  const auto m = hp::merge_zones({box("obstacle_3", 0, 0, 1, 1, 1)}, {box("", 0.5, 0, 1, 1, 1)});
  ASSERT_EQ(m.zones.size(), 1u);
  EXPECT_EQ(m.zones[0].id, "obstacle_3");
  EXPECT_NEAR(m.zones[0].sx, 1.5, 1e-5);
  EXPECT_EQ(m.changed, std::vector<std::string>{"obstacle_3"});
  EXPECT_TRUE(m.removed.empty());
}

TEST(Zones, BridgingZoneUnitesTwoKnownOnes) {
  const auto m = hp::merge_zones({box("obstacle_2", 0, 0, 1, 1, 1), box("obstacle_1", 2, 0, 1, 1, 1)},
                                 {box("", 1, 0, 1.2, 0.5, 1)});
  ASSERT_EQ(m.zones.size(), 1u);
  EXPECT_EQ(m.zones[0].id, "obstacle_1");  // the smaller id
  EXPECT_EQ(m.removed, std::vector<std::string>{"obstacle_2"});
}

TEST(Zones, KnownZonesAloneAreNotMergedAndApartStaysApart) {
  const auto m = hp::merge_zones({box("a", 0, 0, 1, 1, 1), box("b", 0.5, 0, 1, 1, 1)}, {box("", 5, 5, 1, 1, 1)});
  ASSERT_EQ(m.zones.size(), 3u);
  EXPECT_TRUE(m.changed.empty());
  EXPECT_TRUE(m.removed.empty());
  int unnamed = 0;
  for (const auto& z : m.zones) unnamed += z.id.empty();
  EXPECT_EQ(unnamed, 1);
}

TEST(Zones, SpheresOfAClassAreReobservedNotUnited) {
  const auto m = hp::merge_zones({sphere("knife_1", "knife", 0, 0, 0.9, 0.1), sphere("socket_1", "socket", 0, 0, 0.9, 0.1)},
                                 {sphere("", "knife", 0.05, 0, 0.9, 0.12)});
  ASSERT_EQ(m.zones.size(), 2u);
  for (const auto& z : m.zones)
    if (z.id == "knife_1") {
      EXPECT_DOUBLE_EQ(z.cx, 0.05);  // the latest observation
      EXPECT_DOUBLE_EQ(z.radius, 0.12);
    }
  EXPECT_EQ(m.changed, std::vector<std::string>{"knife_1"});
}

TEST(Zones, DifferentKindsDoNotMerge) {
  hp::Zone other = box("", 0, 0, 1, 1, 1);
  other.kind = "step";
  const auto m = hp::merge_zones({box("a", 0, 0, 1, 1, 1)}, {other});
  EXPECT_EQ(m.zones.size(), 2u);
}
