// End-to-end: `hestia map octomap` on PCD files written here: .bt out and
// back in, the projection a map_server map that loads and plans.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hestia/navigation/map.hpp"
#include "temp_dir_fixture.hpp"

namespace {

namespace fs = std::filesystem;
namespace nav = hestia::navigation;
using nlohmann::json;

class MapOctomap : public hestia::testing::TempDirTest {
 protected:
  // An ASCII PCD of a wall 3 m ahead (x = 3), 2 m wide, 1 m tall around the sensor.
  fs::path wall_pcd() {
    std::vector<std::string> pts;
    for (int y = -50; y <= 50; ++y)
      for (int z = -25; z <= 25; ++z) pts.push_back("3 " + std::to_string(y * 0.02) + " " + std::to_string(z * 0.02));
    const fs::path p = dir_ / "wall.pcd";
    std::ofstream f(p);
    f << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " << pts.size()
      << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << pts.size() << "\nDATA ascii\n";
    for (const auto& s : pts) f << s << "\n";
    return p;
  }

};

TEST_F(MapOctomap, BuildsSavesAndProjects) {
  const fs::path pcd = wall_pcd(), bt = dir_ / "wall.bt", yaml = dir_ / "wall.yaml";
  auto r = hestia({"map", "octomap", pcd.string(), "--pose", "0,0,0.6,0,0,0", "--out", bt.string(), "--project",
                   yaml.string(), "--band", "0.1,1.2", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["points"], 101 * 51);
  EXPECT_EQ(j["inserted"], 101 * 51);
  EXPECT_GT(j["leaves"].get<int>(), 100);
  EXPECT_EQ(j["out"], bt.string());
  EXPECT_GT(j["projection"]["occupied_cells"].get<int>(), 30);
  EXPECT_GT(j["projection"]["free_cells"].get<int>(), 500);
  ASSERT_TRUE(fs::exists(bt));
  const nav::OccupancyMap m = nav::load_map_yaml(yaml);
  EXPECT_EQ(m.state(m.world_to_cell(3.02, 0)), nav::CellState::Occupied);
  EXPECT_EQ(m.state(m.world_to_cell(1.5, 0)), nav::CellState::Free);

  // The .bt back in, projected again: the same grid.
  const fs::path yaml2 = dir_ / "again.yaml";
  auto again = hestia({"map", "octomap", "--in", bt.string(), "--project", yaml2.string()});
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("projection: " + yaml2.string()), std::string::npos) << again.out;
  const nav::OccupancyMap m2 = nav::load_map_yaml(yaml2);
  ASSERT_EQ(m2.rows(), m.rows());
  EXPECT_EQ(cv::countNonZero(m2.values() != m.values()), 0);

  // The projection is a map hestia plan can use.
  std::ofstream(dir_ / "h.pl") << "room(a).\nroom(b).\nconnection(a, b, east, 100).\n"
                                  "waypoint(a, 0.8, 0.0, 0.0).\nwaypoint(b, 2.2, 0.0, 0.0).\n";
  auto p = hestia({"plan", "a", "b", "--facts", (dir_ / "h.pl").string(), "--map", yaml.string(), "--robot-radius",
                   "0.1", "--state", (dir_ / "s.db").string()});
  EXPECT_EQ(p.code, 0) << p.err;
}

TEST_F(MapOctomap, PlainInsertionStaysReachableAndGivesTheSameGrid) {
  const fs::path pcd = wall_pcd(), fast = dir_ / "fast.yaml", plain = dir_ / "plain.yaml";
  auto r = hestia({"map", "octomap", pcd.string(), "--pose", "0,0,0.6,0,0,0", "--project", fast.string(), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["insertion"], "ray_cache");
  auto p = hestia(
      {"map", "octomap", pcd.string(), "--pose", "0,0,0.6,0,0,0", "--project", plain.string(), "--plain", "--json"});
  ASSERT_EQ(p.code, 0) << p.err;
  const json j = json::parse(p.out);
  EXPECT_EQ(j["insertion"], "plain");
  EXPECT_EQ(j["inserted"], 101 * 51);
  // The same obstacles; free space within 2 % (the ray cache may miss a
  // voxel at the edge of the beams' fan).
  const json f = json::parse(r.out)["projection"], q = j["projection"];
  EXPECT_EQ(f["occupied_cells"], q["occupied_cells"]);
  EXPECT_NEAR(f["free_cells"].get<double>(), q["free_cells"].get<double>(), 0.02 * q["free_cells"].get<double>());
  for (const fs::path& y : {fast, plain}) {
    const nav::OccupancyMap m = nav::load_map_yaml(y);
    EXPECT_EQ(m.state(m.world_to_cell(3.02, 0)), nav::CellState::Occupied) << y;
    EXPECT_EQ(m.state(m.world_to_cell(1.5, 0)), nav::CellState::Free) << y;
  }
}

TEST_F(MapOctomap, PoseErrorsSayWhatToGive) {
  const fs::path pcd = wall_pcd();
  auto nopose = hestia({"map", "octomap", pcd.string()});
  EXPECT_EQ(nopose.code, 1);
  EXPECT_NE(nopose.err.find("--pose"), std::string::npos) << nopose.err;

  auto badpose = hestia({"map", "octomap", pcd.string(), "--pose", "0,0,x", "--json"});
  EXPECT_EQ(badpose.code, 1);
  EXPECT_EQ(json::parse(badpose.out)["error"], "usage");
  EXPECT_NE(badpose.err.find("0,0,x"), std::string::npos) << badpose.err;

  auto count = hestia({"map", "octomap", pcd.string(), pcd.string(), pcd.string(), "--pose", "0,0,0,0,0,0",
                       "--pose", "1,0,0,0,0,0"});
  EXPECT_EQ(count.code, 1);
  EXPECT_NE(count.err.find("2 poses for 3 clouds"), std::string::npos) << count.err;

}

TEST_F(MapOctomap, FileAndBandErrorsNameThem) {
  const fs::path pcd = wall_pcd();
  auto missing = hestia({"map", "octomap", (dir_ / "none.pcd").string(), "--pose", "0,0,0,0,0,0", "--json"});
  EXPECT_EQ(missing.code, 1);
  EXPECT_EQ(json::parse(missing.out)["error"], "cloud_error");
  EXPECT_NE(missing.err.find("none.pcd"), std::string::npos) << missing.err;

  auto band = hestia({"map", "octomap", pcd.string(), "--pose", "0,0,0,0,0,0", "--project",
                      (dir_ / "p.yaml").string(), "--band", "1.2,0.1"});
  EXPECT_EQ(band.code, 1);
  EXPECT_NE(band.err.find("--band"), std::string::npos) << band.err;

  auto nothing = hestia({"map", "octomap"});
  EXPECT_EQ(nothing.code, 1);

  auto badbt = hestia({"map", "octomap", "--in", pcd.string()});
  EXPECT_EQ(badbt.code, 1);
  EXPECT_NE(badbt.err.find("wall.pcd"), std::string::npos) << badbt.err;
}

}  // namespace
