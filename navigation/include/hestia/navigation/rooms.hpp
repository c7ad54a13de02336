// Rooms and doorways proposed from an occupancy map, and the draft facts
// file that describes them (hestia map rooms).
//
// Method (morphological segmentation with a watershed, after the IPA room
// segmentation work, Bormann et al., ICRA 2016, where the floor is eroded
// step by step until rooms come apart):
//   0. Small obstacles (8-connected blobs that fit in a small_obstacle
//      square and touch no unknown cell): furniture legs, whose gaps would look
//      like doorways, count as floor for steps 1-4 (not for waypoints).
//   1. D = Euclidean distance of every floor cell to the nearest non-floor
//      cell (cv::distanceTransform; unknown counts as a wall). Eroding the
//      floor by r leaves the cells with D > r.
//   2. Seeds: every erosion depth at once, through the merge tree of those
//      sets (union-find over the cells by decreasing D). Where two parts
//      of the floor join at a saddle of clearance t, both are rooms when
//      the passage is a doorway (2 t <= door_width), each part's peak
//      clearance is at least min_persistence above t (a table in a room
//      makes shallow saddles that do not count) and each has at least
//      min_core_area of floor above t. A seed is the peak cell of a room.
//   3. Watershed: the seeds grow back over the floor in order of
//      decreasing D (priority flood, 4-connected), so two rooms meet where
//      D is smallest between them: at the narrowest place, the doorway.
//      We flood by hand because cv::watershed floods walls too and marks
//      every wall contact as a boundary.
//   4. Doorways: each 8-connected piece of the boundary between two rooms,
//      at least min_door_width long. Its pose is the boundary cell with the
//      most clearance, facing from the first room into the second; its
//      width is the boundary's extent along its main axis.
//   5. Rooms: the region polygon is the outer contour of the room's cells
//      (cv::approxPolyDP to 1.5 cells); the waypoint is, of the cells with at
//      least 80 % of the room's best clearance, the one nearest the room's
//      centroid.
//
// Contract
// - Units and frames: metres, radians, square metres; map frame (REP-103),
//   as map.hpp. Cells are those of the map (labels: row 0 at the top).
// - Deterministic: the same map and options give the same rooms, doors,
//   names and numbers. Rooms are numbered room_1, room_2, ... in the raster
//   order of their cores (top-left first), doors door_1, ... by the pair of
//   rooms they join, then by position.
// - segment_rooms() throws std::invalid_argument for bad options; it never
//   throws for an odd map (no free cells gives no rooms).
// - Thread safety: pure functions.
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "hestia/navigation/map.hpp"

namespace hestia::navigation {

struct RoomOptions {
  double door_width = 1.6;       // metres: the widest passage that still separates two rooms (> 0)
  double min_persistence = 0.2;  // metres: a room's best clearance exceeds its doorway's half width by this
  double min_core_area = 1.0;    // m²: a room's floor with more clearance than its doorway's half width
  double min_door_width = 0.4;   // metres: shorter boundaries between rooms are not doorways
  double min_clearance = 0.3;    // metres: a room's best clearance (narrower strips are no rooms)
  // metres: obstacles that fit in a square of this side (chair and table
  // legs) inside free floor are ignored when cutting rooms; 0 keeps them all.
  double small_obstacle = 0.4;
};

struct ProposedRoom {
  std::string name;             // room_1, room_2, ...
  int label = 0;                // its value in RoomSegmentation::labels
  std::vector<Point2> region;   // polygon around the room's cells, >= 3 points
  Pose2 waypoint;               // a free cell near the centre with good clearance, yaw 0
  double area_m2 = 0;           // free floor of the room
  double clearance_m = 0;       // distance from the waypoint to the nearest non-free cell
};

struct ProposedDoor {
  std::string name;  // door_1, door_2, ...
  std::string a, b;  // the rooms it joins (names); `pose.yaw` faces from a into b
  Pose2 pose;
  double width_m = 0;
};

struct RoomSegmentation {
  std::vector<ProposedRoom> rooms;
  std::vector<ProposedDoor> doors;
  cv::Mat labels;  // CV_32SC1, the map's size: 0 for no room, else the room's label
};

RoomSegmentation segment_rooms(const OccupancyMap& map, const RoomOptions& options = {});

// The heading from a to b as a facts direction: the dominant axis of the
// displacement (east, west, north, south; ties go to east/west).
std::string direction_of(Point2 a, Point2 b);

struct DraftOptions {
  std::string map_path;  // written as map('...'); empty: no map/1 fact
  std::string source;    // the map it came from, for the header comment
};

// A facts file (facts/README.md format) with the rooms, their regions and
// waypoints, the doors with widths and waypoints, and the connections
// room - door - room with direction and cost (straight-line distance in
// centimetres, rounded, at least 1).
std::string draft_facts(const RoomSegmentation& seg, const DraftOptions& options);

}  // namespace hestia::navigation
