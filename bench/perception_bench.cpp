// OGT speed: the fast path against the straightforward PCL pipeline (RANSAC
// on the full cloud, ExtractIndices, KdTree Euclidean clustering at full
// resolution) on the same synthetic organized frames, in the same run.
// Each benchmark reports the zones it found ("zones") and the largest
// corner distance to the baseline's zones ("max_diff_m"), so the speed-up is
// only claimed while the zones agree. Results: docs/benchmarks.md.
//
// Real clouds (issue #17): the ten labelled mOSD table scenes and the PCL
// sample clouds of ../shared/data, fast path and baseline, each with the
// zones it found, their footprint area, and (fast) how many baseline zones
// it matched and how many it merged, (mOSD) the objects covered and the
// zones without an object. Absent data: those benchmarks are not registered.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "hestia/perception/doors.hpp"
#include "hestia/perception/obstacles.hpp"
#include "real_scenes.hpp"
#include "synthetic_scene.hpp"

namespace hp = hestia::perception;

namespace {

struct Frame {
  hestia::testing::SynthScene scene;
  hp::Cloud cloud;
  std::vector<hp::Zone> reference;  // the baseline's zones
};

const Frame& frame(std::uint32_t w, std::uint32_t h) {
  static Frame f640{hestia::testing::three_boxes(640, 480), {}, {}};
  static Frame f320{hestia::testing::three_boxes(320, 240), {}, {}};
  Frame& f = w == 640 ? f640 : f320;
  if (f.cloud.points.empty()) {
    f.cloud = hestia::testing::render(f.scene);
    f.reference = hp::detect_obstacles_baseline(f.cloud, f.scene.pose).zones;
  }
  (void)h;
  return f;
}

double max_diff(const std::vector<hp::Zone>& a, const std::vector<hp::Zone>& b) {
  if (a.size() != b.size()) return 1e9;
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto fa = hp::footprint(a[i]), fb = hp::footprint(b[i]);
    double best = 1e9;
    for (int shift : {0, 2}) {
      double w = 0;
      for (int k = 0; k < 4; ++k) {
        const int j = (k + shift) % 4;
        w = std::max(w, std::hypot(fa[2 * k] - fb[2 * j], fa[2 * k + 1] - fb[2 * j + 1]));
      }
      best = std::min(best, w);
    }
    worst = std::max({worst, best, std::abs(a[i].sz - b[i].sz)});
  }
  return worst;
}

void report(benchmark::State& st, const Frame& f, const hp::OgtResult& r) {
  st.counters["zones"] = static_cast<double>(r.zones.size());
  st.counters["max_diff_m"] = max_diff(r.zones, f.reference);
  st.counters["points"] = static_cast<double>(f.cloud.points.size());
}

void BM_OgtBaseline(benchmark::State& st) {
  const Frame& f = frame(static_cast<std::uint32_t>(st.range(0)), static_cast<std::uint32_t>(st.range(1)));
  hp::OgtResult r;
  for (auto _ : st) {
    r = hp::detect_obstacles_baseline(f.cloud, f.scene.pose);
    benchmark::DoNotOptimize(r.zones.data());
  }
  report(st, f, r);
}

void BM_OgtFast(benchmark::State& st) {
  const Frame& f = frame(static_cast<std::uint32_t>(st.range(0)), static_cast<std::uint32_t>(st.range(1)));
  hp::OgtParams p;
  p.stride = static_cast<int>(st.range(2));
  hp::OgtResult r;
  for (auto _ : st) {
    r = hp::detect_obstacles(f.cloud, f.scene.pose, p);
    benchmark::DoNotOptimize(r.zones.data());
  }
  report(st, f, r);
}

void BM_Door(benchmark::State& st) {
  const auto s = hestia::testing::doorway(hestia::testing::DoorCase::Open, 640, 480);
  const hp::Cloud c = hestia::testing::render(s);
  hp::DoorObservation o;
  for (auto _ : st) {
    o = hp::observe_door(c, s.pose, {0, 0, 0, 0.9, 2.0});
    benchmark::DoNotOptimize(o.confidence);
  }
  st.counters["open"] = o.state == "open";
}

// One real cloud, with the baseline's zones computed once for the comparison.
struct Real {
  hestia::testing::RealScene scene;
  std::vector<hp::Zone> reference;
};

void real_counters(benchmark::State& st, const Real& r, const hp::OgtResult& res, bool fast) {
  st.counters["zones"] = static_cast<double>(res.zones.size());
  st.counters["area_m2"] = hestia::testing::footprint_area(res.zones);
  st.counters["points"] = static_cast<double>(r.scene.cloud.points.size());
  if (fast) {
    const auto c = hestia::testing::compare_zones(res.zones, r.reference);
    st.counters["matched"] = static_cast<double>(c.matched);
    st.counters["merges"] = static_cast<double>(c.merges);
    for (const auto& line : c.problems) std::fprintf(stderr, "%s: %s\n", r.scene.name.c_str(), line.c_str());
  }
  if (!r.scene.labels.empty()) {
    const auto l = hestia::testing::compare_labels(r.scene, res.zones);
    st.counters["objects"] = static_cast<double>(l.objects);
    st.counters["covered"] = static_cast<double>(l.covered);
    st.counters["no_object"] = static_cast<double>(l.zones_without_object);
    for (const auto& line : l.problems) std::fprintf(stderr, "%s (%s): %s\n", r.scene.name.c_str(), fast ? "fast" : "baseline", line.c_str());
  }
}

void register_real(std::vector<std::unique_ptr<Real>>& store) {
  const std::filesystem::path data = std::filesystem::path(HESTIA_SOURCE_DIR) / ".." / "shared" / "data";
  for (const auto& [dir, mosd] : {std::pair{data / "mosd_learn", true}, std::pair{data / "pcl", false}}) {
    const auto names = mosd ? hestia::testing::mosd_files(dir) : hestia::testing::pcl_files(dir);
    if (names.empty()) std::fprintf(stderr, "%s absent: its benchmarks are skipped\n", dir.string().c_str());
    for (const auto& n : names) {
      auto r = std::make_unique<Real>();
      r->scene = mosd ? hestia::testing::load_mosd(dir / (n + ".pcd")) : hestia::testing::load_pcl(dir / (n + ".pcd"));
      r->reference = hp::detect_obstacles_baseline(r->scene.cloud, r->scene.pose, r->scene.params).zones;
      const Real* rp = r.get();
      benchmark::RegisterBenchmark(("BM_RealBaseline/" + n).c_str(), [rp](benchmark::State& st) {
        hp::OgtResult res;
        for (auto _ : st) {
          res = hp::detect_obstacles_baseline(rp->scene.cloud, rp->scene.pose, rp->scene.params);
          benchmark::DoNotOptimize(res.zones.data());
        }
        real_counters(st, *rp, res, false);
      })->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("BM_RealFast/" + n).c_str(), [rp](benchmark::State& st) {
        hp::OgtResult res;
        for (auto _ : st) {
          res = hp::detect_obstacles(rp->scene.cloud, rp->scene.pose, rp->scene.params);
          benchmark::DoNotOptimize(res.zones.data());
        }
        real_counters(st, *rp, res, true);
      })->Unit(benchmark::kMillisecond);
      store.push_back(std::move(r));
    }
  }
}

}  // namespace

BENCHMARK(BM_OgtBaseline)->Args({640, 480})->Args({320, 240})->Unit(benchmark::kMillisecond);
// Third argument: stride (1: every point, 2: the default for large clouds, 4).
BENCHMARK(BM_OgtFast)
    ->Args({640, 480, 1})
    ->Args({640, 480, 2})
    ->Args({640, 480, 4})
    ->Args({320, 240, 1})
    ->Args({320, 240, 2})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Door)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  std::vector<std::unique_ptr<Real>> real;
  register_real(real);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
