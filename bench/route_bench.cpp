// Route query benchmarks: Hestia's route/3 through the C++ API against a
// Boost Graph Library Dijkstra and the thesis's all-paths search, on
// generated house-like graphs (bench/house_gen.hpp). See docs/benchmarks.md.
//
// Only one house is loaded in the process's engine at a time, so the
// benchmarks are registered grouped by house size and each one makes sure
// its house is loaded (a reload happens only when the size changes; load
// time is never inside a query benchmark's timing).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "hestia/kb/engine.hpp"
#include "house_gen.hpp"

namespace hestia::bench {
namespace {

namespace fs = std::filesystem;
using hestia::kb::Bindings;
using hestia::kb::Engine;
using hestia::kb::Value;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// --- Boost Graph Library baseline ------------------------------------------

using BglGraph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, boost::no_property,
                                       boost::property<boost::edge_weight_t, int>>;

// The same steps routing allows: no ND step, nothing into or out of a
// closed door.
// (Held by unique_ptr: copying an adjacency_list trips GCC 12's
// -Wmaybe-uninitialized inside Boost.)
std::unique_ptr<BglGraph> build_bgl(const House& h) {
  auto gp = std::make_unique<BglGraph>(h.nodes.size());
  BglGraph& g = *gp;
  for (const Connection& c : h.connections) {
    if (h.is_closed(c.from) || h.is_closed(c.to)) continue;
    if (step_allowed(h.nodes[c.from].kind, h.nodes[c.to].kind)) boost::add_edge(c.from, c.to, c.cost, g);
    if (step_allowed(h.nodes[c.to].kind, h.nodes[c.from].kind)) boost::add_edge(c.to, c.from, c.cost, g);
  }
  return gp;
}

struct BglSearch {
  std::vector<BglGraph::vertex_descriptor> pred;
  std::vector<int> dist;
  std::vector<std::uint32_t> path;

  // Full single-source Dijkstra (BGL has no early exit), then the path.
  int route(const BglGraph& g, std::uint32_t from, std::uint32_t to) {
    const auto n = boost::num_vertices(g);
    pred.resize(n);
    dist.resize(n);
    auto index = boost::get(boost::vertex_index, g);
    boost::dijkstra_shortest_paths(
        g, from,
        boost::predecessor_map(boost::make_iterator_property_map(pred.begin(), index))
            .distance_map(boost::make_iterator_property_map(dist.begin(), index)));
    path.clear();
    if (to != from && pred[to] == to) return -1;  // unreachable
    for (auto v = static_cast<BglGraph::vertex_descriptor>(to); v != from; v = pred[v])
      path.push_back(static_cast<std::uint32_t>(v));
    path.push_back(from);
    std::reverse(path.begin(), path.end());
    return dist[to];
  }
};

// --- houses ----------------------------------------------------------------

struct Prepared {
  std::size_t n = 0;
  House house;
  fs::path file;                    // the whole house in one file
  std::uintmax_t bytes = 0;
  double load_s = 0;                // last load_facts by Houses::load
  double first_route_s = 0;         // the first route/3 after it (builds the graph)
  std::unique_ptr<BglGraph> bgl;
  std::vector<int> bgl_cost;        // per pair
  std::vector<std::size_t> bgl_len; // nodes on the path, per pair
  std::vector<Bindings> bindings;   // per pair: F, T
};

Bindings pair_bindings(const House& h, std::size_t i) {
  const auto& [a, b] = h.pairs[i];
  return {{"F", Value::atom(h.nodes[a].name)}, {"T", Value::atom(h.nodes[b].name)}};
}

class Houses {
 public:
  Houses() {
    const auto stamp = Clock::now().time_since_epoch().count();
    dir_ = fs::temp_directory_path() /
           ("hestia_bench_" + std::to_string(::getpid()) + "_" + std::to_string(stamp));
    fs::create_directories(dir_);
  }
  ~Houses() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  Houses(const Houses&) = delete;
  Houses& operator=(const Houses&) = delete;

  // Generated and written, not necessarily loaded.
  Prepared& get(std::size_t n) {
    auto& slot = cache_[n];
    if (!slot) {
      auto p = std::make_unique<Prepared>();
      p->n = n;
      p->house = generate_house(n);
      p->file = dir_ / ("house_" + std::to_string(n) + ".pl");
      write_facts(p->house, p->file);
      p->bytes = fs::file_size(p->file);
      p->bgl = build_bgl(p->house);
      BglSearch s;
      for (std::size_t i = 0; i < p->house.pairs.size(); ++i) {
        const auto& [a, b] = p->house.pairs[i];
        p->bgl_cost.push_back(s.route(*p->bgl, a, b));
        p->bgl_len.push_back(s.path.size());
        p->bindings.push_back(pair_bindings(p->house, i));
      }
      slot = std::move(p);
    }
    return *slot;
  }

  // Loaded into the engine, graph built (by a first route query), and
  // route/3 checked against BGL on every pair. The house is loaded with
  // Engine::load_facts, every check running, as a caretaker's file is.
  Prepared& load(std::size_t n) {
    Prepared& p = get(n);
    if (loaded_ == n) return p;
    Engine& e = Engine::instance();
    auto t0 = Clock::now();
    e.load_facts({p.file});
    p.load_s = seconds_since(t0);
    loaded_ = n;
    for (std::size_t i = 0; i < p.bindings.size(); ++i) {
      t0 = Clock::now();
      auto s = e.first("route(F, T, R)", p.bindings[i]);
      if (i == 0) p.first_route_s = seconds_since(t0);
      const std::int64_t cost = s ? (*s)["R"].args().at(3).as_int() : -1;
      if (cost != p.bgl_cost[i])
        throw std::logic_error("route/3 and BGL disagree on pair " + std::to_string(i) + " of house " +
                               std::to_string(n) + ": " + std::to_string(cost) + " vs " +
                               std::to_string(p.bgl_cost[i]));
    }
    return p;
  }

  void load_thesis_house() {
    if (loaded_ == kThesis) return;
    Engine::instance().load_facts({Engine::default_house()});
    loaded_ = kThesis;
  }
  // A benchmark changed the loaded house: load again on the next load().
  void unload() { loaded_ = 0; }

 private:
  static constexpr std::size_t kThesis = 1;  // generated houses have >= 16 nodes
  fs::path dir_;
  std::map<std::size_t, std::unique_ptr<Prepared>> cache_;
  std::size_t loaded_ = 0;
};

Houses& houses() {
  static Houses h;
  return h;
}

void common_counters(benchmark::State& st, const Prepared& p) {
  st.counters["nodes"] = static_cast<double>(p.house.nodes.size());
  std::size_t len = 0;
  for (auto l : p.bgl_len) len += l;
  st.counters["path_nodes"] = static_cast<double>(len) / static_cast<double>(p.bgl_len.size());
}

// Runs a benchmark body; an exception becomes a skipped benchmark with
// its message instead of killing the whole run.
template <typename F>
void guarded(benchmark::State& st, F&& body) {
  try {
    body();
  } catch (const std::exception& e) {
    st.SkipWithError(e.what());
  }
}

// --- benchmarks ------------------------------------------------------------

// Warm: the graph is built and the door table current; each query parses
// the goal, checks the arguments and options, finds the graph up to date,
// runs the C++ Dijkstra and copies the route out as a Value.
void BM_Route_Warm(benchmark::State& st) {
  guarded(st, [&] {
    Prepared& p = houses().load(static_cast<std::size_t>(st.range(0)));
    Engine& e = Engine::instance();
    std::size_t i = 0;
    for (auto _ : st) {
      auto s = e.first("route(F, T, R)", p.bindings[i++ % p.bindings.size()]);
      if (!s) {
        st.SkipWithError("no route");
        break;
      }
      benchmark::DoNotOptimize(s);
    }
    common_counters(st, p);
  });
}

// Cold: a door changes state, then a route query, which must reload the
// door table before searching. The toggled door is a room door off every
// query's route, so the answers stay the same (in the 20-node house, which
// has no spare room, a door whose closing leaves every pair connected);
// it is set back to its initial state afterwards. With exclude_toggle, set_door_state/2 itself
// is left out of the timing (PauseTiming), leaving the query's reload.
void run_cold(benchmark::State& st, bool exclude_toggle) {
  guarded(st, [&] {
    Prepared& p = houses().load(static_cast<std::size_t>(st.range(0)));
    Engine& e = Engine::instance();
    const Value door = Value::atom(p.house.nodes[p.house.toggle_door].name);
    const Bindings to_closed{{"D", door}, {"S", Value::atom("closed")}};
    const Bindings to_open{{"D", door}, {"S", Value::atom("open")}};
    bool closed = false;
    std::size_t i = 0;
    for (auto _ : st) {
      if (exclude_toggle) st.PauseTiming();
      if (!e.holds("set_door_state(D, S)", closed ? to_open : to_closed)) {
        st.SkipWithError("set_door_state/2 failed");
        break;
      }
      closed = !closed;
      if (exclude_toggle) st.ResumeTiming();
      auto s = e.first("route(F, T, R)", p.bindings[i++ % p.bindings.size()]);
      if (!s) {
        st.SkipWithError("no route");
        break;
      }
      benchmark::DoNotOptimize(s);
    }
    // Back to "as the facts say" (open): forget the robot-set state.
    e.retract("state(D, _)", {{"D", door}}, "doors");
    common_counters(st, p);
  });
}
void BM_Route_Cold(benchmark::State& st) { run_cold(st, false); }
void BM_Route_ColdQueryOnly(benchmark::State& st) { run_cold(st, true); }

// Baseline: BGL Dijkstra over the same steps, same pairs, path extracted.
void BM_BGL_Dijkstra(benchmark::State& st) {
  guarded(st, [&] {
    Prepared& p = houses().get(static_cast<std::size_t>(st.range(0)));
    BglSearch s;
    std::size_t i = 0;
    for (auto _ : st) {
      const auto& [a, b] = p.house.pairs[i++ % p.house.pairs.size()];
      int cost = s.route(*p.bgl, a, b);
      benchmark::DoNotOptimize(cost);
      benchmark::DoNotOptimize(s.path.data());
    }
    common_counters(st, p);
  });
}

// The thesis's all-paths search on the first pair (rooms nearest to two
// opposite corners). A first attempt
// runs under call_with_time_limit(10, ...); a house whose attempt does not
// finish (and every larger one) is skipped. When the attempt was slow it
// is itself the measurement (manual time), so a 9 s query is not run
// twice.
struct ThesisAttempt {
  double seconds = 0;
  std::int64_t paths = 0;
  bool reused = false;
};

void BM_Thesis_AllPaths(benchmark::State& st) {
  static std::size_t too_slow_from = SIZE_MAX;
  static std::map<std::size_t, ThesisAttempt> attempts;
  static bool consulted = false;
  const auto n = static_cast<std::size_t>(st.range(0));
  if (n >= too_slow_from) {
    st.SkipWithError("exceeds 10 s (a smaller house already did)");
    return;
  }
  guarded(st, [&] {
    Prepared& p = houses().load(n);
    Engine& e = Engine::instance();
    if (!consulted) {
      e.consult(fs::path(HESTIA_BENCH_DIR) / "thesis_allpaths.pl");
      consulted = true;
    }
    const Bindings& b = p.bindings[0];
    auto found = attempts.find(n);
    if (found == attempts.end()) {
      const auto t0 = Clock::now();
      auto r = e.first("thesis_allpaths:allpaths_within(F, T, 10, R)", b);
      const double secs = seconds_since(t0);
      const Value& res = r ? (*r)["R"] : Value::atom("none");
      if (res.is_atom() && res.as_atom() == "timeout") {
        too_slow_from = n;
        st.SkipWithError("exceeds 10 s");
        return;
      }
      if (!res.is_atom() && res.args().at(3).as_int() != p.bgl_cost[0])
        throw std::logic_error("thesis all-paths cost differs from Dijkstra's");
      if (res.is_atom()) throw std::logic_error("thesis all-paths found no path");
      found = attempts.emplace(n, ThesisAttempt{secs, res.args().at(4).as_int(), false}).first;
    }
    ThesisAttempt& att = found->second;
    for (auto _ : st) {
      if (!att.reused && att.seconds > 0.5) {
        att.reused = true;
        st.SetIterationTime(att.seconds);
        continue;
      }
      const auto t0 = Clock::now();
      auto r = e.first("thesis_allpaths:allpaths_shortest(F, T, P, A, D, C, N)", b);
      st.SetIterationTime(seconds_since(t0));
      benchmark::DoNotOptimize(r);
    }
    common_counters(st, p);
    st.counters["loop_free_paths"] = static_cast<double>(att.paths);
  });
}

// The thesis house (12 nodes), kitchen to bedroom: Cost = 700.
void BM_Route_ThesisHouse(benchmark::State& st) {
  guarded(st, [&] {
    houses().load_thesis_house();
    Engine& e = Engine::instance();
    const Bindings b{{"F", Value::atom("kitchen")}, {"T", Value::atom("bedroom")}};
    auto check = e.first("route(F, T, R)", b);
    if (!check || (*check)["R"].args().at(3).as_int() != 700)
      throw std::logic_error("route(kitchen, bedroom, R) is not the thesis's 700");
    for (auto _ : st) {
      auto s = e.first("route(F, T, R)", b);
      benchmark::DoNotOptimize(s);
    }
  });
}

// Engine::load_facts of the generated house as one file: read, check
// every fact, and replace the house in one transaction. A first attempt
// runs the same predicate (facts:load_house/2, which load_facts calls)
// under call_with_time_limit(10, ...); a house whose load does not finish
// in 10 s (and every larger one) is skipped. A slow attempt is itself the
// first measurement (manual time), so it is not repeated needlessly.
struct LoadAttempt {
  double seconds = 0;
  bool reused = false;
};

void BM_LoadHouse(benchmark::State& st) {
  static std::size_t too_slow_from = SIZE_MAX;
  static std::map<std::size_t, LoadAttempt> attempts;
  const auto n = static_cast<std::size_t>(st.range(0));
  if (n >= too_slow_from) {
    st.SkipWithError("exceeds 10 s (a smaller house already did)");
    return;
  }
  guarded(st, [&] {
    Prepared& p = houses().get(n);
    Engine& e = Engine::instance();
    auto found = attempts.find(n);
    if (found == attempts.end()) {
      houses().unload();  // whatever happens next, the loaded house changes
      const Bindings files{{"Fs", Value::list({Value::atom(p.file.string())})}};
      const auto t0 = Clock::now();
      try {
        if (!e.holds("call_with_time_limit(10, facts:load_house(Fs, _))", files))
          throw std::logic_error("facts:load_house/2 failed");
      } catch (const hestia::kb::PrologError& err) {
        if (err.formal_name() != "time_limit_exceeded") throw;
        too_slow_from = n;
        st.SkipWithError("exceeds 10 s");
        return;
      }
      found = attempts.emplace(n, LoadAttempt{seconds_since(t0), false}).first;
    }
    LoadAttempt& att = found->second;
    for (auto _ : st) {
      if (!att.reused && att.seconds > 0.5) {
        att.reused = true;
        st.SetIterationTime(att.seconds);
        continue;
      }
      const auto t0 = Clock::now();
      auto warnings = e.load_facts({p.file});
      st.SetIterationTime(seconds_since(t0));
      benchmark::DoNotOptimize(warnings);
    }
    st.counters["nodes"] = static_cast<double>(n);
    st.counters["facts"] = static_cast<double>(p.house.nodes.size() + p.house.connections.size() +
                                               p.house.closed.size());
    st.counters["file_kB"] = static_cast<double>(p.bytes) / 1024.0;
    st.counters["first_route_ms"] = houses().load(n).first_route_s * 1e3;
  });
}

// --- registration ----------------------------------------------------------

constexpr std::size_t kSizes[] = {20, 1000, 10000, 100000};
// Extra sizes for the thesis search only, to show its exponential growth.
constexpr std::size_t kThesisSizes[] = {30, 36, 50, 100, 200, 300, 400, 450, 500};

void register_all() {
  using benchmark::RegisterBenchmark;
  RegisterBenchmark("BM_Route_ThesisHouse", BM_Route_ThesisHouse)->Unit(benchmark::kMicrosecond);
  std::vector<std::size_t> all(std::begin(kSizes), std::end(kSizes));
  all.insert(all.end(), std::begin(kThesisSizes), std::end(kThesisSizes));
  std::sort(all.begin(), all.end());
  for (std::size_t n : all) {
    const bool main_size = std::find(std::begin(kSizes), std::end(kSizes), n) != std::end(kSizes);
    const auto arg = static_cast<std::int64_t>(n);
    if (main_size) {
      RegisterBenchmark("BM_Route_Warm", BM_Route_Warm)->Arg(arg)->Unit(benchmark::kMicrosecond);
      RegisterBenchmark("BM_Route_Cold", BM_Route_Cold)->Arg(arg)->Unit(benchmark::kMicrosecond);
      RegisterBenchmark("BM_Route_ColdQueryOnly", BM_Route_ColdQueryOnly)
          ->Arg(arg)
          ->Unit(benchmark::kMicrosecond);
      RegisterBenchmark("BM_BGL_Dijkstra", BM_BGL_Dijkstra)->Arg(arg)->Unit(benchmark::kMicrosecond);
    }
    RegisterBenchmark("BM_Thesis_AllPaths", BM_Thesis_AllPaths)
        ->Arg(arg)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
    if (main_size) {
      auto* b = RegisterBenchmark("BM_LoadHouse", BM_LoadHouse)
                    ->Arg(arg)
                    ->UseManualTime()
                    ->Unit(benchmark::kMillisecond);
      if (n >= 10000)
        b->Iterations(1);
      else if (n >= 1000)
        b->Iterations(3);
    }
  }
}

}  // namespace
}  // namespace hestia::bench

int main(int argc, char** argv) {
  hestia::bench::register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("house_seed", std::to_string(hestia::bench::kDefaultSeed));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
