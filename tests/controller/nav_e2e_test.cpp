// End-to-end: `hestia plan` and `hestia map` run as a user would, on the
// AWS small house example and on small synthetic houses. Paths are checked
// against the map with hestia::navigation (collision-free for the robot
// radius, ending at the waypoints).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "hestia/navigation/map.hpp"
#include "hestia/navigation/planner.hpp"
#include "../navigation/test_util.hpp"
#include "run_hestia.hpp"

namespace {

namespace fs = std::filesystem;
namespace nav = hestia::navigation;
using nlohmann::json;

struct Result {
  int code = -1;
  std::string out, err;
};

using ::hestia::testing::slurp;

const fs::path kExample = fs::path(HESTIA_SOURCE_DIR) / "examples" / "aws_small_house";

class Nav : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hestia_nav_e2e_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs hestia with args (and --state in the test's folder), through the
  // shared helper: no shell, XDG_DATA_HOME inside the test's folder.
  Result hestia(std::vector<std::string> args, bool with_state = true) {
    if (with_state) {
      args.push_back("--state");
      args.push_back((dir_ / "state.db").string());
    }
    const ::hestia::testing::Run run = ::hestia::testing::run_program(HESTIA_BIN, std::move(args), dir_);
    if (!run.started) ADD_FAILURE() << "cannot start " << HESTIA_BIN;
    return {run.code, run.out, run.err};
  }

  fs::path write(const std::string& name, const std::string& text) {
    fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }

  // The example, or skip: its map comes from ../shared/data (copied here).
  void need_example() {
    if (!fs::exists(kExample / "map.yaml") || !fs::exists(kExample / "house.pl"))
      GTEST_SKIP() << "examples/aws_small_house (house.pl, map.yaml) is absent";
  }
  std::vector<std::string> example_args() {
    return {"--facts", (kExample / "house.pl").string(), "--map", (kExample / "map.yaml").string()};
  }

  // A synthetic house: 6 m x 3 m free room at 0.05 m, walls around, a
  // pillar at (3, 1.5); rooms a (1, 1.5) and b (5, 1.5) through door d (3, 0.5).
  std::vector<std::string> synthetic(const std::string& extra_facts = "") {
    cv::Mat img(60, 120, CV_8UC1, cv::Scalar(254));
    cv::rectangle(img, cv::Rect(0, 0, 120, 60), cv::Scalar(0), 1);
    cv::rectangle(img, cv::Point(56, 16), cv::Point(63, 33), cv::Scalar(0), cv::FILLED);  // x 2.8-3.2, y 1.3-2.2
    cv::imwrite((dir_ / "box.pgm").string(), img);
    write("box.yaml", "image: box.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                      "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
    write("box.pl", "room(a).\nroom(b).\ndoor(d).\n"
                    "connection(a, d, east, 200).\nconnection(d, b, east, 200).\n"
                    "waypoint(a, 1.0, 1.5, 0.0).\nwaypoint(d, 3.0, 0.6, 0.0).\nwaypoint(b, 5.0, 1.5, 0.0).\n" +
                        extra_facts);
    return {"--facts", (dir_ / "box.pl").string(), "--map", (dir_ / "box.yaml").string()};
  }

  fs::path dir_;
};

std::vector<std::string> operator+(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Checks a --json plan: the route, segments joining consecutive path nodes
// that have waypoints (a segment may go straight past rooms the route only
// crosses, named in its `passed`), every pose and piece on free cells of
// the grid.
void check_plan(const json& j, const nav::ClearanceGrid& grid, const std::string& from, const std::string& to) {
  ASSERT_EQ(j.size(), 4u) << j.dump();
  EXPECT_EQ(j["route"]["from"], from);
  EXPECT_EQ(j["route"]["to"], to);
  const auto path = j["route"]["path"].get<std::vector<std::string>>();
  ASSERT_LE(j["segments"].size(), path.size() - 1);
  double total = 0;
  std::size_t node = 0;  // the segment's `from` in path
  for (std::size_t i = 0; i < j["segments"].size(); ++i) {
    const json& s = j["segments"][i];
    EXPECT_EQ(s.size(), s.contains("passed") ? 6u : 5u);
    ASSERT_LT(node + 1, path.size()) << j.dump();
    EXPECT_EQ(s["from"], path[node]);
    for (const auto& p : s.value("passed", json::array())) {
      ASSERT_LT(++node + 1, path.size()) << j.dump();
      EXPECT_EQ(p, path[node]) << "passed in the route's order";
    }
    EXPECT_EQ(s["to"], path[++node]);
    const std::string seg = s["from"].get<std::string>() + "->" + s["to"].get<std::string>();
    const json& poses = s["poses"];
    ASSERT_GE(poses.size(), 2u);
    double len = 0;
    for (std::size_t k = 0; k < poses.size(); ++k) {
      const double x = poses[k]["x"], y = poses[k]["y"];
      EXPECT_TRUE(poses[k]["yaw"].is_number());
      EXPECT_TRUE(grid.free(x, y)) << seg << " pose " << k;
      if (k == 0) continue;
      const double px = poses[k - 1]["x"], py = poses[k - 1]["y"];
      EXPECT_TRUE(grid.segment_free({px, py}, {x, y})) << seg << " piece " << k;
      const double l = std::hypot(x - px, y - py);
      const int n = std::max(1, static_cast<int>(std::ceil(l / 0.005)));
      for (int m = 0; m <= n; ++m) {
        const double t = static_cast<double>(m) / n;
        ASSERT_TRUE(grid.free(px + t * (x - px), py + t * (y - py))) << seg;
      }
      len += l;
    }
    EXPECT_NEAR(s["length_m"].get<double>(), len, 1e-6);
    EXPECT_GE(s["planning_ms"].get<double>(), 0.0);
    total += len;
  }
  EXPECT_EQ(node + 1, path.size()) << "the segments end at the goal";
  EXPECT_NEAR(j["length_m"].get<double>(), total, 1e-6);
}

TEST_F(Nav, ExampleHouseChecksClean) {
  need_example();
  Result r = hestia({"check", (kExample / "house.pl").string(), "--json"}, false);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out), json::array()) << r.out;
}

TEST_F(Nav, ExampleEveryWaypointOnFreeFloor) {
  need_example();
  Result r = hestia({"query", "waypoint(N, X, Y, Yaw)", "--facts", (kExample / "house.pl").string(), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json w = json::parse(r.out);
  ASSERT_EQ(w.size(), 8u);
  const nav::OccupancyMap map = nav::load_map_yaml(kExample / "map.yaml");
  const nav::ClearanceGrid grid(map, {}, nav::PlanOptions{});
  for (const auto& s : w) {
    const double x = s["X"], y = s["Y"];
    EXPECT_EQ(map.state(map.world_to_cell(x, y)), nav::CellState::Free) << s.dump();
    EXPECT_EQ(grid.blocked_reason(x, y), "") << s.dump();
  }
}

TEST_F(Nav, ExamplePlansBetweenAllRooms) {
  need_example();
  const nav::OccupancyMap map = nav::load_map_yaml(kExample / "map.yaml");
  const std::vector<nav::Hazard> hob{{"hob", "stove", nav::Circle{8.45, -3.35, 0.35}}};
  const nav::ClearanceGrid grid(map, hob, nav::PlanOptions{});
  const std::vector<std::string> rooms{"bedroom", "living_room", "kitchen"};
  for (const auto& from : rooms)
    for (const auto& to : rooms) {
      if (from == to) continue;
      Result r = hestia(std::vector<std::string>{"plan", from, to, "--json"} + example_args());
      ASSERT_EQ(r.code, 0) << from << "->" << to << ": " << r.err;
      EXPECT_EQ(r.err, "");
      check_plan(json::parse(r.out), grid, from, to);
    }
}

TEST_F(Nav, PlanRouteIsThatOfHestiaRoute) {
  need_example();
  Result route = hestia({"route", "bedroom", "kitchen", "--json", "--facts", (kExample / "house.pl").string()});
  ASSERT_EQ(route.code, 0) << route.err;
  Result plan = hestia(std::vector<std::string>{"plan", "bedroom", "kitchen", "--json"} + example_args());
  ASSERT_EQ(plan.code, 0) << plan.err;
  EXPECT_EQ(json::parse(plan.out)["route"], json::parse(route.out));
}

TEST_F(Nav, PlanIsRepeatable) {
  need_example();
  Result a = hestia(std::vector<std::string>{"plan", "kitchen", "bedroom", "--json"} + example_args());
  Result b = hestia(std::vector<std::string>{"plan", "kitchen", "bedroom", "--json"} + example_args());
  ASSERT_EQ(a.code, 0) << a.err;
  json ja = json::parse(a.out), jb = json::parse(b.out);
  for (auto* j : {&ja, &jb}) {
    (*j)["planning_ms"] = 0;
    for (auto& s : (*j)["segments"]) s["planning_ms"] = 0;
  }
  EXPECT_EQ(ja, jb);
}

TEST_F(Nav, PlanTextAndPicture) {
  need_example();
  const fs::path png = dir_ / "plan.png";
  Result r = hestia(std::vector<std::string>{"plan", "bedroom", "kitchen", "--png", png.string()} + example_args());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("bedroom -> kitchen: 4 segments"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1. bedroom -> folding_door_01_002"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("picture: " + png.string()), std::string::npos) << r.out;
  const cv::Mat img = cv::imread(png.string());
  ASSERT_FALSE(img.empty());
  EXPECT_GT(img.cols, 500);
  // The planned path is drawn in magenta.
  int magenta = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      if (p[0] > 150 && p[1] < 60 && p[2] > 150) ++magenta;
    }
  EXPECT_GT(magenta, 200);
}

TEST_F(Nav, PlanWithoutMapIsAnError) {
  (void)synthetic();  // facts without map/1
  Result r = hestia({"plan", "a", "b", "--facts", (dir_ / "box.pl").string(), "--json"});
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(json::parse(r.out), json::parse(R"({"error":"no_map","message":"no map: pass --map MAP.yaml"})"));
  EXPECT_NE(r.err.find("no map: pass --map MAP.yaml"), std::string::npos) << r.err;
}

TEST_F(Nav, PlanUsesTheFactsMapWithoutMapOption) {
  need_example();
  Result with = hestia(std::vector<std::string>{"plan", "kitchen", "living_room", "--json"} + example_args());
  Result without = hestia({"plan", "kitchen", "living_room", "--json", "--facts", (kExample / "house.pl").string()});
  ASSERT_EQ(with.code, 0) << with.err;
  ASSERT_EQ(without.code, 0) << without.err;
  json a = json::parse(with.out), b = json::parse(without.out);
  for (auto* j : {&a, &b}) {
    (*j)["planning_ms"] = 0;
    for (auto& s : (*j)["segments"]) s["planning_ms"] = 0;
  }
  EXPECT_EQ(a, b);
  // An explicit --map wins over map/1.
  const fs::path bad = write("bad.yaml", "image: gone.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  Result other = hestia({"plan", "kitchen", "living_room", "--facts", (kExample / "house.pl").string(), "--map",
                         bad.string()});
  EXPECT_EQ(other.code, 1);
  EXPECT_NE(other.err.find("gone.pgm"), std::string::npos) << other.err;
}

TEST_F(Nav, NoRouteExitsTwo) {
  need_example();
  ASSERT_EQ(hestia({"door", "close", "folding_door_01_001", "--facts", (kExample / "house.pl").string()}).code, 0);
  ASSERT_EQ(hestia({"door", "close", "folding_door_01_002", "--facts", (kExample / "house.pl").string()}).code, 0);
  Result r = hestia(std::vector<std::string>{"plan", "bedroom", "kitchen", "--json"} + example_args());
  EXPECT_EQ(r.code, 2) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["error"], "no_route");
  EXPECT_EQ(j["blocked_by"].size(), 1u);
  EXPECT_NE(r.err.find("no route from bedroom to kitchen: blocked by door"), std::string::npos) << r.err;
}

TEST_F(Nav, UnknownNodeSuggests) {
  need_example();
  Result r = hestia(std::vector<std::string>{"plan", "bedrom", "kitchen"} + example_args());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("unknown node 'bedrom'; did you mean bedroom?"), std::string::npos) << r.err;
}

TEST_F(Nav, BadMapIsAnErrorNamingTheFile) {
  need_example();
  const fs::path bad = write("bad.yaml", "image: gone.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  Result r = hestia({"plan", "bedroom", "kitchen", "--facts", (kExample / "house.pl").string(), "--map",
                     bad.string(), "--json"});
  EXPECT_EQ(r.code, 1);
  const json j = json::parse(r.out);
  EXPECT_EQ(j["error"], "map_error");
  EXPECT_NE(j["message"].get<std::string>().find("gone.pgm"), std::string::npos) << r.out;
}

TEST_F(Nav, SyntheticPlanIsCollisionFree) {
  const auto args = synthetic();
  Result r = hestia(std::vector<std::string>{"plan", "a", "b", "--json"} + args);
  ASSERT_EQ(r.code, 0) << r.err;
  const nav::OccupancyMap map = nav::load_map_yaml(dir_ / "box.yaml");
  const nav::ClearanceGrid grid(map, {}, nav::PlanOptions{});
  check_plan(json::parse(r.out), grid, "a", "b");
}

TEST_F(Nav, WaypointInObstacleNamesTheNode) {
  // The door's waypoint moved onto the pillar.
  auto args = synthetic();
  write("box.pl", slurp(dir_ / "box.pl").replace(slurp(dir_ / "box.pl").find("waypoint(d, 3.0, 0.6"), 20,
                                                        "waypoint(d, 3.0, 1.8"));
  Result r = hestia(std::vector<std::string>{"plan", "a", "b", "--json"} + args);
  EXPECT_EQ(r.code, 1);
  const json j = json::parse(r.out);
  EXPECT_EQ(j["error"], "waypoint_blocked");
  EXPECT_EQ(j["node"], "d");
  EXPECT_EQ(j["reason"], "obstacle");
  EXPECT_NE(r.err.find("waypoint of d is on an obstacle"), std::string::npos) << r.err;
}

TEST_F(Nav, HazardOnWaypointNamesNodeAndHazard) {
  const auto args = synthetic("hazard(spill, liquid, b, circle(5.0, 1.4, 0.3)).\n");
  Result r = hestia(std::vector<std::string>{"plan", "a", "b", "--json"} + args);
  EXPECT_EQ(r.code, 1);
  const json j = json::parse(r.out);
  EXPECT_EQ(j["node"], "b");
  EXPECT_EQ(j["reason"], "hazard:spill");
}

TEST_F(Nav, HazardKeepOutIsRespected) {
  // A polygon hazard over the straight way from a to the door.
  const auto args = synthetic("hazard(rug, step, a, polygon([point(1.6,0.2), point(2.2,0.2), point(2.2,1.2), point(1.6,1.2)])).\n");
  Result r = hestia(std::vector<std::string>{"plan", "a", "b", "--json"} + args);
  ASSERT_EQ(r.code, 0) << r.err;
  const nav::OccupancyMap map = nav::load_map_yaml(dir_ / "box.yaml");
  const std::vector<nav::Hazard> hz{
      {"rug", "step", nav::Polygon{{{1.6, 0.2}, {2.2, 0.2}, {2.2, 1.2}, {1.6, 1.2}}}}};
  const nav::ClearanceGrid grid(map, hz, nav::PlanOptions{});
  check_plan(json::parse(r.out), grid, "a", "b");
}

TEST_F(Nav, UnplannableSegmentNamesIt) {
  // A wall from the south wall to the north wall at x = 4 cuts b off.
  auto args = synthetic();
  cv::Mat img = cv::imread((dir_ / "box.pgm").string(), cv::IMREAD_GRAYSCALE);
  cv::rectangle(img, cv::Point(79, 0), cv::Point(81, 59), cv::Scalar(0), cv::FILLED);
  cv::imwrite((dir_ / "box.pgm").string(), img);
  Result r = hestia(std::vector<std::string>{"plan", "a", "b", "--json"} + args);
  EXPECT_EQ(r.code, 1);
  const json j = json::parse(r.out);
  EXPECT_EQ(j["error"], "no_path");
  EXPECT_EQ(j["from"], "d");
  EXPECT_EQ(j["to"], "b");
  EXPECT_NE(r.err.find("no path from d to b"), std::string::npos) << r.err;
}

TEST_F(Nav, RobotRadiusOption) {
  const auto args = synthetic();
  // 1 m of clearance does not fit in a 3 m wide room with a pillar.
  Result r = hestia(std::vector<std::string>{"plan", "a", "b", "--json", "--robot-radius", "1.0"} + args);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(json::parse(r.out)["error"], "waypoint_blocked");
  Result bad = hestia(std::vector<std::string>{"plan", "a", "b", "--robot-radius", "-1"} + args);
  EXPECT_EQ(bad.code, 1);
}

TEST_F(Nav, MapDrawsTheHouse) {
  need_example();
  const fs::path png = dir_ / "house.png";
  ASSERT_EQ(hestia({"door", "close", "folding_door_01_001", "--facts", (kExample / "house.pl").string()}).code, 0);
  Result r = hestia(std::vector<std::string>{"map", "--png", png.string(), "--json"} + example_args());
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["nodes"], 8);
  EXPECT_EQ(j["edges"], 9);
  EXPECT_EQ(j["hazards"], 1);
  const cv::Mat img = cv::imread(png.string());
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, j["width"].get<int>());
  // One closed door (red) and three open ones (green) are drawn.
  int red = 0, green = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      if (p[2] > 200 && p[1] < 60 && p[0] < 60) ++red;
      if (p[1] > 150 && p[0] < 80 && p[2] < 80) ++green;
    }
  EXPECT_GT(red, 50);
  EXPECT_GT(green, 3 * 50);
}

TEST_F(Nav, MapWithoutMapDrawsOnBlank) {
  const fs::path png = dir_ / "thesis.png";
  Result r = hestia({"map", "--png", png.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("picture: " + png.string()), std::string::npos) << r.out;
  EXPECT_FALSE(cv::imread(png.string()).empty());
}

TEST_F(Nav, MapNeedsPng) {
  Result r = hestia({"map"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--png"), std::string::npos) << r.err;
}

TEST_F(Nav, MapUnwritablePng) {
  Result r = hestia({"map", "--png", (dir_ / "no" / "dir" / "x.png").string(), "--json"});
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(json::parse(r.out)["error"], "png_error");
}


// ---------------------------------------------------------------------------
// Plans' headings; pictures' key, start and goal, north and UTF-8 names.

const fs::path kThesis = fs::path(HESTIA_SOURCE_DIR) / "facts" / "thesis_house.pl";
const fs::path kUnicode = fs::path(HESTIA_SOURCE_DIR) / "tests" / "data" / "unicode_house";

// The thesis house has no map: a free 16 m x 13 m one with walls round it.
fs::path thesis_map(const fs::path& dir) {
  cv::Mat img(130, 160, CV_8UC1, cv::Scalar(254));
  cv::rectangle(img, cv::Rect(0, 0, 160, 130), cv::Scalar(0), 1);
  cv::imwrite((dir / "thesis.pgm").string(), img);
  std::ofstream(dir / "thesis.yaml") << "image: thesis.pgm\nresolution: 0.1\norigin: [-5.0, -6.0, 0.0]\nnegate: 0\n"
                                        "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  return dir / "thesis.yaml";
}

// `hestia plan` poses face the next pose as `hestia waypoints` poses do,
// the last keeping its node's yaw: on free floor every segment is straight,
// so the plan's poses are the waypoints'.
TEST_F(Nav, PlanHeadingsAreThoseOfWaypoints) {
  const std::string map = thesis_map(dir_).string();
  Result w = hestia({"waypoints", "kitchen", "bathroom", "--format", "json", "--facts", kThesis.string()});
  ASSERT_EQ(w.code, 0) << w.err;
  Result p = hestia({"plan", "kitchen", "bathroom", "--json", "--facts", kThesis.string(), "--map", map});
  ASSERT_EQ(p.code, 0) << p.err;
  const json poses = json::parse(w.out)["poses"], segs = json::parse(p.out)["segments"];
  ASSERT_EQ(segs.size() + 1, poses.size()) << p.out;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    ASSERT_EQ(segs[i]["poses"].size(), 2u) << segs[i].dump();
    EXPECT_EQ(segs[i]["from"], poses[i]["node"]);
    EXPECT_NEAR(segs[i]["poses"][0]["yaw"].get<double>(), poses[i]["yaw"].get<double>(), 1e-9) << poses[i]["node"];
    EXPECT_NEAR(segs[i]["poses"][1]["yaw"].get<double>(), poses[i + 1]["yaw"].get<double>(), 1e-9)
        << poses[i + 1]["node"];
  }
  // The last keeps bathroom's own yaw (-1.5708); kitchen faces door_one (east).
  EXPECT_NEAR(segs.back()["poses"][1]["yaw"].get<double>(), -1.5708, 1e-9);
  EXPECT_NEAR(segs[0]["poses"][0]["yaw"].get<double>(), 0.0, 1e-9);
}

using hestia::navigation::test::pixels_near;

// The picture of a plan: start and goal marked at their waypoints, a key
// below the map with a scale bar of a round length and (the map YAML has
// `north`) a north arrow; the names are UTF-8 and drawn without warnings.
TEST_F(Nav, PlanPictureHasAKeyMarkersAndNorth) {
  const fs::path png = dir_ / "plan.png";
  Result r = hestia({"plan", "cocina", "baño", "--png", png.string(), "--facts", (kUnicode / "house.pl").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("font"), std::string::npos) << r.err;
  const cv::Mat img = cv::imread(png.string());
  ASSERT_FALSE(img.empty());
  const nav::OccupancyMap map = nav::load_map_yaml(kUnicode / "map.yaml");
  const int scale = 2, map_rows = map.rows() * scale;  // all known: no crop
  ASSERT_GT(img.rows, map_rows + 30) << "no key below the map";
  auto box = [&](double x, double y) {
    const cv::Point2d p = map.world_to_image(x, y);
    return cv::Rect(static_cast<int>(p.x * scale) - 6, static_cast<int>(p.y * scale) - 6, 13, 13);
  };
  EXPECT_GT(pixels_near(img, box(1.0, 1.5), {160, 160, 0}, 12), 40);  // start: cocina
  EXPECT_GT(pixels_near(img, box(7.0, 1.5), {0, 0, 0}, 2), 40);       // goal: baño
  const cv::Rect key(0, map_rows + 1, img.cols, img.rows - map_rows - 1);
  // The scale bar: 2 m at 0.05 m a cell and 2 px a cell is 80 px of black.
  int longest = 0;
  for (int y = key.y; y < key.y + key.height; ++y)
    for (int x = key.x, run = 0; x < key.x + key.width; ++x) {
      run = img.at<cv::Vec3b>(y, x) == cv::Vec3b(0, 0, 0) ? run + 1 : 0;
      longest = std::max(longest, run);
    }
  EXPECT_EQ(longest, 80);
  EXPECT_GT(pixels_near(img, key, {60, 20, 20}, 4), 20) << "no north arrow";
  // The thesis house drawn on a blank canvas has no north.
  const fs::path blank = dir_ / "thesis.png";
  ASSERT_EQ(hestia({"map", "--png", blank.string()}).code, 0);
  const cv::Mat t = cv::imread(blank.string());
  EXPECT_EQ(pixels_near(t, cv::Rect(0, 0, t.cols, t.rows), {60, 20, 20}, 4), 0);
}

// A route that only crosses a room goes straight from door to door when
// that is free, not by the room's centre: salón's waypoint (4.0, 2.2) is
// off the line from puerta_ñ (2.5, 1.5) to puerta_b (5.5, 1.5). The
// segment names the room it went past; start and goal rooms are visited.
TEST_F(Nav, PlanGoesStraightPastARoomItOnlyCrosses) {
  const std::string facts = (kUnicode / "house.pl").string();
  Result r = hestia({"plan", "cocina", "baño", "--json", "--facts", facts});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["route"]["path"], json::array({"cocina", "puerta_ñ", "salón", "puerta_b", "baño"})) << r.out;
  ASSERT_EQ(j["segments"].size(), 3u) << r.out;
  EXPECT_EQ(j["segments"][1]["from"], "puerta_ñ");
  EXPECT_EQ(j["segments"][1]["to"], "puerta_b");
  EXPECT_EQ(j["segments"][1]["passed"], json::array({"salón"}));
  EXPECT_EQ(j["segments"][0]["passed"], json::array());
  for (const auto& s : j["segments"])
    for (const auto& p : s["poses"])
      EXPECT_GT(std::hypot(p["x"].get<double>() - 4.0, p["y"].get<double>() - 2.2), 0.3) << s.dump();
  EXPECT_NEAR(j["length_m"].get<double>(), 6.0, 1e-9);
  const nav::OccupancyMap map = nav::load_map_yaml(kUnicode / "map.yaml");
  const nav::ClearanceGrid grid(map, {}, nav::PlanOptions{});
  check_plan(j, grid, "cocina", "baño");
  // salón as the goal is visited: the plan ends at its waypoint.
  Result g = hestia({"plan", "cocina", "salón", "--json", "--facts", facts});
  ASSERT_EQ(g.code, 0) << g.err;
  const json last = json::parse(g.out)["segments"].back()["poses"].back();
  EXPECT_NEAR(last["x"].get<double>(), 4.0, 1e-9);
  EXPECT_NEAR(last["y"].get<double>(), 2.2, 1e-9);
}

// The text of a plan names what it passed, and its table lines up by
// display width: the lengths end in the same column whatever the accents.
TEST_F(Nav, PlanTableAlignsByDisplayWidth) {
  Result r = hestia({"plan", "cocina", "baño", "--facts", (kUnicode / "house.pl").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("2. puerta_ñ -> puerta_b (past salón)"), std::string::npos) << r.out;
  const auto rows = ::hestia::testing::lines_with(r.out, " poses");
  ASSERT_EQ(rows.size(), 3u) << r.out;
  for (const auto& row : rows)
    EXPECT_EQ(::hestia::testing::display_column(row, row.find(" m  ")),
              ::hestia::testing::display_column(rows[0], rows[0].find(" m  ")))
        << r.out;
}

// `hestia run --png` draws the house with the route driven, as `hestia
// demo` does: the path (magenta) and its entry in the key, which the same
// house drawn by `hestia map` (no route) lacks.
TEST_F(Nav, RunDrawsTheRouteDrivenWithPng) {
  const fs::path script = fs::path(HESTIA_SOURCE_DIR) / "examples" / "scripts" / "thesis_morning.pl";
  const fs::path png = dir_ / "run.png", plain = dir_ / "map.png";
  Result r = hestia({"run", script.string(), "--png", png.string()}, false);  // its own temporary state
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("  end  "), std::string::npos) << "the timeline is printed first: " << r.out;
  EXPECT_NE(r.out.find("picture: " + png.string()), std::string::npos) << r.out;
  ASSERT_EQ(hestia({"map", "--png", plain.string()}).code, 0);
  const cv::Mat img = cv::imread(png.string()), base = cv::imread(plain.string());
  ASSERT_FALSE(img.empty());
  ASSERT_FALSE(base.empty());
  const cv::Vec3b path(200, 0, 200);
  EXPECT_GT(pixels_near(img, cv::Rect(0, 0, img.cols, img.rows), path, 12), 300);
  EXPECT_EQ(pixels_near(base, cv::Rect(0, 0, base.cols, base.rows), path, 12), 0);
  // --json: the timeline's lines, then the picture's.
  Result j = hestia({"run", script.string(), "--png", png.string(), "--json"}, false);
  ASSERT_EQ(j.code, 0) << j.err;
  const auto lines = ::hestia::testing::lines_with(j.out, "{");
  ASSERT_GE(lines.size(), 3u);
  for (const auto& l : lines) EXPECT_TRUE(json::accept(l)) << l;
  EXPECT_EQ(json::parse(lines.back()), json({{"png", png.string()}, {"width", img.cols}, {"height", img.rows}}));
  // A PNG that cannot be written is an error naming it.
  Result bad = hestia({"run", script.string(), "--png", (dir_ / "no" / "dir" / "r.png").string()}, false);
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("r.png"), std::string::npos) << bad.err;
}

}  // namespace
