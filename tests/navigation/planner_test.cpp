#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <opencv2/imgproc.hpp>

#include "hestia/navigation/map.hpp"
#include "hestia/navigation/planner.hpp"
#include "test_util.hpp"

namespace hestia::navigation {
namespace {

constexpr double kRes = 0.05;

// 5 m x 3 m, origin (0, 0); occupied border; a wall at x in [2.4, 2.6]
// from the south wall up to y = 2.2 (a gap of 0.8 m at the north end) when
// `gap`, else closing the room.
OccupancyMap walled_map(bool gap = true) {
  cv::Mat v(60, 100, CV_8SC1, cv::Scalar(0));
  cv::rectangle(v, cv::Rect(0, 0, 100, 60), cv::Scalar(100), 1);
  // rows: y = 3 - (row + 0.5) * 0.05; y <= 2.2 -> row >= 16
  const int top_row = gap ? 16 : 0;
  cv::rectangle(v, cv::Point(48, top_row), cv::Point(51, 59), cv::Scalar(100), cv::FILLED);
  MapMetadata meta;
  meta.resolution = kRes;
  return OccupancyMap(v, meta);
}

// Every pose and points every res/10 along each piece lie on free cells.
void expect_collision_free(const ClearanceGrid& g, const Segment& s) {
  ASSERT_GE(s.poses.size(), 2u);
  for (std::size_t i = 0; i < s.poses.size(); ++i) {
    EXPECT_TRUE(g.free(s.poses[i].x, s.poses[i].y)) << s.from << "->" << s.to << " pose " << i;
    if (i == 0) continue;
    const Pose2 a = s.poses[i - 1], b = s.poses[i];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    const int n = std::max(1, static_cast<int>(std::ceil(len / (kRes / 10))));
    for (int k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      const double x = a.x + t * (b.x - a.x), y = a.y + t * (b.y - a.y);
      ASSERT_TRUE(g.free(x, y)) << s.from << "->" << s.to << " piece " << i << " at (" << x << ", " << y << ")";
    }
  }
}

// The segment runs from a's waypoint to b's, its first pose facing its
// second (headings: see face_next_across below).
void expect_ends_at(const Segment& s, const Waypoint& a, const Waypoint& b) {
  EXPECT_EQ(s.from, a.node);
  EXPECT_EQ(s.to, b.node);
  EXPECT_DOUBLE_EQ(s.poses.front().x, a.x);
  EXPECT_DOUBLE_EQ(s.poses.front().y, a.y);
  EXPECT_NEAR(s.poses.front().yaw, std::atan2(s.poses[1].y - a.y, s.poses[1].x - a.x), 1e-12);
  EXPECT_DOUBLE_EQ(s.poses.back().x, b.x);
  EXPECT_DOUBLE_EQ(s.poses.back().y, b.y);
}

// Every pose faces the next of the route (a segment's last faces the next
// segment's second) and the route's last keeps its waypoint's yaw, as
// `hestia waypoints` (kb/prolog/waypoints.pl) does.
void expect_faces_next(const std::vector<Segment>& segs, double last_yaw) {
  std::vector<Pose2> route;
  for (const auto& s : segs)
    for (std::size_t k = route.empty() ? 0 : 1; k < s.poses.size(); ++k) route.push_back(s.poses[k]);
  for (std::size_t k = 0; k + 1 < route.size(); ++k)
    EXPECT_NEAR(route[k].yaw, std::atan2(route[k + 1].y - route[k].y, route[k + 1].x - route[k].x), 1e-12)
        << "pose " << k;
  EXPECT_DOUBLE_EQ(route.back().yaw, last_yaw);
  for (std::size_t i = 1; i < segs.size(); ++i)
    EXPECT_DOUBLE_EQ(segs[i].poses.front().yaw, segs[i - 1].poses.back().yaw) << "segment " << i;
}

double length(const Segment& s) {
  double l = 0;
  for (std::size_t i = 1; i < s.poses.size(); ++i)
    l += std::hypot(s.poses[i].x - s.poses[i - 1].x, s.poses[i].y - s.poses[i - 1].y);
  return l;
}

TEST(Clearance, InflationByRobotRadius) {
  const OccupancyMap m = walled_map();
  // The wall's west face is at x = 2.4; a point 0.2 m west of it.
  const ClearanceGrid wide(m, {}, PlanOptions{});  // radius 0.25
  const ClearanceGrid thin(m, {}, PlanOptions{.robot_radius = 0.1});
  EXPECT_FALSE(wide.free(2.2 - 0.01, 1.0));
  EXPECT_TRUE(thin.free(2.2 - 0.01, 1.0));
  EXPECT_TRUE(wide.free(2.0, 1.0));
  EXPECT_EQ(wide.blocked_reason(2.19, 1.0), "too_close");
  EXPECT_EQ(wide.blocked_reason(2.5, 1.0), "obstacle");
  EXPECT_EQ(wide.blocked_reason(-1.0, 1.0), "outside_map");
  EXPECT_EQ(wide.blocked_reason(1.0, 1.0), "");
  // Radius 0: only the obstacle cells themselves are blocked.
  const ClearanceGrid none(m, {}, PlanOptions{.robot_radius = 0});
  EXPECT_TRUE(none.free(2.37, 1.0));
  EXPECT_FALSE(none.free(2.41, 1.0));
}

TEST(Clearance, UnknownIsBlockedUnlessAllowed) {
  cv::Mat v(20, 20, CV_8SC1, cv::Scalar(0));
  v(cv::Rect(10, 0, 10, 20)).setTo(-1);
  MapMetadata meta;
  meta.resolution = 0.1;
  const OccupancyMap m(v, meta);
  const ClearanceGrid strict(m, {}, PlanOptions{.robot_radius = 0});
  const ClearanceGrid lax(m, {}, PlanOptions{.robot_radius = 0, .unknown_is_free = true});
  EXPECT_FALSE(strict.free(1.5, 1.0));
  EXPECT_EQ(strict.blocked_reason(1.5, 1.0), "unknown");
  EXPECT_TRUE(lax.free(1.5, 1.0));
}

TEST(Clearance, HazardsAreKeptOut) {
  const OccupancyMap m = walled_map();
  const std::vector<Hazard> hz{{"stove", "stove", Circle{1.0, 1.0, 0.3}},
                               {"rug", "step", Polygon{{{3.5, 0.5}, {4.5, 0.5}, {4.5, 1.5}, {3.5, 1.5}}}}};
  const ClearanceGrid g(m, hz, PlanOptions{});
  EXPECT_EQ(g.blocked_reason(1.0, 1.0), "hazard:stove");
  EXPECT_EQ(g.blocked_reason(1.0, 1.5), "hazard:stove");  // within the radius of its edge
  EXPECT_TRUE(g.free(1.0, 1.6));
  EXPECT_EQ(g.blocked_reason(4.0, 1.0), "hazard:rug");
  EXPECT_FALSE(g.free(3.3, 1.0));
  EXPECT_TRUE(g.free(3.2, 1.0));
  EXPECT_GT(cv::countNonZero(g.hazard_mask()), 0);
}

TEST(Clearance, SegmentCheckIsExact) {
  cv::Mat v(10, 10, CV_8SC1, cv::Scalar(0));
  v.at<std::int8_t>(4, 5) = 100;  // one occupied cell: x in [0.5, 0.6], y in [0.5, 0.6]
  MapMetadata meta;
  meta.resolution = 0.1;
  const OccupancyMap m(v, meta);
  const ClearanceGrid g(m, {}, PlanOptions{.robot_radius = 0});
  EXPECT_FALSE(g.segment_free({0.05, 0.51}, {0.95, 0.59}));  // grazes the cell
  EXPECT_TRUE(g.segment_free({0.05, 0.45}, {0.95, 0.45}));
  EXPECT_TRUE(g.segment_free({0.05, 0.61}, {0.95, 0.61}));
  EXPECT_FALSE(g.segment_free({0.55, 0.05}, {0.55, 0.95}));
  EXPECT_FALSE(g.segment_free({0.45, 0.45}, {0.65, 0.65}));  // through the corner
  EXPECT_TRUE(g.segment_free({0.2, 0.2}, {0.2, 0.2}));
}

TEST(Plan, StraightLineWhenClear) {
  const OccupancyMap m = walled_map();
  const std::vector<Waypoint> w{{"a", 0.5, 0.5, 0.0}, {"b", 2.0, 2.5, 1.0}};
  const auto segs = plan_route(m, w, {});
  ASSERT_EQ(segs.size(), 1u);
  EXPECT_EQ(segs[0].poses.size(), 2u);
  expect_ends_at(segs[0], w[0], w[1]);
  EXPECT_NEAR(segs[0].length_m, std::hypot(1.5, 2.0), 1e-9);
  EXPECT_GE(segs[0].planning_ms, 0.0);
}

TEST(Plan, AroundTheWallCollisionFree) {
  const OccupancyMap m = walled_map();
  const std::vector<Waypoint> w{{"west", 1.0, 0.5, 0.0}, {"east", 4.0, 0.5, 3.14}, {"back", 1.2, 1.0, 0.0}};
  const PlanOptions o;
  const ClearanceGrid g(m, {}, o);
  const auto segs = plan_route(g, w, o);
  ASSERT_EQ(segs.size(), 2u);
  for (std::size_t i = 0; i < segs.size(); ++i) {
    expect_ends_at(segs[i], w[i], w[i + 1]);
    expect_collision_free(g, segs[i]);
    EXPECT_GT(segs[i].poses.size(), 2u);
    EXPECT_NEAR(segs[i].length_m, length(segs[i]), 1e-9);
    // Must go over the wall's top (y > 2.2 + radius) and is not absurdly long.
    double max_y = 0;
    for (const auto& p : segs[i].poses) max_y = std::max(max_y, p.y);
    EXPECT_GT(max_y, 2.45);
    EXPECT_LT(segs[i].length_m, 8.0);
  }
  expect_faces_next(segs, w.back().yaw);
}

// Straight segments: the plan's poses are the route's waypoints with the
// yaws `hestia waypoints` gives them (each facing the next, the last its
// own; two at one place keep the first's yaw).
TEST(Plan, HeadingsAreThoseOfWaypoints) {
  const OccupancyMap m = walled_map();
  const std::vector<Waypoint> w{{"a", 0.5, 0.5, 2.0}, {"b", 1.5, 0.5, 2.0}, {"c", 1.5, 1.5, 0.3},
                                {"c2", 1.5, 1.5, 0.7}, {"d", 0.5, 2.5, -1.0}};
  const auto segs = plan_route(m, w, {});
  ASSERT_EQ(segs.size(), 4u);
  EXPECT_DOUBLE_EQ(segs[0].poses.front().yaw, 0.0);                            // a faces b (east)
  EXPECT_DOUBLE_EQ(segs[0].poses.back().yaw, std::atan2(1.0, 0.0));            // b faces c (north)
  EXPECT_DOUBLE_EQ(segs[1].poses.front().yaw, std::atan2(1.0, 0.0));
  EXPECT_DOUBLE_EQ(segs[1].poses.back().yaw, 0.3);                             // c is where c2 is: its own
  EXPECT_DOUBLE_EQ(segs[3].poses.front().yaw, std::atan2(1.0, -1.0));          // c2 faces d
  EXPECT_DOUBLE_EQ(segs[3].poses.back().yaw, -1.0);                            // the last keeps its yaw
}

// Rooms the route only crosses: left out when the straight way past them
// is free, kept (and planned round the wall) when it is not.
TEST(Plan, PassThroughWaypointLeftOutWhenTheWayPastIsFree) {
  const OccupancyMap m = walled_map();
  // door_w -> room (north, off the line) -> door_e, all west of the wall.
  const std::vector<Waypoint> w{{"door_w", 0.5, 0.5, 0}, {"room", 1.2, 2.5, 0, true}, {"door_e", 2.0, 0.5, 0}};
  const auto segs = plan_route(m, w, {});
  ASSERT_EQ(segs.size(), 1u);
  EXPECT_EQ(segs[0].from, "door_w");
  EXPECT_EQ(segs[0].to, "door_e");
  EXPECT_EQ(segs[0].passed, std::vector<std::string>{"room"});
  EXPECT_EQ(segs[0].poses.size(), 2u);
  EXPECT_NEAR(segs[0].length_m, 1.5, 1e-9);
  // Not marked pass-through: the route goes to it.
  auto stop = w;
  stop[1].pass_through = false;
  const auto via = plan_route(m, stop, {});
  ASSERT_EQ(via.size(), 2u);
  EXPECT_TRUE(via[0].passed.empty());
  EXPECT_EQ(via[0].to, "room");
}

TEST(Plan, PassThroughWaypointKeptWhenTheWayPastIsBlocked) {
  const OccupancyMap m = walled_map();
  // The wall (x 2.4..2.6, open above y = 2.2) lies between the doors; the
  // room is in the gap above it, so going by it is the way.
  const std::vector<Waypoint> w{{"door_w", 1.0, 0.5, 0}, {"room", 2.5, 2.6, 0, true}, {"door_e", 4.0, 0.5, 0}};
  const auto segs = plan_route(m, w, {});
  ASSERT_EQ(segs.size(), 2u);
  EXPECT_EQ(segs[0].to, "room");
  EXPECT_TRUE(segs[0].passed.empty());
  EXPECT_TRUE(segs[1].passed.empty());
  // The first and last are kept even when marked.
  auto ends = w;
  ends.front().pass_through = ends.back().pass_through = true;
  EXPECT_EQ(plan_route(m, ends, {}).size(), 2u);
}

TEST(Plan, SeededPlansRepeat) {
  const OccupancyMap m = walled_map();
  const std::vector<Waypoint> w{{"west", 1.0, 0.5, 0.0}, {"east", 4.0, 0.5, 0.0}};
  const auto a = plan_route(m, w, {}, PlanOptions{.seed = 42});
  const auto b = plan_route(m, w, {}, PlanOptions{.seed = 7});  // something else in between
  const auto c = plan_route(m, w, {}, PlanOptions{.seed = 42});
  ASSERT_EQ(a[0].poses.size(), c[0].poses.size());
  for (std::size_t i = 0; i < a[0].poses.size(); ++i) {
    EXPECT_DOUBLE_EQ(a[0].poses[i].x, c[0].poses[i].x);
    EXPECT_DOUBLE_EQ(a[0].poses[i].y, c[0].poses[i].y);
  }
  (void)b;
}

TEST(Plan, WaypointOnObstacleNamesTheNode) {
  const OccupancyMap m = walled_map();
  try {
    (void)plan_route(m, {{"a", 1.0, 0.5, 0}, {"pillar", 2.5, 1.0, 0}}, {});
    FAIL() << "no error";
  } catch (const BlockedWaypointError& e) {
    EXPECT_EQ(e.node(), "pillar");
    EXPECT_EQ(e.reason(), "obstacle");
    EXPECT_NE(std::string(e.what()).find("waypoint of pillar is on an obstacle"), std::string::npos) << e.what();
  }
}

TEST(Plan, WaypointInHazardNamesNodeAndHazard) {
  const OccupancyMap m = walled_map();
  try {
    (void)plan_route(m, {{"stove_side", 1.0, 1.0, 0}, {"b", 1.5, 2.5, 0}}, {{"stove", "stove", Circle{1.0, 1.0, 0.2}}});
    FAIL() << "no error";
  } catch (const BlockedWaypointError& e) {
    EXPECT_EQ(e.node(), "stove_side");
    EXPECT_EQ(e.reason(), "hazard:stove");
    EXPECT_NE(std::string(e.what()).find("inside hazard stove"), std::string::npos) << e.what();
  }
}

TEST(Plan, WaypointOutsideTheMap) {
  const OccupancyMap m = walled_map();
  EXPECT_THROW((void)plan_route(m, {{"a", 1.0, 0.5, 0}, {"far", 50.0, 0.5, 0}}, {}), BlockedWaypointError);
  EXPECT_THROW((void)plan_route(m, {{"nan", NAN, 0.5, 0}}, {}), BlockedWaypointError);
}

TEST(Plan, ClosedRoomNamesTheSegment) {
  const OccupancyMap m = walled_map(/*gap=*/false);
  try {
    (void)plan_route(m, {{"a", 1.0, 0.5, 0}, {"b", 1.0, 2.0, 0}, {"c", 4.0, 0.5, 0}}, {});
    FAIL() << "no error";
  } catch (const NoPathError& e) {
    EXPECT_EQ(e.from(), "b");
    EXPECT_EQ(e.to(), "c");
    EXPECT_NE(std::string(e.what()).find("no path from b to c"), std::string::npos) << e.what();
  }
}

TEST(Plan, HazardClosingTheGapBlocksTheSegment) {
  const OccupancyMap m = walled_map();
  const std::vector<Hazard> hz{{"bag", "obstacle", Polygon{{{2.3, 2.1}, {2.7, 2.1}, {2.7, 3.0}, {2.3, 3.0}}}}};
  EXPECT_THROW((void)plan_route(m, {{"w", 1.0, 0.5, 0}, {"e", 4.0, 0.5, 0}}, hz), NoPathError);
  // A wider robot does not fit through the gap either.
  EXPECT_THROW((void)plan_route(m, {{"w", 1.0, 1.5, 0}, {"e", 4.0, 1.5, 0}}, {}, PlanOptions{.robot_radius = 0.45}),
               NoPathError);
}

TEST(Plan, TimeBudgetExhaustedNamesTheSegment) {
  const OccupancyMap m = walled_map();
  try {
    (void)plan_route(m, {{"west", 1.0, 0.5, 0}, {"east", 4.0, 0.5, 0}}, {}, PlanOptions{.time_budget_s = 1e-9});
    FAIL() << "no error";
  } catch (const NoPathError& e) {
    EXPECT_EQ(e.from(), "west");
    EXPECT_EQ(e.to(), "east");
    EXPECT_NE(std::string(e.what()).find("the planner found none within"), std::string::npos) << e.what();
  }
}

TEST(Plan, BadOptions) {
  const OccupancyMap m = walled_map();
  EXPECT_THROW((void)plan_route(m, {}, {}, PlanOptions{.robot_radius = -1}), std::invalid_argument);
  EXPECT_THROW((void)plan_route(m, {}, {}, PlanOptions{.time_budget_s = 0}), std::invalid_argument);
  EXPECT_TRUE(plan_route(m, {{"only", 1.0, 1.0, 0}}, {}).empty());
}

TEST(PlanAws, AcrossTheRealHouse) {
  const auto yaml = test::aws_map_yaml();
  if (yaml.empty()) GTEST_SKIP() << "../shared/data/aws_small_house is absent: the real-map test needs it";
  const OccupancyMap m = load_map_yaml(yaml);
  const PlanOptions o;
  const ClearanceGrid g(m, {}, o);
  // Bedroom (west) -> living room -> kitchen (east), points on free floor.
  const std::vector<Waypoint> w{{"bedroom", -6.45, -0.69, 0}, {"living_room", 1.19, 0.5, 0},
                                {"kitchen", 7.86, -1.59, 0}, {"bedroom", -6.45, -0.69, 0}};
  const auto segs = plan_route(g, w, o);
  ASSERT_EQ(segs.size(), 3u);
  for (std::size_t i = 0; i < segs.size(); ++i) {
    expect_ends_at(segs[i], w[i], w[i + 1]);
    expect_collision_free(g, segs[i]);
    EXPECT_LT(segs[i].planning_ms, 1000.0);
  }
}


// The bundled houses' own waypoints, read from their facts files
// (`waypoint(Node, X, Y, Yaw).` lines), so the tests follow the facts.
std::map<std::string, Waypoint> waypoints_of(const std::filesystem::path& facts) {
  std::ifstream in(facts);
  const std::regex line(R"(^waypoint\(\s*'?([^,']+)'?\s*,\s*(-?[0-9.]+)\s*,\s*(-?[0-9.]+)\s*,\s*(-?[0-9.]+)\s*\)\.)");
  std::map<std::string, Waypoint> out;
  std::smatch m;
  for (std::string l; std::getline(in, l);)
    if (std::regex_search(l, m, line)) out[m[1]] = {m[1], std::stod(m[2]), std::stod(m[3]), std::stod(m[4])};
  return out;
}

std::vector<Waypoint> route_of(const std::map<std::string, Waypoint>& w, const std::vector<std::string>& nodes,
                               const std::set<std::string>& through) {
  std::vector<Waypoint> out;
  for (const auto& n : nodes) {
    out.push_back(w.at(n));
    out.back().pass_through = through.count(n) != 0;
  }
  return out;
}

// The thesis house (no map of its own: free floor round its waypoints):
// kitchen -> living_room crosses the corridor, a room; the straight way
// from interior_corridor_one to interior_corridor_two is free, so the
// corridor's centre is no stop. A hazard on that way keeps it.
TEST(PlanHouses, ThesisCorridorIsPassedWhenTheWayIsFree) {
  const auto w = waypoints_of(std::filesystem::path(HESTIA_SOURCE_DIR) / "facts" / "thesis_house.pl");
  ASSERT_EQ(w.size(), 12u);
  cv::Mat v(130, 160, CV_8SC1, cv::Scalar(0));
  MapMetadata meta;
  meta.resolution = 0.1;
  meta.origin = {-5.0, -6.0, 0};
  const OccupancyMap m(v, meta);
  const auto route = route_of(w, {"kitchen", "door_one", "interior_corridor_one", "corridor", "interior_corridor_two",
                                  "door_two", "living_room"},
                              {"corridor"});
  const auto free_way = plan_route(m, route, {});
  ASSERT_EQ(free_way.size(), 5u);
  EXPECT_EQ(free_way[2].from, "interior_corridor_one");
  EXPECT_EQ(free_way[2].to, "interior_corridor_two");
  EXPECT_EQ(free_way[2].passed, std::vector<std::string>{"corridor"});
  EXPECT_EQ(free_way[2].poses.size(), 2u);
  // A box on the corridor between interior_corridor_one and the corridor's centre.
  const std::vector<Hazard> box{{"box", "clutter", Circle{2.6, 0.0, 0.3}}};
  const auto blocked = plan_route(m, route, box);
  ASSERT_EQ(blocked.size(), 6u);
  EXPECT_EQ(blocked[2].to, "corridor");
  for (const auto& s : blocked) EXPECT_TRUE(s.passed.empty()) << s.from << " -> " << s.to;
}

// The AWS small house on its real map: from folding_door_01_001 to
// folding_door_02_001 the route crosses the living room, and the straight
// way between the doors is clear of its furniture: the living room's centre
// is no stop. A hazard halfway along that way keeps it.
TEST(PlanHouses, AwsLivingRoomIsPassedWhenTheWayIsFree) {
  const std::filesystem::path house = std::filesystem::path(HESTIA_SOURCE_DIR) / "examples" / "aws_small_house";
  const OccupancyMap m = load_map_yaml(house / "map.yaml");
  const auto w = waypoints_of(house / "house.pl");
  ASSERT_EQ(w.size(), 8u);
  const auto route = route_of(w, {"folding_door_01_001", "living_room", "folding_door_02_001"}, {"living_room"});
  const auto free_way = plan_route(m, route, {});
  ASSERT_EQ(free_way.size(), 1u);
  EXPECT_EQ(free_way[0].passed, std::vector<std::string>{"living_room"});
  EXPECT_EQ(free_way[0].poses.size(), 2u);
  const std::vector<Hazard> spill{
      {"spill", "liquid", Circle{(route[0].x + route[2].x) / 2, (route[0].y + route[2].y) / 2, 0.3}}};
  const ClearanceGrid g(m, spill, PlanOptions{});
  ASSERT_FALSE(g.segment_free({route[0].x, route[0].y}, {route[2].x, route[2].y}));
  const auto blocked = plan_route(g, route, {});
  ASSERT_EQ(blocked.size(), 2u);
  EXPECT_EQ(blocked[0].to, "living_room");
  EXPECT_TRUE(blocked[0].passed.empty());
  for (const auto& s : blocked) expect_collision_free(g, s);
}

}  // namespace
}  // namespace hestia::navigation
