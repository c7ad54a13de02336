// Where the robot is, in the knowledge base's terms: which node to plan
// from, given a metric pose.
//
// Contract
// - Units: metres, map frame. Regions are simple polygons (any winding),
//   as region/2 facts give them; waypoints as waypoint/4 facts.
// - localize() answers, in this order: the node whose waypoint the pose is
//   within `at_tolerance` of (AtWaypoint: the robot stands on it; the
//   nearest if several); else the room whose region contains the pose
//   (InRegion; on a border shared by two rooms, the room whose name sorts
//   first); else the nearest waypoint (Nearest). Ties go to the name that
//   sorts first, so the answer does not depend on the order of the facts.
// - With no region containing the pose and no waypoints at all, node is
//   empty and how is None.
// - Pure functions; nothing throws except std::bad_alloc.
#pragma once

#include <string>
#include <vector>

#include "hestia/controller/sim_base.hpp"

namespace hestia::controller {

struct Point2 {
  double x = 0, y = 0;
};

struct Region {
  std::string room;
  std::vector<Point2> polygon;
};

struct NodePoint {
  std::string node;
  Point2 at;
};

struct Location {
  enum class How { AtWaypoint, InRegion, Nearest, None };
  std::string node;
  How how = How::None;
  double distance = 0;  // metres to the node's waypoint (0 for InRegion)
};

// True if p is inside or on the border of the polygon.
bool contains(const std::vector<Point2>& polygon, Point2 p);

Location localize(const Pose& pose, const std::vector<Region>& regions, const std::vector<NodePoint>& waypoints,
                  double at_tolerance = 0.05);

// "door_one (at its waypoint)", "corridor (inside its region)",
// "kitchen (the nearest waypoint, 1.20 m away)"
std::string describe(const Location& l);

}  // namespace hestia::controller
