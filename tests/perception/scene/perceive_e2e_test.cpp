// End-to-end tests of `hestia perceive` and `hestia hazards` on the real
// binary: synthetic PCD files written here, a state file in a temp folder.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <regex>
#include <string>

#include "run_hestia.hpp"
#include "synthetic_scene.hpp"

namespace fs = std::filesystem;
namespace hp = hestia::perception;
using json = nlohmann::json;
using HRun = hestia::testing::Run;

namespace {

class Perceive : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hestia_perceive_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    state_ = (dir_ / "state.db").string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  HRun hestia(std::vector<std::string> args) { return hestia::testing::run_program(HESTIA_BIN, std::move(args), dir_); }

  std::string write_cloud(const std::string& name, const hestia::testing::SynthScene& s) {
    const std::string p = (dir_ / name).string();
    hp::save_pcd(p, hestia::testing::render(s));
    return p;
  }
  static std::string pose_arg(const hp::SensorPose& p) {
    std::ostringstream o;
    o << p.x << "," << p.y << "," << p.z << "," << p.roll << "," << p.pitch << "," << p.yaw;
    return o.str();
  }

  fs::path dir_;
  std::string state_;
};

}  // namespace

TEST_F(Perceive, HazardsDryRunPrintsZonesAndWritesNothing) {
  const auto s = hestia::testing::three_boxes(320, 240);
  const auto cloud = write_cloud("boxes.pcd", s);
  const HRun r = hestia({"perceive", "hazards", cloud, "--pose", pose_arg(s.pose), "--optical", "--dry-run", "--json",
                        "--state", state_});
  ASSERT_EQ(r.code, 0) << r.err;
  const json zones = json::parse(r.out);
  ASSERT_EQ(zones.size(), 3u);
  for (const auto& z : zones) {
    EXPECT_EQ(z["kind"], "obstacle");
    EXPECT_EQ(z["source"], "perception");
    EXPECT_EQ(z["shape"], "box");
    EXPECT_EQ(z["room"], "corridor");  // x 1.3 .. 2.4 m: the corridor's region
    EXPECT_EQ(z["center"].size(), 3u);
    EXPECT_EQ(z["size"].size(), 3u);
    EXPECT_TRUE(z["yaw"].is_number());
    EXPECT_EQ(z["status"], "new");
    // The hazard object of `hestia hazards --json` (docs/json.md):
    // observed, an ISO 8601 UTC time; the cloud's points are
    // "cloud_points" ("points" is a polygon's corners).
    EXPECT_EQ(z["origin"], "observed");
    EXPECT_TRUE(std::regex_match(z["time"].get<std::string>(),
                                 std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d(\.\d{1,3})?Z)")))
        << z;
    EXPECT_GT(z["cloud_points"].get<int>(), 0) << z;
    EXPECT_FALSE(z.contains("points")) << z;
  }
  // The zone of the 0.6 x 0.4 x 0.5 box at (1.8, 0.45).
  bool found = false;
  for (const auto& z : zones)
    if (std::hypot(z["center"][0].get<double>() - 1.8, z["center"][1].get<double>() - 0.45) < 0.05) {
      found = true;
      EXPECT_NEAR(z["size"][0].get<double>(), 0.6, 0.05);
      EXPECT_NEAR(z["size"][1].get<double>(), 0.4, 0.05);
      EXPECT_NEAR(z["size"][2].get<double>(), 0.5, 0.05);
    }
  EXPECT_TRUE(found) << r.out;
  EXPECT_FALSE(fs::exists(state_));
}

TEST_F(Perceive, BaselineGivesTheSameZones) {
  const auto s = hestia::testing::three_boxes(160, 120);
  const auto cloud = write_cloud("boxes.pcd", s);
  std::vector<std::string> cmd{"perceive", "hazards", cloud, "--pose", pose_arg(s.pose), "--optical", "--dry-run",
                               "--json", "--state", state_};
  const HRun fast = hestia(cmd);
  cmd.push_back("--baseline");
  const HRun base = hestia(cmd);
  ASSERT_EQ(fast.code, 0) << fast.err;
  ASSERT_EQ(base.code, 0) << base.err;
  const json a = json::parse(fast.out), b = json::parse(base.out);
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), 3u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i]["id"], b[i]["id"]);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[i]["center"][k].get<double>(), b[i]["center"][k].get<double>(), 0.03);
  }
}

TEST_F(Perceive, HazardsAreSavedAndMergedOnReobservation) {
  const auto s = hestia::testing::three_boxes(320, 240);
  const auto cloud = write_cloud("boxes.pcd", s);
  const std::vector<std::string> cmd{"perceive", "hazards", cloud, "--pose", pose_arg(s.pose), "--optical",
                                     "--json", "--state", state_};
  HRun r = hestia(cmd);
  ASSERT_EQ(r.code, 0) << r.err;
  const json first = json::parse(r.out);
  ASSERT_EQ(first.size(), 3u);
  // Seen again: the same ids, updated, no new hazards.
  r = hestia(cmd);
  ASSERT_EQ(r.code, 0) << r.err;
  const json second = json::parse(r.out);
  ASSERT_EQ(second.size(), 3u);
  std::set<std::string> a, b;
  for (const auto& z : first) a.insert(z["id"].get<std::string>());
  for (const auto& z : second) {
    b.insert(z["id"].get<std::string>());
    EXPECT_EQ(z["status"], "updated");
  }
  EXPECT_EQ(a, b);
  EXPECT_TRUE(a.count("obstacle_1"));
}

TEST_F(Perceive, HazardsListedWithAgeAndExpired) {
  const auto s = hestia::testing::three_boxes(160, 120);
  const auto cloud = write_cloud("boxes.pcd", s);
  HRun r = hestia({"perceive", "hazards", cloud, "--pose", pose_arg(s.pose), "--optical", "--state", state_});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("3 zones"), std::string::npos) << r.out;

  r = hestia({"hazards", "--json", "--state", state_});
  ASSERT_EQ(r.code, 0) << r.err;
  int marked = 0, observed = 0;
  for (const auto& h : json::parse(r.out)) {
    if (h["origin"] == "marked") {
      ++marked;
      EXPECT_EQ(h["status"], "marked");
      EXPECT_TRUE(h["age_s"].is_null());
    } else {
      ++observed;
      EXPECT_EQ(h["source"], "perception");
      EXPECT_EQ(h["status"], "live");
      EXPECT_EQ(h["shape"], "box");
      EXPECT_GE(h["age_s"].get<double>(), 0.0);
      EXPECT_LT(h["age_s"].get<double>(), 60.0);
      EXPECT_GT(h["expires_in_s"].get<double>(), 800.0);
    }
  }
  EXPECT_EQ(marked, 2);  // the thesis house's stove and bath step
  EXPECT_EQ(observed, 3);

  // A time to live of 0: everything observed has expired; --expire removes it.
  r = hestia({"hazards", "--ttl", "0", "--expire", "--state", state_});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("obstacle_1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("removed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("stove"), std::string::npos) << r.out;
  r = hestia({"hazards", "--json", "--state", state_});
  EXPECT_EQ(json::parse(r.out).size(), 2u);
}

TEST_F(Perceive, BoxHazardsAreKeepOuts) {
  const auto s = hestia::testing::three_boxes(160, 120);
  const auto cloud = write_cloud("boxes.pcd", s);
  ASSERT_EQ(hestia({"perceive", "hazards", cloud, "--pose", pose_arg(s.pose), "--optical", "--state", state_}).code, 0);
  const HRun r = hestia({"map", "--png", (dir_ / "map.png").string(), "--json", "--state", state_});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("warning: hazard"), std::string::npos) << r.err;
  EXPECT_EQ(json::parse(r.out)["hazards"], 5) << r.out;  // 2 marked + 3 boxes
}

TEST_F(Perceive, DetectionsGiveSpheres) {
  const auto s = hestia::testing::three_boxes(320, 240);
  const auto cloud = write_cloud("boxes.pcd", s);
  std::ofstream(dir_ / "dets.json") << R"([{"label":"knife","score":0.8,"box":[150,150,175,170]}])";
  const HRun r = hestia({"perceive", "hazards", cloud, "--pose", pose_arg(s.pose), "--optical", "--detections",
                        (dir_ / "dets.json").string(), "--dry-run", "--json", "--state", state_});
  ASSERT_EQ(r.code, 0) << r.err;
  int spheres = 0;
  for (const auto& z : json::parse(r.out))
    if (z["shape"] == "sphere") {
      ++spheres;
      EXPECT_EQ(z["kind"], "knife");
      EXPECT_EQ(z["id"], "knife_1");
      EXPECT_GT(z["radius"].get<double>(), 0.0);
      EXPECT_DOUBLE_EQ(z["confidence"].get<double>(), 0.8);
    }
  EXPECT_EQ(spheres, 1);
}

TEST_F(Perceive, BadInputIsAClearError) {
  const auto s = hestia::testing::three_boxes(160, 120);
  const auto cloud = write_cloud("small.pcd", s);
  HRun r = hestia({"perceive", "hazards", cloud, "--pose", "1,2,3", "--state", state_});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("expected six numbers"), std::string::npos) << r.err;
  r = hestia({"perceive", "hazards", (dir_ / "absent.pcd").string(), "--state", state_});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("no such file"), std::string::npos) << r.err;
  std::ofstream(dir_ / "junk.pcd") << "not a point cloud\n";
  r = hestia({"perceive", "hazards", (dir_ / "junk.pcd").string(), "--state", state_, "--json"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("not a readable PCD file"), std::string::npos) << r.err;
  EXPECT_EQ(json::parse(r.out)["error"], "cloud_error");
  std::ofstream(dir_ / "dets.json") << R"([{"label":"knife"}])";
  r = hestia({"perceive", "hazards", cloud, "--detections", (dir_ / "dets.json").string(), "--dry-run"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("item 0"), std::string::npos) << r.err;
}

TEST_F(Perceive, NoFloorIsExitTwoWithNoZones) {
  const auto s = hestia::testing::three_boxes(160, 120);
  const auto cloud = write_cloud("small.pcd", s);
  // Without --pose the PCD's viewpoint (identity) is used: the camera frame's
  // floor is nowhere near z = 0.
  const HRun r = hestia({"perceive", "hazards", cloud, "--json", "--dry-run", "--state", state_});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(json::parse(r.out), json::array());
  EXPECT_NE(r.err.find("floor"), std::string::npos) << r.err;
}

TEST_F(Perceive, ClosedDoorFromDepthBlocksTheRoute) {
  const auto sc = hestia::testing::doorway(hestia::testing::DoorCase::Closed);
  const auto closed = write_cloud("closed.pcd", sc);
  HRun r = hestia({"perceive", "door", "door_one", closed, "--pose", pose_arg(sc.pose), "--optical", "--json",
                   "--state", state_});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["state"], "closed");
  EXPECT_GT(j["confidence"].get<double>(), 0.9);
  EXPECT_EQ(j["saved"], true);
  r = hestia({"route", "kitchen", "bedroom", "--json", "--state", state_});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(json::parse(r.out)["blocked_by"], json::array({"door_one"}));
  r = hestia({"state", "--json", "--state", state_});
  const json st = json::parse(r.out);
  bool seen = false;
  for (const auto& d : st["doors"])
    if (d["door"] == "door_one") {
      seen = true;
      EXPECT_EQ(d["source"], "perception");
    }
  EXPECT_TRUE(seen) << r.out;
}

TEST_F(Perceive, OpenDoorFromDepthAndUnknownNames) {
  const auto so = hestia::testing::doorway(hestia::testing::DoorCase::Open);
  const auto open = write_cloud("open.pcd", so);
  HRun r = hestia({"door", "close", "door_one", "--state", state_});
  ASSERT_EQ(r.code, 0) << r.err;
  r = hestia({"perceive", "door", "door_one", open, "--pose", pose_arg(so.pose), "--optical", "--state", state_});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("door_one: open"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("was closed"), std::string::npos) << r.out;
  EXPECT_EQ(hestia({"route", "kitchen", "bedroom", "--state", state_}).code, 0);
  r = hestia({"perceive", "door", "door_uno", open, "--dry-run", "--state", state_});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("door_one"), std::string::npos) << r.err;  // the suggestion
}

TEST_F(Perceive, ObjectsFromLabelledFrames) {
  auto s = hestia::testing::three_boxes(160, 120);
  s.boxes = {{2.0, 1.2, 0.5, 0.4, 0.35, 0.0}};
  std::ofstream jl(dir_ / "frames.jsonl");
  for (int i = 0; i <= 8; ++i) {
    s.pose = {0, 0, 1.2, 0, 0.5, 1.2 - 1.8 * i / 8, true};
    const double p = std::abs(std::atan2(1.2, 2.0) - s.pose.yaw) < 0.3 ? 0.9 : 0.05;
    const std::string name = "f" + std::to_string(i) + ".pcd";
    write_cloud(name, s);
    jl << json{{"frame", i}, {"cloud", name}, {"pose", {0, 0, 1.2, 0, 0.5, s.pose.yaw}},
               {"labels", {{"microwave", p}}}}.dump()
       << "\n";
  }
  jl.close();
  HRun r = hestia({"perceive", "objects", (dir_ / "frames.jsonl").string(), "--optical", "--json", "--state", state_});
  ASSERT_EQ(r.code, 0) << r.err;
  const json objs = json::parse(r.out);
  ASSERT_EQ(objs.size(), 1u);
  EXPECT_EQ(objs[0]["label"], "microwave");
  EXPECT_EQ(objs[0]["id"], "microwave_1");
  EXPECT_EQ(objs[0]["room"], "corridor");
  EXPECT_LE(objs[0]["min"][0].get<double>(), 2.0);
  EXPECT_GE(objs[0]["max"][0].get<double>(), 2.0);
  r = hestia({"perceive", "objects", (dir_ / "frames.jsonl").string(), "--optical", "--state", state_});
  EXPECT_NE(r.out.find("object(microwave_1, microwave, corridor, aabb("), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("saved as event"), std::string::npos) << r.out;

  // The map is durable: a new process sees it in the rules and the state.
  r = hestia({"query", "object(Id, microwave, Room, _)", "--json", "--state", state_});
  ASSERT_EQ(r.code, 0) << r.err;
  const json q = json::parse(r.out);
  ASSERT_EQ(q.size(), 1u) << r.out;
  EXPECT_EQ(q[0]["Id"], "microwave_1");
  EXPECT_EQ(q[0]["Room"], "corridor");
  r = hestia({"state", "--json", "--state", state_});
  EXPECT_EQ(json::parse(r.out)["objects"][0]["id"], "microwave_1") << r.out;
  r = hestia({"log", "--json", "--state", state_});
  EXPECT_NE(r.out.find("\"objects_mapped\""), std::string::npos) << r.out;

  // --dry-run leaves it; a map with the object gone removes it.
  std::ofstream(dir_ / "empty.jsonl") << json{{"frame", 0}, {"cloud", "f0.pcd"}, {"pose", {0, 0, 1.2, 0, 0.5, 1.2}},
                                              {"labels", json::object()}}.dump()
                                      << "\n";
  r = hestia({"perceive", "objects", (dir_ / "empty.jsonl").string(), "--optical", "--dry-run", "--state", state_});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(hestia({"query", "object(microwave_1, _, _, _)", "--state", state_}).code, 0);
  r = hestia({"perceive", "objects", (dir_ / "empty.jsonl").string(), "--optical", "--state", state_});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(hestia({"query", "object(microwave_1, _, _, _)", "--state", state_}).code, 2);

  std::ofstream(dir_ / "bad.jsonl") << "{\"cloud\": \"f0.pcd\"}\n";
  r = hestia({"perceive", "objects", (dir_ / "bad.jsonl").string(), "--state", state_});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("bad.jsonl:1:1:"), std::string::npos) << r.err;
}
