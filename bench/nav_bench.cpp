// Navigation benchmarks (docs/benchmarks.md, "Navigation"):
//
// 1. Segment planning on the AWS small house (examples/aws_small_house):
//    every pair of its 8 waypoints, planned by hestia::navigation
//    (straight line, else best of N RRTConnect runs, each shortcut), against
//    raw RRTConnect (one run, no straight-line try, no simplification) over
//    the same ClearanceGrid, in the same run. Lengths are compared with
//    the grid optimum: A* over the free cells of the same inflated grid,
//    16-connected (moves checked cell by cell like the planner's), computed
//    here.
// 2. OctoMap insertion of a synthetic 640 x 480 (and 320 x 240) depth frame
//    of a room, plain insertPointCloud at 0.05 m against Hestia's choices.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <queue>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "hestia/navigation/map.hpp"
#include "hestia/navigation/octomap.hpp"
#include "hestia/navigation/planner.hpp"

namespace hestia::bench {
namespace {

namespace nav = hestia::navigation;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// --- the AWS house -------------------------------------------------------------

struct House {
  nav::OccupancyMap map;
  std::vector<nav::Waypoint> waypoints;
  std::vector<nav::Hazard> hazards;
};

const House& house() {
  static const House h = [] {
    House out;
    const fs::path dir = fs::path(HESTIA_SOURCE_DIR) / "examples" / "aws_small_house";
    out.map = nav::load_map_yaml(dir / "map.yaml");
    std::ifstream in(dir / "house.pl");
    std::stringstream s;
    s << in.rdbuf();
    const std::string t = s.str();
    const std::regex wp(R"(\nwaypoint\((\w+),\s*(-?[\d.]+),\s*(-?[\d.]+),\s*(-?[\d.]+)\))");
    for (auto it = std::sregex_iterator(t.begin(), t.end(), wp); it != std::sregex_iterator(); ++it)
      out.waypoints.push_back({(*it)[1], std::stod((*it)[2]), std::stod((*it)[3]), std::stod((*it)[4])});
    const std::regex hz(R"(\nhazard\((\w+),\s*(\w+),\s*\w+,\s*circle\((-?[\d.]+),\s*(-?[\d.]+),\s*([\d.]+)\)\))");
    for (auto it = std::sregex_iterator(t.begin(), t.end(), hz); it != std::sregex_iterator(); ++it)
      out.hazards.push_back(
          {(*it)[1], (*it)[2], nav::Circle{std::stod((*it)[3]), std::stod((*it)[4]), std::stod((*it)[5])}});
    return out;
  }();
  return h;
}

const nav::ClearanceGrid& grid() {
  static const nav::ClearanceGrid g(house().map, house().hazards, nav::PlanOptions{});
  return g;
}

// A* over the free cells, 16-connected (the 8 neighbours and the 8 knight
// moves), each move allowed when the straight piece between the two cell
// centres is free (ClearanceGrid::segment_free, as the planner checks).
// Returns the length from a to b in metres, the pieces from the points to
// their cells' centres included.
double grid_optimum(const nav::ClearanceGrid& g, nav::Point2 a, nav::Point2 b, int connectivity) {
  const nav::OccupancyMap& m = g.map();
  const nav::CellIndex ca = m.world_to_cell(a.x, a.y), cb = m.world_to_cell(b.x, b.y);
  const int cols = m.cols();
  const double res = m.resolution();
  std::vector<double> cost(static_cast<std::size_t>(m.rows() * cols), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  auto h = [&](int r, int c) { return std::hypot(r - cb.row, c - cb.col) * res; };
  const int start = ca.row * cols + ca.col, goal = cb.row * cols + cb.col;
  cost[static_cast<std::size_t>(start)] = 0;
  q.emplace(h(ca.row, ca.col), start);
  static const int moves[16][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {1, -1}, {-1, 1}, {-1, -1},
                                   {1, 2}, {2, 1}, {-1, 2}, {-2, 1}, {1, -2}, {2, -1}, {-1, -2}, {-2, -1}};
  while (!q.empty()) {
    const auto [f, i] = q.top();
    q.pop();
    const int r = i / cols, c = i % cols;
    const double here = cost[static_cast<std::size_t>(i)];
    if (f > here + h(r, c) + 1e-9) continue;
    if (i == goal) break;
    for (int k = 0; k < connectivity; ++k) {
      const int rr = r + moves[k][0], cc = c + moves[k][1];
      if (!g.free(nav::CellIndex{rr, cc})) continue;
      const nav::Point2 p0 = m.cell_center({r, c}), p1 = m.cell_center({rr, cc});
      if (k >= 4 && !g.segment_free(p0, p1)) continue;
      const double nc = here + std::hypot(p1.x - p0.x, p1.y - p0.y);
      auto& slot = cost[static_cast<std::size_t>(rr * cols + cc)];
      if (nc < slot - 1e-12) {
        slot = nc;
        q.emplace(nc + h(rr, cc), rr * cols + cc);
      }
    }
  }
  const nav::Point2 pa = m.cell_center(ca), pb = m.cell_center(cb);
  return cost[static_cast<std::size_t>(goal)] + std::hypot(a.x - pa.x, a.y - pa.y) + std::hypot(b.x - pb.x, b.y - pb.y);
}

struct Pair {
  nav::Waypoint a, b;
  bool straight = false;
  double optimum16 = 0, optimum8 = 0;
};

// Every pair of waypoints that the grid joins.
const std::vector<Pair>& pairs() {
  static const std::vector<Pair> ps = [] {
    std::vector<Pair> out;
    const auto& w = house().waypoints;
    const auto& g = grid();
    for (std::size_t i = 0; i < w.size(); ++i)
      for (std::size_t j = i + 1; j < w.size(); ++j) {
        const nav::Point2 a{w[i].x, w[i].y}, b{w[j].x, w[j].y};
        if (!g.connected(house().map.world_to_cell(a.x, a.y), house().map.world_to_cell(b.x, b.y))) continue;
        out.push_back({w[i], w[j], g.segment_free(a, b), grid_optimum(g, a, b, 16), grid_optimum(g, a, b, 8)});
      }
    return out;
  }();
  return ps;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

// Plans every pair once per iteration (seeds change with the iteration) and
// reports per-segment medians as counters.
void run_planning(benchmark::State& state, nav::PlanOptions opt, bool planned_only) {
  const auto& ps = pairs();
  const auto& g = grid();
  std::vector<double> ms, ratio, ratio8;
  unsigned iteration = 0;
  for (auto _ : state) {
    ++iteration;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (planned_only && ps[i].straight) continue;
      opt.seed = 1 + iteration * 1000 + static_cast<unsigned>(i);
      const auto t0 = Clock::now();
      const auto segs = nav::plan_route(g, {ps[i].a, ps[i].b}, opt);
      ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      benchmark::DoNotOptimize(segs.data());
      ratio.push_back(segs[0].length_m / ps[i].optimum16);
      ratio8.push_back(segs[0].length_m / ps[i].optimum8);
    }
  }
  state.counters["segments"] = static_cast<double>(ms.size());
  state.counters["median_ms"] = median(ms);
  state.counters["p90_ms"] = quantile(ms, 0.9);
  state.counters["median_len_ratio"] = median(ratio);
  state.counters["p90_len_ratio"] = quantile(ratio, 0.9);
  state.counters["max_len_ratio"] = *std::max_element(ratio.begin(), ratio.end());
  state.counters["median_len_ratio8"] = median(ratio8);
}

void BM_Plan_Hestia(benchmark::State& state) {
  nav::PlanOptions opt;
  opt.attempts = static_cast<int>(state.range(0));
  run_planning(state, opt, state.range(1) != 0);
}

void BM_Plan_RawRRTConnect(benchmark::State& state) {
  nav::PlanOptions opt;
  opt.attempts = 1;
  opt.try_straight = false;
  opt.simplify = false;
  run_planning(state, opt, state.range(0) != 0);
}

// Args: {attempts, planned_only} / {planned_only}. planned_only = 1 leaves
// out the pairs a straight line joins.
BENCHMARK(BM_Plan_RawRRTConnect)->Arg(0)->Arg(1)->Iterations(10)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Plan_Hestia)
    ->Args({1, 0})  // Hestia's default
    ->Args({8, 0})
    ->Args({8, 1})
    ->Args({4, 1})
    ->Args({2, 1})
    ->Args({1, 1})
    ->Iterations(10)
    ->Unit(benchmark::kMillisecond);

// --- OctoMap insertion ---------------------------------------------------------

// A depth frame of a 6 m x 5 m x 2.5 m room with a 1 m box in it, from a
// camera at (-2.5, -1.5, 1.1) looking north-east and 15 degrees down,
// pinhole (fx = fy = 525 at 640 x 480), points in the optical frame; 1 %
// of the pixels are NaN (no return), as in real organized clouds.
struct Frame {
  std::vector<nav::Point3> points;
  nav::SensorPose pose;
};

Frame make_frame(int width, int height) {
  Frame f;
  f.pose = {-2.5, -1.5, 1.1, -M_PI / 2 - 0.26, 0, -M_PI / 2 + 0.6};
  const double fx = 525.0 * width / 640.0, cx = width / 2.0, cy = height / 2.0;
  const double cr = std::cos(f.pose.roll), sr = std::sin(f.pose.roll), cp = std::cos(f.pose.pitch),
               sp = std::sin(f.pose.pitch), cyw = std::cos(f.pose.yaw), syw = std::sin(f.pose.yaw);
  // R = Rz(yaw) Ry(pitch) Rx(roll)
  const double R[3][3] = {{cyw * cp, cyw * sp * sr - syw * cr, cyw * sp * cr + syw * sr},
                          {syw * cp, syw * sp * sr + cyw * cr, syw * sp * cr - cyw * sr},
                          {-sp, cp * sr, cp * cr}};
  const double lo[3] = {-3, -2.5, 0}, hi[3] = {3, 2.5, 2.5};
  const double blo[3] = {0.5, 0.0, 0}, bhi[3] = {1.5, 1.0, 0.8};
  const double o[3] = {f.pose.x, f.pose.y, f.pose.z};
  f.points.reserve(static_cast<std::size_t>(width * height));
  std::uint32_t rng = 12345;
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      rng = rng * 1664525u + 1013904223u;
      if ((rng >> 24) < 3) {
        f.points.push_back({NAN, NAN, NAN});
        continue;
      }
      const double dc[3] = {(u - cx) / fx, (v - cy) / fx, 1.0};  // optical frame, z = 1
      double d[3];
      for (int i = 0; i < 3; ++i) d[i] = R[i][0] * dc[0] + R[i][1] * dc[1] + R[i][2] * dc[2];
      // Inside the room: the nearest wall along the ray.
      double t = std::numeric_limits<double>::infinity();
      for (int i = 0; i < 3; ++i)
        if (d[i] != 0) t = std::min(t, std::max((lo[i] - o[i]) / d[i], (hi[i] - o[i]) / d[i]));
      // The box (slab test).
      double t0 = 0, t1 = t;
      for (int i = 0; i < 3 && t0 <= t1; ++i) {
        if (d[i] == 0) {
          if (o[i] < blo[i] || o[i] > bhi[i]) t0 = t1 + 1;
          continue;
        }
        double a = (blo[i] - o[i]) / d[i], b = (bhi[i] - o[i]) / d[i];
        if (a > b) std::swap(a, b);
        t0 = std::max(t0, a);
        t1 = std::min(t1, b);
      }
      if (t0 <= t1 && t0 > 0) t = t0;
      f.points.push_back({static_cast<float>(dc[0] * t), static_cast<float>(dc[1] * t), static_cast<float>(t)});
    }
  return f;
}

const Frame& frame(int width) {
  static const Frame vga = make_frame(640, 480), qvga = make_frame(320, 240);
  return width == 640 ? vga : qvga;
}

// Args: {width, resolution in mm, discretize, max range in cm (0: none),
// downsample in mm, free-ray cube in mm}
void BM_OctoMap_Insert(benchmark::State& state) {
  const Frame& f = frame(static_cast<int>(state.range(0)));
  const double res = static_cast<double>(state.range(1)) / 1000;
  nav::InsertOptions o;
  o.discretize = state.range(2) != 0;
  o.max_range = static_cast<double>(state.range(3)) / 100;
  if (o.max_range == 0) o.max_range = -1;
  o.downsample = static_cast<double>(state.range(4)) / 1000;
  o.free_ray_cube = static_cast<double>(state.range(5)) / 1000;
  nav::InsertStats st;
  std::size_t leaves = 0;
  double free_m3 = 0, occupied_m3 = 0;
  for (auto _ : state) {
    state.PauseTiming();
    nav::OctoMap3D map(res);
    state.ResumeTiming();
    st = map.insert(f.points, f.pose, o);
    state.PauseTiming();
    leaves = map.leaf_count();
    free_m3 = map.free_volume();
    occupied_m3 = map.occupied_volume();
    state.ResumeTiming();
  }
  state.counters["points"] = static_cast<double>(st.points);
  state.counters["inserted"] = static_cast<double>(st.inserted);
  state.counters["leaves"] = static_cast<double>(leaves);
  state.counters["free_m3"] = free_m3;
  state.counters["occ_m3"] = occupied_m3;
  state.counters["fps"] = benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
}

BENCHMARK(BM_OctoMap_Insert)
    ->ArgNames({"w", "res_mm", "discrete", "range_cm", "down_mm", "cube_mm"})
    ->Args({640, 50, 0, 0, 0, 0})      // baseline: plain insertPointCloud at 0.05 m
    ->Args({640, 50, 1, 0, 0, 0})      // discretized (computeDiscreteUpdate)
    ->Args({640, 50, 0, 400, 0, 0})    // max range 4 m
    ->Args({640, 50, 1, 400, 0, 0})    // Hestia's default: discretized, 4 m
    ->Args({640, 50, 1, 400, 50, 0})   // + downsampling to 5 cm first
    ->Args({640, 50, 1, 400, 0, 150})  // + free beams only per 15 cm cube
    ->Args({640, 100, 1, 400, 0, 0})   // Hestia's default at 0.10 m
    ->Args({320, 50, 0, 0, 0, 0})      // Pepper's depth sensor, plain
    ->Args({320, 50, 1, 400, 0, 0})    // Pepper's depth sensor, Hestia's default
    ->Args({320, 50, 1, 300, 0, 0})    // ... with a 3 m range
    ->Args({320, 100, 1, 400, 0, 0})   // ... at 0.10 m
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace hestia::bench

BENCHMARK_MAIN();
