// SOD: detections in the image plus the registered cloud give spheres at the
// object, robust to the background points every box holds.
#include <gtest/gtest.h>

#include <cmath>

#include "hestia/perception/superficial.hpp"
#include "synthetic_scene.hpp"

namespace hp = hestia::perception;

namespace {

// The pixel box of a ground-truth box, by projecting its 8 corners.
hp::Detection box_of(const hestia::testing::SynthScene& s, const hestia::testing::SynthBox& b, const std::string& label) {
  const hp::Transform t = hp::to_transform(s.pose);
  // Inverse of t: R^T (p - o).
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
  const double scale = s.width / 640.0;
  for (int i = 0; i < 8; ++i) {
    const double u = (i & 1 ? 0.5 : -0.5) * b.sx, v = (i & 2 ? 0.5 : -0.5) * b.sy, z = i & 4 ? b.sz : 0.0;
    const double p[3] = {b.cx + std::cos(b.yaw) * u - std::sin(b.yaw) * v - t.m[0][3],
                         b.cy + std::sin(b.yaw) * u + std::cos(b.yaw) * v - t.m[1][3], z - t.m[2][3]};
    double q[3];
    for (int k = 0; k < 3; ++k) q[k] = t.m[0][k] * p[0] + t.m[1][k] * p[1] + t.m[2][k] * p[2];
    const int px = static_cast<int>(s.fx * scale * q[0] / q[2] + (s.width - 1) / 2.0);
    const int py = static_cast<int>(s.fy * scale * q[1] / q[2] + (s.height - 1) / 2.0);
    x0 = std::min(x0, px), y0 = std::min(y0, py), x1 = std::max(x1, px + 1), y1 = std::max(y1, py + 1);
  }
  return {label, 0.9, x0, y0, x1, y1};
}

}  // namespace

TEST(Sod, SphereAtTheObject) {
  auto s = hestia::testing::three_boxes(320, 240);
  const hp::Cloud c = hestia::testing::render(s);
  const auto& b = s.boxes[2];  // 0.35 x 0.25 x 0.20 at (1.3, -0.15)
  const hp::SodResult r = hp::detect_superficial(c, s.pose, {box_of(s, b, "robot_vacuum")});
  ASSERT_EQ(r.zones.size(), 1u);
  const hp::Zone& z = r.zones[0];
  EXPECT_EQ(z.kind, "robot_vacuum");
  EXPECT_EQ(z.shape, hp::Zone::Shape::Sphere);
  EXPECT_DOUBLE_EQ(z.confidence, 0.9);
  // The median centroid lies on the object's visible surface (its top and
  // front), within the object's half-size of its centre.
  EXPECT_LT(std::hypot(z.cx - b.cx, z.cy - b.cy), 0.2);
  EXPECT_GT(z.cz, 0.0);
  EXPECT_LT(z.cz, 0.3);
  // Radius: half the largest extent times 1.2, at least the object's half-diagonal-ish.
  EXPECT_GT(z.radius, 0.2);
  EXPECT_LT(z.radius, 0.75);
}

TEST(Sod, ScaleFactorScalesTheRadius) {
  auto s = hestia::testing::three_boxes(320, 240);
  const hp::Cloud c = hestia::testing::render(s);
  const auto d = box_of(s, s.boxes[0], "oven");
  hp::SodParams p1, p2;
  p1.scale = 1.0;
  p2.scale = 2.0;
  const double r1 = hp::detect_superficial(c, s.pose, {d}, p1).zones.at(0).radius;
  const double r2 = hp::detect_superficial(c, s.pose, {d}, p2).zones.at(0).radius;
  EXPECT_NEAR(r2, 2 * r1, 1e-9);
}

TEST(Sod, BoxWithoutPointsIsSkippedWithAReason) {
  auto s = hestia::testing::three_boxes(320, 240);
  hp::Cloud c = hestia::testing::render(s);
  const hp::SodResult r = hp::detect_superficial(c, s.pose, {{"socket", 0.8, 500, 500, 520, 520}});
  EXPECT_TRUE(r.zones.empty());
  ASSERT_EQ(r.skipped.size(), 1u);
  EXPECT_NE(r.skipped[0].find("socket"), std::string::npos);
}

TEST(Sod, UnorganizedCloudIsRefused) {
  hp::Cloud c;
  c.points.resize(10);
  c.width = 10;
  EXPECT_THROW(hp::detect_superficial(c, {}, {{"knife", 1, 0, 0, 2, 2}}), std::invalid_argument);
}
