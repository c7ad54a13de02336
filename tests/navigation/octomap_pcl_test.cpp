// The perception-facing API: a pcl::PointCloud<pcl::PointXYZ> frame into an
// OctoMap3D (the only test file that includes PCL headers).
#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <limits>

#include "hestia/navigation/octomap.hpp"

namespace hestia::navigation {
namespace {

TEST(OctoMapPcl, OrganizedFrameFromPerception) {
  // A 20 x 10 organized frame of a wall 2 m ahead in the optical frame, one hole.
  pcl::PointCloud<pcl::PointXYZ> cloud(20, 10);
  for (int v = 0; v < 10; ++v)
    for (int u = 0; u < 20; ++u) cloud.at(u, v) = pcl::PointXYZ((u - 10) * 0.02f, (v - 5) * 0.02f, 2.0f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cloud.at(3, 3) = pcl::PointXYZ(nan, nan, nan);
  const std::vector<Point3> pts = to_points(cloud);
  ASSERT_EQ(pts.size(), 200u);
  EXPECT_FLOAT_EQ(pts[0].x, -0.2f);
  EXPECT_FLOAT_EQ(pts[0].y, -0.1f);
  EXPECT_TRUE(std::isnan(pts[3 * 20 + 3].z));
  OctoMap3D map(0.05);
  const InsertStats st = map.insert(pts, {0, 0, 1, -M_PI / 2, 0, -M_PI / 2});
  EXPECT_EQ(st.inserted, 199u);
  EXPECT_EQ(map.state(2.01, 0, 1), CellState::Occupied);
  EXPECT_EQ(map.state(1.0, 0, 1), CellState::Free);
}

}  // namespace
}  // namespace hestia::navigation
