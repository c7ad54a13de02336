// The controller (issue 5): `hestia demo` end to end, against the budget of
// 10 s and against `hestia route kitchen bedroom` (the same process start,
// engine and facts, one query) in the same run; and the loop alone,
// in-process: one run of the demo's script (tick loop, rule queries, sqlite
// commits of every decision).
//
//   controller_bench --benchmark_min_time=2
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "hestia/controller/clock.hpp"
#include "hestia/controller/scheduler.hpp"
#include "hestia/controller/script.hpp"
#include "hestia/kb/knowledge_base.hpp"
#include "run_hestia.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path& temp_dir() {
  static const fs::path d = [] {
    auto p = fs::temp_directory_path() / ("hestia_controller_bench_" + std::to_string(::getpid()));
    fs::create_directories(p);
    return p;
  }();
  return d;
}

void spawn(benchmark::State& state, std::vector<std::string> args) {
  for (auto _ : state) {
    const auto r = hestia::testing::run_program(HESTIA_BIN, args, temp_dir());
    if (r.code != 0) state.SkipWithError(("hestia exited " + std::to_string(r.code) + ": " + r.err).c_str());
  }
}

void BM_HestiaDemo(benchmark::State& state) {
  spawn(state, {"demo", "--png", (temp_dir() / "demo.png").string()});
}
BENCHMARK(BM_HestiaDemo)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_HestiaRouteBaseline(benchmark::State& state) { spawn(state, {"route", "kitchen", "bedroom"}); }
BENCHMARK(BM_HestiaRouteBaseline)->Unit(benchmark::kMillisecond)->UseRealTime();

// The loop alone on the demo's script, a fresh state file each run.
void BM_ControllerRunDemoScript(benchmark::State& state) {
  using namespace hestia;
  const fs::path script = fs::path(HESTIA_SOURCE_DIR) / "examples" / "scripts" / "thesis_morning.pl";
  int i = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const fs::path db = temp_dir() / ("state" + std::to_string(i++) + ".db");
    kb::KnowledgeBase kb({{}, db, false});
    const controller::Script s = controller::load_script(kb.engine(), script);
    state.ResumeTiming();
    controller::SimClock clock(s.start);
    struct Null : controller::TimelineSink {
      void entry(const controller::TimelineEntry&) override {}
    } sink;
    controller::Controller ctl(kb, clock, s, sink);
    benchmark::DoNotOptimize(ctl.run());
    state.PauseTiming();
    fs::remove(db);
    state.ResumeTiming();
  }
}
BENCHMARK(BM_ControllerRunDemoScript)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
