#include <gtest/gtest.h>

#include <cstdint>

#include <cmath>
#include <fstream>

#include "hestia/navigation/map.hpp"
#include "hestia/navigation/octomap.hpp"
#include "test_util.hpp"

namespace hestia::navigation {
namespace {

namespace fs = std::filesystem;

class OctoMap : public test::TempDir {};

// A wall 3 m ahead of the sensor (x = 3 in the cloud's frame), 2 m wide,
// from 0.4 m below to 0.6 m above the sensor, a point every 2 cm; and a
// floor patch 0.5 m below the sensor at x in [1, 2].
std::vector<Point3> wall_and_floor() {
  std::vector<Point3> pts;
  for (float y = -1.0f; y <= 1.0f; y += 0.02f)
    for (float z = -0.4f; z <= 0.6f; z += 0.02f) pts.push_back({3.0f, y, z});
  for (float x = 1.0f; x <= 2.0f; x += 0.02f)
    for (float y = -0.5f; y <= 0.5f; y += 0.02f) pts.push_back({x, y, -0.5f});
  pts.push_back({NAN, NAN, NAN});  // organized clouds have holes
  return pts;
}

const SensorPose kAtHalfMetre{0, 0, 0.5, 0, 0, 0};

TEST_F(OctoMap, InsertMarksBeamsFreeAndEndsOccupied) {
  OctoMap3D m(0.05);
  const InsertStats st = m.insert(wall_and_floor(), kAtHalfMetre);
  EXPECT_EQ(st.points, wall_and_floor().size());
  EXPECT_EQ(st.inserted, st.points - 1);  // the NaN is skipped
  EXPECT_EQ(m.state(3.02, 0, 0.5), CellState::Occupied);
  EXPECT_EQ(m.state(3.02, 0.9, 0.95), CellState::Occupied);
  EXPECT_EQ(m.state(1.5, 0, 0.5), CellState::Free);
  EXPECT_EQ(m.state(1.5, 0.2, 0.01), CellState::Occupied);  // the floor patch
  EXPECT_EQ(m.state(4.0, 0, 0.5), CellState::Unknown);      // behind the wall
  EXPECT_EQ(m.state(-1.0, 0, 0.5), CellState::Unknown);     // behind the sensor
  Point3 lo, hi;
  ASSERT_TRUE(m.bounds(lo, hi));
  EXPECT_NEAR(hi.x, 3.05, 0.06);
  EXPECT_NEAR(lo.z, 0.0, 0.06);
  EXPECT_GT(m.free_volume(), 1.0);
  EXPECT_GT(m.occupied_volume(), 0.05);
}

TEST_F(OctoMap, MaxRangeCutsBeamsWithoutObstacles) {
  OctoMap3D m(0.05);
  InsertOptions o;
  o.max_range = 2.0;
  m.insert(wall_and_floor(), kAtHalfMetre, o);
  EXPECT_EQ(m.state(1.5, 0, 0.5), CellState::Free);
  EXPECT_EQ(m.state(3.02, 0, 0.5), CellState::Unknown);  // 3 m away: cut at 2 m, no obstacle
  EXPECT_EQ(m.state(2.6, 0, 0.5), CellState::Unknown);
}

TEST_F(OctoMap, PlainAndCoarseRayInsertionAgreeOnObstacles) {
  for (const auto& o : {InsertOptions{-1, false, 0, 0, InsertMethod::OctoMap},
                        InsertOptions{4, true, 0.05, 0, InsertMethod::OctoMap},
                        InsertOptions{4, true, 0, 0.15, InsertMethod::OctoMap}, InsertOptions{}}) {
    OctoMap3D m(0.05);
    m.insert(wall_and_floor(), kAtHalfMetre, o);
    EXPECT_EQ(m.state(3.02, 0, 0.5), CellState::Occupied);
    EXPECT_EQ(m.state(3.02, -0.8, 0.2), CellState::Occupied);
    EXPECT_EQ(m.state(1.0, 0, 0.5), CellState::Free);
  }
}

TEST_F(OctoMap, RayCacheLeavesHugeBoxesToOctoMap) {
  // Whole beams 200 m long on three axes at 0.05 m: the bit grid would
  // span 4000^3 voxels, so OctoMap's own insertion takes over.
  OctoMap3D m(0.05);
  InsertOptions o;
  o.max_range = -1;
  const InsertStats st = m.insert({{200, 0, 0}, {0, 200, 0}, {0, 0, 200}}, {}, o);
  EXPECT_EQ(st.inserted, 3u);
  EXPECT_EQ(m.state(200.01, 0.01, 0.01), CellState::Occupied);
  EXPECT_EQ(m.state(0.01, 0.01, 200.01), CellState::Occupied);
  EXPECT_EQ(m.state(100.01, 0.01, 0.01), CellState::Free);
  EXPECT_EQ(m.state(0.01, 150.01, 0.01), CellState::Free);
  o.ray_cache_stop = -1;
  EXPECT_THROW(m.insert({{1, 0, 0}}, {}, o), std::invalid_argument);
}

TEST_F(OctoMap, SensorPoseOfACameraOpticalFrame) {
  // Optical frame: z forward, x right, y down. Looking along map x from 1 m up.
  OctoMap3D m(0.05);
  std::vector<Point3> pts;
  for (float x = -0.3f; x <= 0.3f; x += 0.02f)
    for (float y = -0.3f; y <= 0.1f; y += 0.02f) pts.push_back({x, y, 2.0f});
  m.insert(pts, {0, 0, 1, -M_PI / 2, 0, -M_PI / 2});
  EXPECT_EQ(m.state(2.01, 0, 1.0), CellState::Occupied);
  EXPECT_EQ(m.state(2.01, -0.25, 1.0), CellState::Occupied);  // +x in the image is -y (right) in the map
  EXPECT_EQ(m.state(2.01, 0, 1.25), CellState::Occupied);     // -y in the image is up
  EXPECT_EQ(m.state(1.0, 0, 1.0), CellState::Free);
}

TEST_F(OctoMap, ProjectsTheHeightBand) {
  OctoMap3D m(0.05);
  m.insert(wall_and_floor(), kAtHalfMetre);
  const OccupancyMap g = m.project(0.1, 1.2);
  EXPECT_DOUBLE_EQ(g.resolution(), 0.05);
  EXPECT_EQ(g.state(g.world_to_cell(3.02, 0)), CellState::Occupied);
  EXPECT_EQ(g.state(g.world_to_cell(1.5, 0)), CellState::Free);  // the floor patch is below the band
  EXPECT_EQ(g.state(g.world_to_cell(2.5, 0.3)), CellState::Free);
  // Outside every beam: unknown.
  EXPECT_EQ(g.state(g.world_to_cell(0.3, 0.9)), CellState::Unknown);
  // A band holding only the floor marks it occupied.
  const OccupancyMap floor = m.project(-0.05, 0.05);
  EXPECT_EQ(floor.state(floor.world_to_cell(1.5, 0.2)), CellState::Occupied);
  EXPECT_THROW(m.project(1.0, 0.5), std::invalid_argument);
}

TEST_F(OctoMap, BtAndMapYamlRoundTrip) {
  OctoMap3D m(0.05);
  m.insert(wall_and_floor(), kAtHalfMetre);
  const fs::path bt = dir_ / "room.bt";
  m.save(bt);
  const OctoMap3D back = OctoMap3D::load(bt);
  EXPECT_DOUBLE_EQ(back.resolution(), 0.05);
  EXPECT_EQ(back.leaf_count(), m.leaf_count());
  for (const auto& p : {Point3{3.02f, 0, 0.5f}, Point3{1.5f, 0, 0.5f}, Point3{4, 0, 0.5f}, Point3{1.5f, 0.2f, 0.01f}})
    EXPECT_EQ(back.state(p.x, p.y, p.z), m.state(p.x, p.y, p.z)) << p.x << " " << p.y << " " << p.z;

  const OccupancyMap g = m.project(0.1, 1.2);
  save_map_yaml(g, dir_ / "proj.yaml");
  const OccupancyMap loaded = load_map_yaml(dir_ / "proj.yaml");
  ASSERT_EQ(loaded.rows(), g.rows());
  ASSERT_EQ(loaded.cols(), g.cols());
  EXPECT_NEAR(loaded.origin().x, g.origin().x, 1e-6);
  EXPECT_NEAR(loaded.origin().y, g.origin().y, 1e-6);
  EXPECT_EQ(cv::countNonZero(loaded.values() != g.values()), 0);
}

TEST_F(OctoMap, BadFilesAreErrorsNamingThem) {
  try {
    OctoMap3D::load(dir_ / "missing.bt");
    FAIL() << "no error";
  } catch (const MapError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.bt"), std::string::npos) << e.what();
  }
  const fs::path junk = write("junk.bt", "not an octree\n");
  EXPECT_THROW(OctoMap3D::load(junk), MapError);
  EXPECT_THROW(OctoMap3D(0.05).save(dir_ / "no" / "dir" / "x.bt"), MapError);
  EXPECT_THROW(read_pcd(dir_ / "missing.pcd"), MapError);
  EXPECT_THROW(read_pcd(write("junk.pcd", "hello\n")), MapError);
  EXPECT_THROW(read_pcd(write("nofields.pcd", "VERSION 0.7\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n")),
               MapError);
  EXPECT_THROW(read_pcd(write("noxyz.pcd", "VERSION 0.7\nFIELDS rgb\nSIZE 4\nTYPE F\nCOUNT 1\nWIDTH 1\n"
                                           "HEIGHT 1\nPOINTS 1\nDATA ascii\n1\n")),
               MapError);
  EXPECT_THROW(OctoMap3D(0), std::invalid_argument);
  OctoMap3D m(0.05);
  EXPECT_THROW(m.insert({}, {NAN, 0, 0, 0, 0, 0}), std::invalid_argument);
}

TEST_F(OctoMap, ReadsAsciiPcd) {
  const fs::path p = write("three.pcd",
                           "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                           "WIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n"
                           "1 2 3\n-1.5 0 0.25\nnan nan nan\n");
  const auto pts = read_pcd(p);
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_FLOAT_EQ(pts[0].x, 1);
  EXPECT_FLOAT_EQ(pts[0].z, 3);
  EXPECT_FLOAT_EQ(pts[1].x, -1.5f);
  EXPECT_TRUE(std::isnan(pts[2].x));
}

// Found by the fuzz target pcd: PCL allocated what a damaged size word
// promised (3.9 GB) before noticing the data was not there.
TEST_F(OctoMap, PcdPromisingMoreDataThanItHoldsIsRefusedBeforePclReadsIt) {
  const std::string head =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 4\nHEIGHT 1\nPOINTS 4\n";
  std::string compressed = head + "DATA binary_compressed\n";
  const std::uint32_t sizes[2] = {16, 0xe8000030u};
  compressed.append(reinterpret_cast<const char*>(sizes), sizeof sizes).append(16, '\x01');
  try {
    read_pcd(write("compressed.pcd", compressed));
    FAIL() << "no error";
  } catch (const MapError& e) {
    EXPECT_NE(std::string(e.what()).find("does not hold WIDTH x HEIGHT points"), std::string::npos) << e.what();
  }
  try {
    read_pcd(write("short.pcd", head + "DATA binary\n" + std::string(20, '\0')));
    FAIL() << "no error";
  } catch (const MapError& e) {
    EXPECT_NE(std::string(e.what()).find("binary data is shorter"), std::string::npos) << e.what();
  }
}

TEST_F(OctoMap, RealRoomScanGivesAPlannableGrid) {
  const fs::path scan = fs::path(HESTIA_SOURCE_DIR) / ".." / "shared" / "data" / "pcl" / "room_scan1.pcd";
  if (!fs::exists(scan)) GTEST_SKIP() << "../shared/data/pcl/room_scan1.pcd absent";
  const auto pts = read_pcd(scan);
  EXPECT_EQ(pts.size(), 112586u);
  OctoMap3D m(0.1);
  InsertOptions o;
  o.max_range = 3;  // keeps the test quick (the room is ~16 m across)
  const InsertStats st = m.insert(pts, {}, o);
  EXPECT_GT(st.inserted, 100000u);
  EXPECT_GT(m.occupied_volume(), 1.0);
  EXPECT_GT(m.free_volume(), 10.0);
  const OccupancyMap g = m.project(0.2, 1.0);
  int occupied = 0, free = 0;
  for (int r = 0; r < g.rows(); ++r)
    for (int c = 0; c < g.cols(); ++c) {
      occupied += g.state({r, c}) == CellState::Occupied;
      free += g.state({r, c}) == CellState::Free;
    }
  EXPECT_GT(occupied, 50);
  EXPECT_GT(free, 200);
  EXPECT_EQ(g.state(g.world_to_cell(0.3, 0.0)), CellState::Free);  // around the scanner
}

}  // namespace
}  // namespace hestia::navigation
