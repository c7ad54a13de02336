#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <opencv2/imgproc.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "hestia/navigation/map.hpp"
#include "hestia/navigation/planner.hpp"
#include "hestia/navigation/rooms.hpp"
#include "test_util.hpp"

namespace hestia::navigation {
namespace {

constexpr double kRes = 0.05;

// A house of `w` x `h` metres at 0.05 m, origin (0, 0), unknown outside a
// 0.1 m wall; walls and gaps are added in metres.
struct House {
  cv::Mat v;
  House(double w, double h) : v(static_cast<int>(std::lround(h / kRes)), static_cast<int>(std::lround(w / kRes)), CV_8SC1, cv::Scalar(0)) {
    cv::rectangle(v, cv::Rect(0, 0, v.cols, v.rows), cv::Scalar(100), 2);
  }
  int row(double y) const { return v.rows - static_cast<int>(std::lround(y / kRes)); }
  int col(double x) const { return static_cast<int>(std::lround(x / kRes)); }
  // An occupied box [x0, x1] x [y0, y1].
  void wall(double x0, double y0, double x1, double y1, std::int8_t value = 100) {
    cv::rectangle(v, cv::Point(col(x0), row(y1)), cv::Point(col(x1) - 1, row(y0) - 1), cv::Scalar(value), cv::FILLED);
  }
  // A free box (a doorway through a wall).
  void gap(double x0, double y0, double x1, double y1) { wall(x0, y0, x1, y1, 0); }
  OccupancyMap map() const {
    MapMetadata meta;
    meta.resolution = kRes;
    return OccupancyMap(v.clone(), meta);
  }
};

bool inside(const std::vector<Point2>& poly, double x, double y) {
  std::vector<cv::Point2f> p;
  for (const auto& q : poly) p.emplace_back(static_cast<float>(q.x), static_cast<float>(q.y));
  return cv::pointPolygonTest(p, cv::Point2f(static_cast<float>(x), static_cast<float>(y)), false) >= 0;
}

int label_at(const RoomSegmentation& s, const OccupancyMap& m, double x, double y) {
  const CellIndex c = m.world_to_cell(x, y);
  return s.labels.at<int>(c.row, c.col);
}

void expect_sound(const RoomSegmentation& s, const OccupancyMap& m) {
  for (const auto& r : s.rooms) {
    EXPECT_EQ(m.state(m.world_to_cell(r.waypoint.x, r.waypoint.y)), CellState::Free) << r.name;
    EXPECT_EQ(label_at(s, m, r.waypoint.x, r.waypoint.y), r.label) << r.name;
    EXPECT_GE(r.region.size(), 3u) << r.name;
    EXPECT_TRUE(inside(r.region, r.waypoint.x, r.waypoint.y)) << r.name;
  }
  for (const auto& d : s.doors) EXPECT_EQ(m.state(m.world_to_cell(d.pose.x, d.pose.y)), CellState::Free) << d.name;
}

TEST(Rooms, TwoRoomsThroughOneDoorway) {
  House h(10, 5);
  h.wall(4.95, 0, 5.05, 5);
  h.gap(4.95, 2.1, 5.05, 2.9);  // 0.8 m doorway at y = 2.5
  const OccupancyMap m = h.map();
  const RoomSegmentation s = segment_rooms(m);
  ASSERT_EQ(s.rooms.size(), 2u);
  ASSERT_EQ(s.doors.size(), 1u);
  expect_sound(s, m);
  EXPECT_LT(s.rooms[0].waypoint.x, 4.9);  // room_1 is the west room (raster order)
  EXPECT_GT(s.rooms[1].waypoint.x, 5.1);
  for (const auto& r : s.rooms) EXPECT_NEAR(r.area_m2, 4.85 * 4.8, 0.8) << r.name;
  const ProposedDoor& d = s.doors[0];
  EXPECT_EQ(d.name, "door_1");
  EXPECT_EQ(d.a, "room_1");
  EXPECT_EQ(d.b, "room_2");
  EXPECT_NEAR(d.pose.x, 5.0, 0.15);
  EXPECT_NEAR(d.pose.y, 2.5, 0.15);
  EXPECT_NEAR(d.width_m, 0.8, 0.11);
  EXPECT_NEAR(d.pose.yaw, 0.0, 0.2);  // facing east, from room_1 into room_2
  // Every free cell of the house is in one of the two rooms.
  EXPECT_EQ(label_at(s, m, 1, 1), 1);
  EXPECT_EQ(label_at(s, m, 9, 4), 2);
}

TEST(Rooms, TwoDoorwaysBetweenTheSameRoomsAndACorridorOfItsOwn) {
  // West room (0-4), a 1.4 m corridor (4.1-5.5) running north-south, east
  // room (5.6-10) reached from the corridor through two doors.
  House h(10, 6);
  h.wall(3.95, 0, 4.05, 6);
  h.gap(3.95, 3.0, 4.05, 3.9);  // west door, 0.9 m
  h.wall(5.55, 0, 5.65, 6);
  h.gap(5.55, 0.8, 5.65, 1.6);  // east doors, 0.8 m each
  h.gap(5.55, 4.4, 5.65, 5.2);
  const OccupancyMap m = h.map();
  const RoomSegmentation s = segment_rooms(m);
  ASSERT_EQ(s.rooms.size(), 3u);
  expect_sound(s, m);
  const int west = label_at(s, m, 2, 3), corridor = label_at(s, m, 4.8, 3), east = label_at(s, m, 8, 3);
  EXPECT_EQ(std::set<int>({west, corridor, east}).size(), 3u);
  ASSERT_EQ(s.doors.size(), 3u);
  std::map<std::pair<std::string, std::string>, int> pairs;
  for (const auto& d : s.doors) {
    ++pairs[{std::min(d.a, d.b), std::max(d.a, d.b)}];
    EXPECT_GT(d.width_m, 0.7) << d.name;
    EXPECT_LT(d.width_m, 1.05) << d.name;
  }
  const std::string w = "room_" + std::to_string(west), c = "room_" + std::to_string(corridor),
                    e = "room_" + std::to_string(east);
  EXPECT_EQ((pairs[{std::min(w, c), std::max(w, c)}]), 1);
  EXPECT_EQ((pairs[{std::min(c, e), std::max(c, e)}]), 2);
}

TEST(Rooms, AWideOpeningDoesNotSplitARoom) {
  House h(10, 5);
  h.wall(4.95, 0, 5.05, 5);
  h.gap(4.95, 1.0, 5.05, 3.5);  // 2.5 m: an open-plan arch, not a door
  const OccupancyMap m = h.map();
  const RoomSegmentation s = segment_rooms(m);
  EXPECT_EQ(s.rooms.size(), 1u);
  EXPECT_TRUE(s.doors.empty());
  // ... unless the caller says doors can be that wide.
  RoomOptions wide;
  wide.door_width = 3.0;
  EXPECT_EQ(segment_rooms(m, wide).rooms.size(), 2u);
}

TEST(Rooms, FurnitureInsideARoomKeepsTheWaypointOffIt) {
  House h(6, 6);
  h.wall(2.5, 2.5, 3.5, 3.5);  // a table in the middle of the room
  const OccupancyMap m = h.map();
  const RoomSegmentation s = segment_rooms(m);
  ASSERT_EQ(s.rooms.size(), 1u);
  expect_sound(s, m);
  EXPECT_GE(s.rooms[0].clearance_m, 0.8);
}

TEST(Rooms, NoFreeFloorGivesNoRoomsAndBadOptionsThrow) {
  cv::Mat v(40, 40, CV_8SC1, cv::Scalar(-1));
  MapMetadata meta;
  meta.resolution = kRes;
  const OccupancyMap m(v, meta);
  const RoomSegmentation s = segment_rooms(m);
  EXPECT_TRUE(s.rooms.empty());
  EXPECT_TRUE(s.doors.empty());
  RoomOptions bad;
  bad.door_width = 0;
  EXPECT_THROW(segment_rooms(m, bad), std::invalid_argument);
  bad.door_width = NAN;
  EXPECT_THROW(segment_rooms(m, bad), std::invalid_argument);
}

TEST(Rooms, DraftFactsDescribeTheRoomsDoorsAndConnections) {
  House h(10, 5);
  h.wall(4.95, 0, 5.05, 5);
  h.gap(4.95, 2.1, 5.05, 2.9);
  const RoomSegmentation s = segment_rooms(h.map());
  const std::string f = draft_facts(s, {"maps/house.yaml", "house.yaml"});
  for (const char* expected :
       {"map('maps/house.yaml').", "room(room_1).", "room(room_2).", "door(door_1).", "door_width(door_1, 0.",
        "connection(room_1, door_1, east, ", "connection(door_1, room_2, east, ", "waypoint(room_1, ",
        "waypoint(door_1, ", "region(room_1, [point("})
    EXPECT_NE(f.find(expected), std::string::npos) << expected << "\n" << f;
  // Costs are the straight-line distances in centimetres.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(f, m, std::regex(R"(connection\(room_1, door_1, east, (\d+)\))")));
  const double expect_cm = std::hypot(s.doors[0].pose.x - s.rooms[0].waypoint.x, s.doors[0].pose.y - s.rooms[0].waypoint.y) * 100;
  EXPECT_NEAR(std::stod(m[1]), expect_cm, 1.0);
  EXPECT_EQ(direction_of({0, 0}, {1, 0.5}), "east");
  EXPECT_EQ(direction_of({0, 0}, {-1, 0.5}), "west");
  EXPECT_EQ(direction_of({0, 0}, {0.2, 1}), "north");
  EXPECT_EQ(direction_of({0, 0}, {0.2, -1}), "south");
}

// The real rooms of the AWS small house (its house.pl waypoints) against
// the segments: each real room in one segment of its own. Its folding
// doors leave openings up to 2.8 m wide (docs/navigation.md).
TEST(Rooms, AwsSmallHouseSegmentsMatchItsRealRooms) {
  const std::filesystem::path dir = std::filesystem::path(HESTIA_SOURCE_DIR) / "examples" / "aws_small_house";
  const OccupancyMap m = load_map_yaml(dir / "map.yaml");
  RoomOptions o;
  o.door_width = 2.8;
  const RoomSegmentation s = segment_rooms(m, o);
  expect_sound(s, m);
  std::ifstream in(dir / "house.pl");
  std::stringstream text;
  text << in.rdbuf();
  const std::string t = text.str();
  std::map<std::string, Point2> wp;
  const std::regex re(R"(waypoint\((\w+),\s*(-?[\d.]+),\s*(-?[\d.]+),)");
  for (auto it = std::sregex_iterator(t.begin(), t.end(), re); it != std::sregex_iterator(); ++it)
    wp[(*it)[1]] = {std::stod((*it)[2]), std::stod((*it)[3])};
  ASSERT_TRUE(wp.count("bedroom") && wp.count("living_room") && wp.count("kitchen") && wp.count("living_room_south"));
  const int bed = label_at(s, m, wp["bedroom"].x, wp["bedroom"].y);
  const int living = label_at(s, m, wp["living_room"].x, wp["living_room"].y);
  const int kitchen = label_at(s, m, wp["kitchen"].x, wp["kitchen"].y);
  EXPECT_GT(bed, 0);
  EXPECT_GT(living, 0);
  EXPECT_GT(kitchen, 0);
  EXPECT_EQ(std::set<int>({bed, living, kitchen}).size(), 3u) << "bedroom, living room and kitchen in distinct segments";
  // The living room's two waypoints fall in the same segment.
  EXPECT_EQ(label_at(s, m, wp["living_room_south"].x, wp["living_room_south"].y), living);
  // At least three of the four real doorways have a proposed door within 1 m.
  int near = 0;
  for (const char* door : {"folding_door_01_001", "folding_door_01_002", "folding_door_02_001", "folding_door_02_002"}) {
    ASSERT_TRUE(wp.count(door)) << door;
    double best = INFINITY;
    for (const auto& d : s.doors) best = std::min(best, std::hypot(d.pose.x - wp[door].x, d.pose.y - wp[door].y));
    near += best < 1.0;
  }
  EXPECT_GE(near, 3);
  // With the default door width (1.6 m) the open-plan house is one room.
  EXPECT_EQ(segment_rooms(m).rooms.size(), 1u);
}

}  // namespace
}  // namespace hestia::navigation
