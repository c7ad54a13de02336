// Issue #17: on real cluttered clouds the fast path gives the baseline's
// zones. The ten labelled mOSD Kinect table scenes (../shared/data/mosd_learn;
// the table stands in for the floor, the pose from the plane of labels 1-9)
// and the PCL sample clouds (../shared/data/pcl): the same number of zones,
// each within 10 % of the baseline zone's area (or 2 cm a side), nothing the
// baseline keeps apart merged; on mOSD every labelled object covered and no
// zone without an object. Skips with a message when the data is absent.
#include <gtest/gtest.h>

#include <filesystem>

#include "real_scenes.hpp"

namespace fs = std::filesystem;
namespace hp = hestia::perception;
namespace ht = hestia::testing;

namespace {

const fs::path kData = fs::path(HESTIA_SOURCE_DIR) / ".." / "shared" / "data";

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += "\n  " + l;
  return out;
}

void expect_same_zones(const ht::RealScene& s) {
  const hp::OgtResult fast = hp::detect_obstacles(s.cloud, s.pose, s.params);
  const hp::OgtResult base = hp::detect_obstacles_baseline(s.cloud, s.pose, s.params);
  ASSERT_TRUE(base.floor_found) << base.message;
  ASSERT_TRUE(fast.floor_found) << fast.message;
  const ht::ZoneComparison c = ht::compare_zones(fast.zones, base.zones);
  EXPECT_EQ(c.merges, 0u) << "the fast path merges what the baseline keeps apart:" << joined(c.problems);
  EXPECT_EQ(c.fast, c.baseline) << joined(c.problems);
  EXPECT_EQ(c.matched, c.baseline) << joined(c.problems);
  EXPECT_NEAR(c.fast_area, c.baseline_area, 0.1 * c.baseline_area + 1e-4);
  if (!s.labels.empty()) {
    const ht::LabelComparison l = ht::compare_labels(s, fast.zones);
    EXPECT_GT(l.objects, 0u);
    EXPECT_EQ(l.covered, l.objects) << joined(l.problems);
    EXPECT_EQ(l.zones_without_object, 0u) << joined(l.problems);
  }
}

class Mosd : public ::testing::TestWithParam<std::string> {};
class PclClouds : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(Mosd, FastGivesTheBaselinesZonesAndCoversEveryObject) {
  const fs::path file = kData / "mosd_learn" / (GetParam() + ".pcd");
  if (!fs::exists(file)) GTEST_SKIP() << file.string() << " absent (../shared/data/mosd_learn)";
  expect_same_zones(ht::load_mosd(file));
}

TEST_P(PclClouds, FastGivesTheBaselinesZones) {
  const fs::path file = kData / "pcl" / (GetParam() + ".pcd");
  if (!fs::exists(file)) GTEST_SKIP() << file.string() << " absent (../shared/data/pcl)";
  expect_same_zones(ht::load_pcl(file));
}

// The names are fixed (not read from the folder) so that the tests exist,
// and skip, when the data is absent.
INSTANTIATE_TEST_SUITE_P(Learn, Mosd,
                         ::testing::Values("learn2", "learn8", "learn14", "learn18", "learn22", "learn27",
                                           "learn30", "learn36", "learn40", "learn44"));
INSTANTIATE_TEST_SUITE_P(Samples, PclClouds,
                         ::testing::Values("table_scene_mug_stereo_textured", "milk_cartoon_all_small_clorox",
                                           "capture0001", "person", "room_scan1", "room_scan2"));

TEST(MosdLabels, PoseFromTheTablePutsTheTableAtZeroUp) {
  const fs::path file = kData / "mosd_learn" / "learn2.pcd";
  if (!fs::exists(file)) GTEST_SKIP() << file.string() << " absent (../shared/data/mosd_learn)";
  const ht::RealScene s = ht::load_mosd(file);
  ASSERT_EQ(s.labels.size(), s.cloud.points.size());
  const hp::Cloud map = hp::transformed(s.cloud, s.pose);
  std::size_t table = 0, near = 0, above = 0, objects = 0;
  for (std::size_t i = 0; i < map.points.size(); ++i) {
    if (!hp::finite(map.points[i])) continue;
    if (s.labels[i] >= 1 && s.labels[i] <= 9) {
      ++table;
      near += std::abs(map.points[i].z) < 0.01;
    } else if (s.labels[i] >= 20) {
      ++objects;
      above += map.points[i].z > -0.01;
    }
  }
  EXPECT_GT(near, table * 9 / 10);      // the table is the plane z = 0
  EXPECT_GT(above, objects * 99 / 100);  // and the objects stand on it, z up
  EXPECT_GT(s.pose.z, 0.3);              // the camera above the table
}

