#include "hestia/navigation/planner.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <optional>
#include <opencv2/imgproc.hpp>
#include <sstream>

namespace hestia::navigation {

namespace ob = ompl::base;
namespace og = ompl::geometric;

BlockedWaypointError::BlockedWaypointError(std::string node, std::string reason)
    : PlanningError([&] {
        std::string why = reason == "outside_map" ? "is outside the map"
                          : reason == "obstacle"  ? "is on an obstacle"
                          : reason == "unknown"   ? "is on an unknown cell of the map"
                          : reason.rfind("hazard:", 0) == 0
                              ? "is inside hazard " + reason.substr(7) + " (or within the robot radius of it)"
                              : "is within the robot radius of an obstacle";
        return "waypoint of " + node + " " + why + "; move the waypoint onto free floor";
      }()),
      node_(std::move(node)),
      reason_(std::move(reason)) {}

NoPathError::NoPathError(std::string from, std::string to, const std::string& why)
    : PlanningError("no path from " + from + " to " + to + ": " + why), from_(std::move(from)), to_(std::move(to)) {}

namespace {

cv::Point fixed_point(cv::Point2d p, int shift) {
  const double f = static_cast<double>(1 << shift);
  // Pixel centres are at integer coordinates in OpenCV drawing.
  return {static_cast<int>(std::lround((p.x - 0.5) * f)), static_cast<int>(std::lround((p.y - 0.5) * f))};
}

void check_options(const PlanOptions& o) {
  if (!(o.robot_radius >= 0) || !std::isfinite(o.robot_radius))
    throw std::invalid_argument("robot radius must be a finite number >= 0 (metres)");
  if (!(o.time_budget_s > 0) || !std::isfinite(o.time_budget_s))
    throw std::invalid_argument("time budget must be > 0 seconds");
}

double hazard_distance(const Hazard& h, double x, double y) {
  if (const auto* c = std::get_if<Circle>(&h.shape)) return std::hypot(x - c->x, y - c->y) - c->radius;
  const auto& pts = std::get<Polygon>(h.shape).points;
  std::vector<cv::Point2f> poly;
  for (const auto& p : pts) poly.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
  if (poly.size() < 3) return std::numeric_limits<double>::infinity();
  return -cv::pointPolygonTest(poly, cv::Point2f(static_cast<float>(x), static_cast<float>(y)), true);
}

}  // namespace

ClearanceGrid::ClearanceGrid(const OccupancyMap& map, const std::vector<Hazard>& hazards, const PlanOptions& options)
    : map_(&map), hazards_(hazards), radius_(options.robot_radius) {
  check_options(options);
  const cv::Mat& v = map.values();
  hazard_ = cv::Mat::zeros(v.size(), CV_8UC1);
  const double res = map.resolution();
  constexpr int kShift = 8;
  for (const auto& h : hazards) {
    if (const auto* c = std::get_if<Circle>(&h.shape)) {
      const int r = static_cast<int>(std::lround(c->radius / res * (1 << kShift)));
      cv::circle(hazard_, fixed_point(map.world_to_image(c->x, c->y), kShift), r, cv::Scalar(255), cv::FILLED,
                 cv::LINE_8, kShift);
    } else {
      std::vector<cv::Point> pts;
      for (const auto& p : std::get<Polygon>(h.shape).points)
        pts.push_back(fixed_point(map.world_to_image(p.x, p.y), kShift));
      if (pts.size() >= 3) {
        const cv::Point* data = pts.data();
        const int n = static_cast<int>(pts.size());
        cv::fillPoly(hazard_, &data, &n, 1, cv::Scalar(255), cv::LINE_8, kShift);
      }
    }
  }
  // raw_blocked_: 255 on obstacles (occupied, unknown unless allowed, hazards).
  raw_blocked_ = cv::Mat::zeros(v.size(), CV_8UC1);
  for (int r = 0; r < v.rows; ++r) {
    const auto* src = v.ptr<std::int8_t>(r);
    const auto* hz = hazard_.ptr<std::uint8_t>(r);
    auto* dst = raw_blocked_.ptr<std::uint8_t>(r);
    for (int c = 0; c < v.cols; ++c) {
      const bool blocked = src[c] == 100 || (src[c] != 0 && !options.unknown_is_free) || hz[c] != 0;
      dst[c] = blocked ? 255 : 0;
    }
  }
  // Distance (cells, centre to centre) from every cell to the nearest
  // blocked cell, with the outside of the map counted as blocked.
  cv::Mat passable;
  cv::bitwise_not(raw_blocked_, passable);
  cv::Mat padded;
  cv::copyMakeBorder(passable, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat dist;
  cv::distanceTransform(padded, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  dist = dist(cv::Rect(1, 1, v.cols, v.rows));
  const double limit = options.robot_radius / res;
  free_ = cv::Mat::zeros(v.size(), CV_8UC1);
  for (int r = 0; r < v.rows; ++r) {
    const auto* d = dist.ptr<float>(r);
    auto* dst = free_.ptr<std::uint8_t>(r);
    for (int c = 0; c < v.cols; ++c) dst[c] = (d[c] > limit + 1e-9) ? 255 : 0;
  }
  cv::connectedComponents(free_, labels_, 8, CV_32S);
}

bool ClearanceGrid::segment_free(Point2 a, Point2 b) const {
  const cv::Point2d p0 = map_->world_to_image(a.x, a.y), p1 = map_->world_to_image(b.x, b.y);
  int cx = static_cast<int>(std::floor(p0.x)), cy = static_cast<int>(std::floor(p0.y));
  const int ex = static_cast<int>(std::floor(p1.x)), ey = static_cast<int>(std::floor(p1.y));
  auto ok = [&](int x, int y) { return free(CellIndex{y, x}); };
  if (!ok(cx, cy) || !ok(ex, ey)) return false;
  const double dx = p1.x - p0.x, dy = p1.y - p0.y;
  const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
  constexpr double inf = std::numeric_limits<double>::infinity();
  double tmx = dx != 0 ? (sx > 0 ? (cx + 1 - p0.x) : (p0.x - cx)) / std::abs(dx) : inf;
  double tmy = dy != 0 ? (sy > 0 ? (cy + 1 - p0.y) : (p0.y - cy)) / std::abs(dy) : inf;
  const double tdx = dx != 0 ? 1 / std::abs(dx) : inf, tdy = dy != 0 ? 1 / std::abs(dy) : inf;
  int n = std::abs(ex - cx) + std::abs(ey - cy);
  while (n > 0) {
    if (std::abs(tmx - tmy) < 1e-12) {
      // Through a corner: the two side cells count too (conservative).
      if (!ok(cx + sx, cy) || !ok(cx, cy + sy)) return false;
      cx += sx;
      cy += sy;
      tmx += tdx;
      tmy += tdy;
      n -= 2;
    } else if (tmx < tmy) {
      cx += sx;
      tmx += tdx;
      --n;
    } else {
      cy += sy;
      tmy += tdy;
      --n;
    }
    if (!ok(cx, cy)) return false;
  }
  return true;
}

std::string ClearanceGrid::blocked_reason(double x, double y) const {
  const CellIndex c = map_->world_to_cell(x, y);
  if (!map_->contains(c)) return "outside_map";
  if (free(c)) return "";
  for (const auto& h : hazards_)
    if (hazard_distance(h, x, y) <= 0) return "hazard:" + h.id;
  if (map_->state(c) == CellState::Occupied) return "obstacle";
  if (raw_blocked_.at<std::uint8_t>(c.row, c.col) != 0) return map_->state(c) == CellState::Unknown ? "unknown" : "obstacle";
  // Within the robot radius of something: a hazard when one is that close.
  for (const auto& h : hazards_)
    if (hazard_distance(h, x, y) <= radius_ + map_->resolution()) return "hazard:" + h.id;
  return "too_close";
}

bool ClearanceGrid::connected(CellIndex a, CellIndex b) const {
  if (!free(a) || !free(b)) return false;
  return labels_.at<int>(a.row, a.col) == labels_.at<int>(b.row, b.col);
}

namespace {

class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, unsigned seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

class GridMotionValidator : public ob::MotionValidator {
 public:
  GridMotionValidator(const ob::SpaceInformationPtr& si, const ClearanceGrid& grid)
      : ob::MotionValidator(si), grid_(grid) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = grid_.segment_free(point(s1), point(s2));
    (ok ? valid_ : invalid_)++;
    return ok;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(s1, s2)) return true;
    const Point2 a = point(s1), b = point(s2);
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    const double step = grid_.map().resolution() / 4;
    double t = 0;
    const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
    for (int i = 1; i <= n; ++i) {
      const double u = static_cast<double>(i) / n;
      if (!grid_.segment_free(a, {a.x + u * (b.x - a.x), a.y + u * (b.y - a.y)})) break;
      t = u;
    }
    if (last_valid.first) si_->getStateSpace()->interpolate(s1, s2, t, last_valid.first);
    last_valid.second = t;
    return false;
  }

 private:
  static Point2 point(const ob::State* s) {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    return {v->values[0], v->values[1]};
  }
  const ClearanceGrid& grid_;
};

double polyline_length(const std::vector<Pose2>& p) {
  double len = 0;
  for (std::size_t i = 1; i < p.size(); ++i) len += std::hypot(p[i].x - p[i - 1].x, p[i].y - p[i - 1].y);
  return len;
}

std::vector<Point2> shortcut(const ClearanceGrid& grid, const std::vector<Point2>& pts) {
  std::vector<Point2> out{pts.front()};
  std::size_t i = 0;
  while (i + 1 < pts.size()) {
    std::size_t j = pts.size() - 1;
    while (j > i + 1 && !grid.segment_free(pts[i], pts[j])) --j;
    out.push_back(pts[j]);
    i = j;
  }
  return out;
}

// Points every `step` metres along the polyline (its vertices included).
std::vector<Point2> densify(const std::vector<Point2>& pts, double step) {
  std::vector<Point2> out{pts.front()};
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const Point2 a = pts[i - 1], b = pts[i];
    const int n = std::max(1, static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y) / step)));
    for (int k = 1; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      out.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
    }
  }
  return out;
}

double length_of(const std::vector<Point2>& p) {
  double len = 0;
  for (std::size_t i = 1; i < p.size(); ++i) len += std::hypot(p[i].x - p[i - 1].x, p[i].y - p[i - 1].y);
  return len;
}

// Greedy shortcutting over a densified path, repeated until it stops
// getting shorter: deterministic, and every piece kept is checked exactly.
// Densified points lie on pieces already checked, so each pass keeps the
// path valid.
std::vector<Point2> simplify(const ClearanceGrid& grid, std::vector<Point2> pts) {
  const double step = 2 * grid.map().resolution();
  double len = length_of(pts);
  pts = shortcut(grid, pts);
  for (int pass = 0; pass < 6; ++pass) {
    std::vector<Point2> next = shortcut(grid, densify(pts, step));
    const double next_len = length_of(next);
    if (next_len > len - 1e-3) {
      if (next_len < len) pts = std::move(next);
      break;
    }
    pts = std::move(next);
    len = next_len;
  }
  return pts;
}

// Every pose faces the next pose of the route; the route's last keeps its
// waypoint's yaw, and so does a pose with its next one at the same place.
void face_next(std::vector<Segment>& segments) {
  // The route's poses in order, each once: a segment's first pose is the
  // previous segment's last.
  std::vector<Pose2*> route;
  for (auto& s : segments)
    for (std::size_t k = route.empty() ? 0 : 1; k < s.poses.size(); ++k) route.push_back(&s.poses[k]);
  for (std::size_t k = 0; k + 1 < route.size(); ++k) {
    const double dx = route[k + 1]->x - route[k]->x, dy = route[k + 1]->y - route[k]->y;
    if (dx != 0 || dy != 0) route[k]->yaw = std::atan2(dy, dx);
  }
  for (std::size_t i = 1; i < segments.size(); ++i)
    segments[i].poses.front().yaw = segments[i - 1].poses.back().yaw;
}

std::vector<Point2> plan_segment(const ClearanceGrid& grid, const Waypoint& a, const Waypoint& b,
                                 const PlanOptions& options, unsigned seed) {
  const Point2 pa{a.x, a.y}, pb{b.x, b.y};
  if (options.try_straight && grid.segment_free(pa, pb)) return {pa, pb};
  const OccupancyMap& map = grid.map();
  if (!grid.connected(map.world_to_cell(a.x, a.y), map.world_to_cell(b.x, b.y)))
    throw NoPathError(a.node, b.node, "no free way joins them on the map for a robot of this radius");

  double min_x = 0, min_y = 0, max_x = 0, max_y = 0;
  map.world_bounds(min_x, min_y, max_x, max_y);
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };

  // One RRTConnect run, simplified; nullopt when it found nothing in time.
  auto attempt = [&](unsigned attempt_seed, double budget) -> std::optional<std::vector<Point2>> {
    auto space = std::make_shared<ob::RealVectorStateSpace>(2);
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0, min_x);
    bounds.setHigh(0, max_x);
    bounds.setLow(1, min_y);
    bounds.setHigh(1, max_y);
    space->setBounds(bounds);
    if (attempt_seed != 0)
      space->setStateSamplerAllocator(
          [attempt_seed](const ob::StateSpace* sp) { return std::make_shared<SeededSampler>(sp, attempt_seed); });
    og::SimpleSetup ss(space);
    ss.setStateValidityChecker([&grid](const ob::State* st) {
      const auto* v = st->as<ob::RealVectorStateSpace::StateType>();
      return grid.free(v->values[0], v->values[1]);
    });
    const ob::SpaceInformationPtr& si = ss.getSpaceInformation();
    si->setMotionValidator(std::make_shared<GridMotionValidator>(si, grid));
    ob::ScopedState<ob::RealVectorStateSpace> start(space), goal(space);
    start[0] = a.x;
    start[1] = a.y;
    goal[0] = b.x;
    goal[1] = b.y;
    ss.setStartAndGoalStates(start, goal);
    ss.setPlanner(std::make_shared<og::RRTConnect>(si));
    ss.setup();
    if (ss.solve(budget) != ob::PlannerStatus::EXACT_SOLUTION) return std::nullopt;
    const og::PathGeometric& path = ss.getSolutionPath();
    std::vector<Point2> pts;
    for (std::size_t i = 0; i < path.getStateCount(); ++i) {
      const auto* v = path.getState(i)->as<ob::RealVectorStateSpace::StateType>();
      pts.push_back({v->values[0], v->values[1]});
    }
    pts.front() = pa;
    pts.back() = pb;
    return options.simplify ? simplify(grid, std::move(pts)) : pts;
  };

  // RRTConnect picks a way round each obstacle at random: keep the
  // shortest of several runs.
  std::optional<std::vector<Point2>> best;
  const int attempts = std::max(1, options.attempts);
  for (int k = 0; k < attempts; ++k) {
    const double left = options.time_budget_s - elapsed();
    if (left <= 0) break;
    const unsigned attempt_seed = seed == 0 ? 0u : seed * 7919u + static_cast<unsigned>(k) + 1u;
    auto pts = attempt(attempt_seed, left);
    if (pts && (!best || length_of(*pts) < length_of(*best))) best = std::move(pts);
  }
  if (!best) {
    std::ostringstream why;
    why << "the planner found none within " << options.time_budget_s << " s";
    throw NoPathError(a.node, b.node, why.str());
  }
  return *best;
}

}  // namespace

std::vector<Segment> plan_route(const ClearanceGrid& grid, const std::vector<Waypoint>& waypoints,
                                const PlanOptions& options) {
  check_options(options);
  static std::once_flag quiet;
  std::call_once(quiet, [] { ompl::msg::setLogLevel(ompl::msg::LOG_NONE); });
  for (const auto& w : waypoints) {
    if (!std::isfinite(w.x) || !std::isfinite(w.y) || !std::isfinite(w.yaw))
      throw BlockedWaypointError(w.node, "outside_map");
    const std::string why = grid.blocked_reason(w.x, w.y);
    if (!why.empty()) throw BlockedWaypointError(w.node, why);
  }
  // Pass-through waypoints the straight way goes past are left out.
  std::vector<Waypoint> kept;
  std::vector<std::vector<std::string>> passed(1);  // passed[k]: left out before kept[k]
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const Waypoint& w = waypoints[i];
    if (!kept.empty() && w.pass_through && i + 1 < waypoints.size() &&
        grid.segment_free({kept.back().x, kept.back().y}, {waypoints[i + 1].x, waypoints[i + 1].y})) {
      passed.back().push_back(w.node);
      continue;
    }
    kept.push_back(w);
    passed.emplace_back();
  }
  std::vector<Segment> segments;
  for (std::size_t i = 0; i + 1 < kept.size(); ++i) {
    const Waypoint& a = kept[i];
    const Waypoint& b = kept[i + 1];
    const auto t0 = std::chrono::steady_clock::now();
    const unsigned seed = options.seed == 0 ? 0u : options.seed + static_cast<unsigned>(i);
    const std::vector<Point2> pts = plan_segment(grid, a, b, options, seed);
    Segment s;
    s.from = a.node;
    s.to = b.node;
    s.passed = std::move(passed[i + 1]);
    for (const Point2& p : pts) s.poses.push_back({p.x, p.y, 0});
    s.poses.front().yaw = a.yaw;
    s.poses.back().yaw = b.yaw;
    s.length_m = polyline_length(s.poses);
    s.planning_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    segments.push_back(std::move(s));
  }
  face_next(segments);
  return segments;
}

std::vector<Segment> plan_route(const OccupancyMap& map, const std::vector<Waypoint>& waypoints,
                                const std::vector<Hazard>& hazards, const PlanOptions& options) {
  const ClearanceGrid grid(map, hazards, options);
  return plan_route(grid, waypoints, options);
}

}  // namespace hestia::navigation
