// Door state from depth: closed, open and occluded doorways of a synthetic
// wall, seen from 1.5 m.
#include <gtest/gtest.h>

#include "hestia/perception/doors.hpp"
#include "synthetic_scene.hpp"

namespace hp = hestia::perception;
using hestia::testing::DoorCase;

namespace {

hp::DoorObservation look(DoorCase c, const hp::Doorway& d = {0, 0, 0, 0.9, 2.0}) {
  const auto s = hestia::testing::doorway(c);
  return hp::observe_door(hestia::testing::render(s), s.pose, d);
}

}  // namespace

TEST(Door, ClosedWhenASurfaceFillsTheDoorway) {
  const auto o = look(DoorCase::Closed);
  EXPECT_EQ(o.state, "closed") << o.reason;
  EXPECT_GT(o.confidence, 0.95);
  EXPECT_GT(o.closed_rays, 1000u);
}

TEST(Door, OpenWhenRaysPassThrough) {
  const auto o = look(DoorCase::Open);
  EXPECT_EQ(o.state, "open") << o.reason;
  EXPECT_GT(o.confidence, 0.95);
  EXPECT_GT(o.open_rays, 1000u);
}

TEST(Door, UnknownWhenSomethingStandsInFront) {
  const auto o = look(DoorCase::Occluded);
  EXPECT_EQ(o.state, "unknown") << o.reason;
  EXPECT_GT(o.occluded_rays, 1000u);
  EXPECT_EQ(o.confidence, 0.0);
}

TEST(Door, UnknownWhenTheDoorwayIsOutOfView) {
  // The same frame, asked about a doorway 10 m to the side.
  const auto o = look(DoorCase::Open, {0, 10, 0, 0.9, 2.0});
  EXPECT_EQ(o.state, "unknown");
  EXPECT_EQ(o.closed_rays + o.open_rays, 0u);
}

TEST(Door, SeenFromTheOtherSide) {
  auto s = hestia::testing::doorway(DoorCase::Closed);
  s.walls.pop_back();
  s.pose = {1.5, 0.0, 1.2, 0.0, 0.15, 3.14159, true};
  const auto o = hp::observe_door(hestia::testing::render(s), s.pose, {0, 0, 0, 0.9, 2.0});
  EXPECT_EQ(o.state, "closed") << o.reason;
}

TEST(Door, EmptyCloudIsUnknown) {
  const auto o = hp::observe_door(hp::Cloud{}, {}, {0, 0, 0, 0.9, 2.0});
  EXPECT_EQ(o.state, "unknown");
}

TEST(Door, BadDoorwayIsNamed) {
  EXPECT_THROW(hp::observe_door(hp::Cloud{}, {}, {0, 0, 0, 0.05, 2.0}), std::invalid_argument);
}
