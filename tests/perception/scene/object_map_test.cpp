// The semantic object map (thesis Algorithms 2-4) on a synthetic pan across
// boxes, with label probabilities high while a box is in the middle of the view.
#include <gtest/gtest.h>

#include <cmath>

#include "hestia/perception/object_map.hpp"
#include "synthetic_scene.hpp"

namespace hp = hestia::perception;
using hestia::testing::SynthScene;

namespace {

// Pans the camera at (x, y) from yaw `from` to `to`; the label is likely while
// the box's bearing is within 0.3 rad of the optical axis.
void pan(hp::ObjectMap& map, SynthScene s, double x, double y, double from, double to, const hestia::testing::SynthBox& box,
         const std::string& label, double* first_points = nullptr) {
  const int steps = 12;
  for (int i = 0; i <= steps; ++i) {
    s.pose = {x, y, 1.2, 0, 0.5, from + (to - from) * i / steps, true};
    s.seed = static_cast<std::uint32_t>(i + 1);
    const double bearing = std::atan2(box.cy - y, box.cx - x);
    const double p = std::abs(std::remainder(bearing - s.pose.yaw, 2 * M_PI)) < 0.3 ? 0.9 : 0.05;
    map.add_frame(hestia::testing::render(s), s.pose, {{label, p}});
    if (first_points && p > 0.5 && !map.objects().empty()) *first_points = std::max<double>(*first_points, map.objects()[0].points);
  }
}

SynthScene scene(std::vector<hestia::testing::SynthBox> boxes) {
  SynthScene s = hestia::testing::three_boxes(160, 120);
  s.boxes = std::move(boxes);
  return s;
}

bool inside(const hp::MappedObject& o, double x, double y, double z) {
  return x >= o.min.x && x <= o.max.x && y >= o.min.y && y <= o.max.y && z >= o.min.z && z <= o.max.z;
}

}  // namespace

TEST(ObjectMap, OneObjectLocatedAndCutWhenItLeavesTheView) {
  const hestia::testing::SynthBox a{2.0, 1.2, 0.5, 0.4, 0.35, 0.0};
  hp::ObjectMap map;
  double peak = 0;
  pan(map, scene({a}), 0, 0, 1.2, -0.6, a, "microwave", &peak);
  const auto objs = map.objects();
  ASSERT_EQ(objs.size(), 1u);
  EXPECT_EQ(objs[0].label, "microwave");
  EXPECT_EQ(objs[0].instance, 1);
  EXPECT_TRUE(inside(objs[0], a.cx, a.cy, a.sz / 2));
  // Floor left out: the box is the object's, give or take the noise.
  EXPECT_NEAR(objs[0].max.z, a.sz, 0.03);
  EXPECT_LT(objs[0].max.x - objs[0].min.x, 1.0);
  // The cut removed what the frame without the object still saw.
  EXPECT_LT(static_cast<double>(objs[0].points), peak);
}

TEST(ObjectMap, ASinglePeakDoesNotActivate) {
  const hestia::testing::SynthBox a{2.0, 0.0, 0.5, 0.4, 0.35, 0.0};
  hp::ObjectMap map;  // max_n_det = 1: one frame above th1 is ignored
  SynthScene s = scene({a});
  s.pose = {0, 0, 1.2, 0, 0.5, 0, true};
  const hp::Cloud c = hestia::testing::render(s);
  map.add_frame(c, s.pose, {{"microwave", 0.9}});
  map.add_frame(c, s.pose, {{"microwave", 0.1}});
  EXPECT_TRUE(map.objects().empty());
  map.add_frame(c, s.pose, {{"microwave", 0.9}});
  map.add_frame(c, s.pose, {{"microwave", 0.9}});
  EXPECT_EQ(map.objects().size(), 1u);
}

TEST(ObjectMap, TwoInstancesOfOneClassFarApart) {
  const hestia::testing::SynthBox a{2.0, 1.2, 0.5, 0.4, 0.35, 0.0}, b{2.0, 21.2, 0.5, 0.4, 0.35, 0.0};
  hp::ObjectMap map;
  pan(map, scene({a, b}), 0, 0, 1.2, -0.6, a, "screen");
  pan(map, scene({a, b}), 0, 20, 1.2, -0.6, b, "screen");
  // Back to the first: it is recognised again, not a third instance.
  pan(map, scene({a, b}), 0, 0, 1.2, -0.6, a, "screen");
  const auto objs = map.objects();
  ASSERT_EQ(objs.size(), 2u);
  EXPECT_TRUE(inside(objs[0], a.cx, a.cy, a.sz / 2));
  EXPECT_TRUE(inside(objs[1], b.cx, b.cy, b.sz / 2));
}

TEST(ObjectMap, BadProbabilityIsRefused) {
  hp::ObjectMap map;
  EXPECT_THROW(map.add_frame(hp::Cloud{}, {}, {{"cup", 1.5}}), std::invalid_argument);
  EXPECT_THROW(hp::ObjectMap(hp::ObjectMapParams{0.2, 0.6, 1, 1, 4, 0.02, 2, 0.03}), std::invalid_argument);
}
