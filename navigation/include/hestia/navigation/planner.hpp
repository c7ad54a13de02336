// Metric paths between consecutive waypoints over an occupancy map, with
// hazard keep-outs, planned with OMPL.
//
// Contract
// - Units and frames: metres, radians, seconds (times reported in ms), map
//   frame of ROS REP-103, as map.hpp.
// - The robot is a disc of radius `robot_radius`. A cell is blocked when its
//   centre is within robot_radius of the centre of an obstacle cell:
//   occupied cells, unknown cells (unless `unknown_is_free`) and the cells
//   of hazard shapes (circles and polygons in map metres, rasterised into
//   the same grid). Points outside the map are blocked.
// - A path is valid when every point of every straight piece lies on an
//   unblocked cell: pieces are checked cell by cell (exact grid traversal),
//   not sampled.
// - plan_route() plans each pair of consecutive waypoints: a straight line
//   when it is valid, else `attempts` runs of OMPL RRTConnect in R^2, each
//   shortened by repeated greedy shortcutting, keeping the shortest; all
//   within `time_budget_s` for the segment (runs that would exceed it are
//   skipped). The first and last pose of a segment are the waypoints
//   themselves.
// - Headings, the rule of `hestia waypoints` (kb/prolog/waypoints.pl): every
//   pose faces the next pose of the route (across segments: a segment's
//   last pose faces the next segment's second), except the route's last
//   pose, which keeps its waypoint's yaw; a pose whose next pose is at the
//   same place keeps its waypoint's yaw (or the heading before it).
// - Pass-through waypoints (Waypoint::pass_through, e.g. a room the route
//   only crosses): when the straight piece from the previous waypoint kept
//   to the next waypoint is free, the waypoint is left out, so the path
//   does not detour to it; it is named in the segment's `passed`. The
//   first and last waypoints are always kept.
// - Determinism: with `seed` != 0 the samplers of segment i are seeded from
//   seed + i, so the same inputs give the same paths whatever else ran in
//   the process before (OMPL's global seed is not touched), as long as all
//   attempts fit in the time budget.
// - Outcomes: a waypoint on a blocked cell throws BlockedWaypointError
//   (naming the node and why); a segment without a path within the budget
//   (or whose ends are not connected at all) throws NoPathError (naming
//   from and to). Bad options throw std::invalid_argument. All derive from
//   PlanningError.
// - Thread safety: plan_route() may run on several threads at once (each
//   call has its own OMPL setup; a ClearanceGrid is read-only). The first
//   call sets OMPL's process-wide log level to LOG_NONE, once: OMPL's
//   console messages would mix with the CLI's output.
#pragma once

#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "hestia/navigation/map.hpp"

namespace hestia::navigation {

struct Waypoint {
  std::string node;
  double x = 0, y = 0, yaw = 0;
  // May be left out when the way straight past it is free (see above).
  bool pass_through = false;
};

struct Circle {
  double x = 0, y = 0, radius = 0;
};
struct Polygon {
  std::vector<Point2> points;  // at least three
};
struct Hazard {
  std::string id;
  std::string kind;
  std::variant<Circle, Polygon> shape;
};

struct PlanOptions {
  double robot_radius = 0.25;  // metres, >= 0
  bool unknown_is_free = false;
  double time_budget_s = 1.0;  // per segment, > 0
  unsigned seed = 1;           // 0: OMPL's own seeding (not repeatable)
  // RRTConnect runs per segment; the shortest is kept. 1 meets the issue's
  // targets (docs/benchmarks.md: median 1.07x the grid optimum at 1.5x raw
  // RRTConnect's time); 8 trims the worst detours (p90 1.09x, max 1.6x)
  // at ~10x the time.
  int attempts = 1;
  // For measuring against the raw planner (bench/nav_bench): false skips
  // the straight-line try / the shortcutting of each run.
  bool try_straight = true;
  bool simplify = true;
};

struct Segment {
  std::string from, to;
  std::vector<Pose2> poses;  // first = from's waypoint, last = to's waypoint
  std::vector<std::string> passed;  // pass-through waypoints left out between them, in order
  double length_m = 0;
  double planning_ms = 0;
};

class PlanningError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class BlockedWaypointError : public PlanningError {
 public:
  BlockedWaypointError(std::string node, std::string reason);
  const std::string& node() const { return node_; }
  // outside_map | obstacle | unknown | hazard:<id> | too_close
  const std::string& reason() const { return reason_; }

 private:
  std::string node_, reason_;
};

class NoPathError : public PlanningError {
 public:
  NoPathError(std::string from, std::string to, const std::string& why);
  const std::string& from() const { return from_; }
  const std::string& to() const { return to_; }

 private:
  std::string from_, to_;
};

// The grid the robot's centre must stay on. Immutable once built; keeps a
// pointer to `map`, which must outlive it.
class ClearanceGrid {
 public:
  ClearanceGrid(const OccupancyMap& map, const std::vector<Hazard>& hazards, const PlanOptions& options);

  const OccupancyMap& map() const { return *map_; }
  // CV_8UC1, 255 where the robot's centre may be, 0 where it may not.
  const cv::Mat& free_mask() const { return free_; }
  // CV_8UC1, 255 on the cells of hazard shapes (not inflated).
  const cv::Mat& hazard_mask() const { return hazard_; }

  bool free(CellIndex c) const { return map_->contains(c) && free_.at<std::uint8_t>(c.row, c.col) != 0; }
  bool free(double x, double y) const { return free(map_->world_to_cell(x, y)); }
  // Every cell the straight piece a-b passes through is free.
  bool segment_free(Point2 a, Point2 b) const;
  // Why the point is blocked (see BlockedWaypointError::reason), "" if free.
  std::string blocked_reason(double x, double y) const;
  // Same 8-connected component of free cells (a necessary condition for a path).
  bool connected(CellIndex a, CellIndex b) const;

 private:
  const OccupancyMap* map_;
  std::vector<Hazard> hazards_;
  double radius_ = 0;
  cv::Mat free_, hazard_, raw_blocked_, labels_;
};

std::vector<Segment> plan_route(const OccupancyMap& map, const std::vector<Waypoint>& waypoints,
                                const std::vector<Hazard>& hazards, const PlanOptions& options = {});

// As plan_route(), over a grid already built (for many routes on one map).
std::vector<Segment> plan_route(const ClearanceGrid& grid, const std::vector<Waypoint>& waypoints,
                                const PlanOptions& options = {});

}  // namespace hestia::navigation
