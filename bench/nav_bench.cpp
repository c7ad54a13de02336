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
//    of a room, plain insertPointCloud at 0.05 m against Hestia's choices,
//    and of a 20-frame walk through a furnished room (issue #17: camera
//    rate at 5 cm), each map compared voxel by voxel with plain insertion's.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <queue>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "hestia/navigation/map.hpp"
#include "hestia/navigation/octomap.hpp"
#include "hestia/navigation/planner.hpp"

#include "depth_room.hpp"

namespace hestia::bench {
namespace {

namespace nav = hestia::navigation;
namespace test = hestia::navigation::test;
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

// One frame (Args rows of BM_OctoMap_Insert): a 640 x 480 (or 320 x 240)
// frame of depth_room's one_box_room (6 m x 5 m x 2.5 m, a 1 m box) from a
// camera at (-2.5, -1.5, 1.1) looking north-east and 15 degrees down, 1 %
// NaN, no noise: the scene of the issue #6 rows.
const test::DepthFrame& frame(int width) {
  static const nav::SensorPose pose = test::camera_pose(-2.5, -1.5, 1.1, 0.6, 0.26);
  static const test::DepthFrame vga = test::render(test::one_box_room(), pose, 640, 480, false),
                                qvga = test::render(test::one_box_room(), pose, 320, 240, false);
  return width == 640 ? vga : qvga;
}

// OctoMap's plain insertPointCloud (every beam traced, no discretization)
// with the given range: what the issue #17 targets compare with.
nav::InsertOptions plain_options(double max_range) {
  nav::InsertOptions o;
  o.method = nav::InsertMethod::OctoMap;
  o.discretize = false;
  o.max_range = max_range;
  return o;
}

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) / 1e6;
}

void agreement_counters(benchmark::State& state, const nav::OctoMap3D& reference, const nav::OctoMap3D& map) {
  const nav::VoxelAgreement a = nav::compare_voxels(reference, map);
  state.counters["agree"] = a.fraction();          // same state / voxels known in either map
  state.counters["agree_plain"] = a.of_reference();  // same state / voxels known to plain insertion
}

// Args: {width, resolution in mm, method (0 OctoMap, 1 ray cache),
// discretize, max range in cm (0: none), downsample in mm, free-ray cube in
// mm, ray cache stop}. Each iteration inserts the frame into a new map;
// creating and destroying the map is not timed. `agree` compares the map
// with plain insertPointCloud at the same resolution and range.
void BM_OctoMap_Insert(benchmark::State& state) {
  const test::DepthFrame& f = frame(static_cast<int>(state.range(0)));
  const double res = static_cast<double>(state.range(1)) / 1000;
  nav::InsertOptions o;
  o.method = state.range(2) != 0 ? nav::InsertMethod::RayCache : nav::InsertMethod::OctoMap;
  o.discretize = state.range(3) != 0;
  o.max_range = static_cast<double>(state.range(4)) / 100;
  if (o.max_range == 0) o.max_range = -1;
  o.downsample = static_cast<double>(state.range(5)) / 1000;
  o.free_ray_cube = static_cast<double>(state.range(6)) / 1000;
  o.ray_cache_stop = static_cast<int>(state.range(7));
  nav::InsertStats st;
  std::optional<nav::OctoMap3D> map;
  for (auto _ : state) {
    state.PauseTiming();
    map.reset();
    map.emplace(res);
    state.ResumeTiming();
    st = map->insert(f.points, f.pose, o);
  }
  state.counters["points"] = static_cast<double>(st.points);
  state.counters["inserted"] = static_cast<double>(st.inserted);
  state.counters["leaves"] = static_cast<double>(map->leaf_count());
  state.counters["free_m3"] = map->free_volume();
  state.counters["occ_m3"] = map->occupied_volume();
  state.counters["fps"] = benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
  nav::OctoMap3D reference(res);
  reference.insert(f.points, f.pose, plain_options(o.max_range));
  agreement_counters(state, reference, *map);
}

BENCHMARK(BM_OctoMap_Insert)
    ->ArgNames({"w", "res_mm", "cache", "discrete", "range_cm", "down_mm", "cube_mm", "stop"})
    ->Args({640, 50, 0, 0, 0, 0, 0, 0})      // baseline: plain insertPointCloud at 0.05 m
    ->Args({640, 50, 0, 1, 0, 0, 0, 0})      // discretized (computeDiscreteUpdate)
    ->Args({640, 50, 0, 0, 400, 0, 0, 0})    // max range 4 m
    ->Args({640, 50, 0, 1, 400, 0, 0, 0})    // issue #6's default: discretized, 4 m
    ->Args({640, 50, 0, 1, 400, 50, 0, 0})   // + downsampling to 5 cm first
    ->Args({640, 50, 0, 1, 400, 0, 150, 0})  // + free beams only per 15 cm cube
    ->Args({640, 50, 1, 0, 400, 0, 0, 12})   // Hestia's default (issue #17): ray cache, 4 m
    ->Args({640, 100, 1, 0, 400, 0, 0, 12})  // ... at 0.10 m
    ->Args({320, 50, 0, 0, 0, 0, 0, 0})      // Pepper's depth sensor, plain, whole beams
    ->Args({320, 50, 0, 0, 400, 0, 0, 0})    // ... plain, 4 m: the reference of issue #17
    ->Args({320, 50, 0, 1, 400, 0, 0, 0})    // ... issue #6's default (discretized, 4 m)
    ->Args({320, 50, 1, 0, 400, 0, 0, 0})    // ... ray cache never stopping (bit grid + one-pass update)
    ->Args({320, 50, 1, 0, 400, 0, 0, 1})    // ... ray cache stopping at the first carved voxel
    ->Args({320, 50, 1, 0, 400, 0, 0, 2})
    ->Args({320, 50, 1, 0, 400, 0, 0, 4})
    ->Args({320, 50, 1, 0, 400, 0, 0, 8})
    ->Args({320, 50, 1, 0, 400, 0, 0, 12})   // ... Hestia's default
    ->Args({320, 50, 1, 0, 400, 0, 0, 16})
    ->Args({320, 100, 1, 0, 400, 0, 0, 12})  // ... at 0.10 m
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// A walk (BM_OctoMap_Walk): 20 noisy 320 x 240 frames of depth_room's
// living_room (a table, a sofa, a shelf, a cupboard, a chair, a box) along
// living_room_walk, inserted one after the other into one map at 0.05 m
// with the 4 m range: CPU ms per frame (thread CPU clock, the map's
// creation and destruction not counted), and the map after the walk
// against plain insertPointCloud's after the same walk.
constexpr int kWalkFrames = 20;

const std::vector<test::DepthFrame>& walk() {
  static const std::vector<test::DepthFrame> frames = [] {
    std::vector<test::DepthFrame> out;
    const auto poses = test::living_room_walk(kWalkFrames);
    for (int i = 0; i < kWalkFrames; ++i)
      out.push_back(test::render(test::living_room(), poses[static_cast<std::size_t>(i)], 320, 240, true,
                                 1000 + static_cast<unsigned>(i)));
    return out;
  }();
  return frames;
}

const nav::OctoMap3D& walk_reference() {
  static const nav::OctoMap3D m = [] {
    nav::OctoMap3D r(0.05);
    for (const auto& f : walk()) r.insert(f.points, f.pose, plain_options(4.0));
    return r;
  }();
  return m;
}

// Args: {method (0 OctoMap, 1 ray cache), discretize, ray cache stop}.
void BM_OctoMap_Walk(benchmark::State& state) {
  nav::InsertOptions o;
  o.method = state.range(0) != 0 ? nav::InsertMethod::RayCache : nav::InsertMethod::OctoMap;
  o.discretize = state.range(1) != 0;
  o.ray_cache_stop = static_cast<int>(state.range(2));
  const auto& frames = walk();
  std::optional<nav::OctoMap3D> map;
  double cpu_ms = 0;
  std::size_t inserted = 0;
  for (auto _ : state) {
    map.reset();
    map.emplace(0.05);
    for (const auto& f : frames) {
      const double t0 = thread_cpu_ms();
      map->insert(f.points, f.pose, o);
      cpu_ms += thread_cpu_ms() - t0;
      ++inserted;
    }
  }
  state.counters["cpu_ms_per_frame"] = cpu_ms / static_cast<double>(inserted);
  state.counters["fps_cpu"] = 1000.0 * static_cast<double>(inserted) / cpu_ms;
  state.counters["leaves"] = static_cast<double>(map->leaf_count());
  agreement_counters(state, walk_reference(), *map);
}

BENCHMARK(BM_OctoMap_Walk)
    ->ArgNames({"cache", "discrete", "stop"})
    ->Args({0, 0, 0})  // plain insertPointCloud, 4 m: the reference
    ->Args({0, 1, 0})  // issue #6's default (discretized + lazy evaluation)
    ->Args({1, 0, 0})  // ray cache never stopping
    ->Args({1, 0, 1})
    ->Args({1, 0, 4})
    ->Args({1, 0, 8})
    ->Args({1, 0, 12})  // Hestia's default
    ->Iterations(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace hestia::bench

BENCHMARK_MAIN();
