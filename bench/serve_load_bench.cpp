// `hestia serve` under load (issue #15, Measure, and §5 "memory stays
// flat"), the real binary on a free port with a temp state file, on this
// machine (the load generator shares its 2 cores; its CPU is reported).
//
//   Load/<house>/closed     50 clients, each with one keep-alive connection,
//                           send their next request as soon as the last is
//                           answered: 90 % GET /api/v1/route, 10 % PUT
//                           /api/v1/doors/D (toggling one door; the answer
//                           comes after the synced commit), while 50 event
//                           streams (GET /api/v1/events) stay open and read
//                           every event. Throughput, p50/p99 per kind.
//   Load/<house>/open<R>    the same mix paced open loop at R requests/s in
//                           all (each client at R/50, on a fixed schedule);
//                           a latency counts from the request's scheduled
//                           time, so a server that falls behind is charged
//                           for the wait (no coordinated omission).
//   FreshRoute/<house>      the same route answered by a fresh `hestia route
//                           --json` process: what the service saves.
//   Soak                    --soak=N mixed requests (closed loop, 50
//                           clients, 50 streams); the server's VmRSS at
//                           start, at every tenth of N and at the end.
//
// Houses: thesis (facts/, the default house) and house10k (bench/house_gen:
// 10 000 nodes, its first far-apart pair and its toggle door).
// Counters: rps; route_p50_ms, route_p99_ms, door_p50_ms, door_p99_ms;
// errors (answers other than 200/422 or failed connections); gen_cpu_pct
// and server_cpu_pct (CPU seconds per wall second, x100: 200 = both
// cores), from getrusage(RUSAGE_SELF) and /proc/PID/stat. Soak: rss_start_kb,
// rss_max_kb, rss_end_kb and the samples on stderr.
//
//   serve_load_bench                                  (defaults: 20 000 closed-loop requests
//                                                      per house, 10 s open loop, --soak=100000)
//   serve_load_bench --requests=20000 --open-seconds=10 --soak=1000000
//   serve_load_bench --benchmark_filter=Soak --soak=1000000
#include <benchmark/benchmark.h>
#include <httplib.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "house_gen.hpp"
#include "serve_process.hpp"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr int kClients = 50;
constexpr int kStreams = 50;

struct Settings {
  long requests = 20000;    // per closed-loop run
  double open_seconds = 10;  // per open-loop run
  long soak = 100000;
  int fresh_runs = 50;
  int workers = 0;  // --workers=N passed to hestia serve (0: its default)
} g;

// A house the server serves: its facts (empty: the default thesis house),
// a route and a door to toggle.
struct HouseSpec {
  std::string name;
  std::vector<std::string> facts;  // --facts arguments
  std::string from, to, door;
};

// An event stream that keeps nothing but counts: the bench's 50 streams
// must not grow the generator's memory over a soak (EventStream keeps all).
class CountingStream {
 public:
  CountingStream(int port, const std::string& token) : client_("127.0.0.1", port) {
    client_.set_read_timeout(3600, 0);
    client_.set_bearer_token_auth(token.c_str());
    thread_ = std::thread([this] {
      client_.Get(
          "/api/v1/events",
          [this](const httplib::Response& r) {
            status_ = r.status;
            return true;
          },
          [this](const char* data, std::size_t n) {
            for (std::size_t i = 0; i < n; ++i) {
              if (data[i] == '\n' && last_ == '\n') ++frames_;
              last_ = data[i];
            }
            return !stop_;
          });
    });
  }
  ~CountingStream() {
    stop_ = true;
    client_.stop();
    thread_.join();
  }
  int status() const { return status_; }
  long frames() const { return frames_; }

 private:
  httplib::Client client_;
  std::atomic<bool> stop_{false};
  std::atomic<int> status_{0};
  std::atomic<long> frames_{0};
  char last_ = 0;
  std::thread thread_;
};

// One `hestia serve`, a robot token per client (each client is a device of
// its own, and the server's rate limit is per token: one token shared by 50
// closed-loop clients would be throttled at --rate-limit's 2000/s), and 50
// open streams.
struct Service {
  HouseSpec house;
  fs::path dir;
  std::string state;
  std::vector<std::string> tokens;
  std::unique_ptr<hestia::testing::Server> server;
  std::vector<std::unique_ptr<CountingStream>> streams;
  int port = 0;
  std::string error;

  explicit Service(HouseSpec h, const fs::path& root) : house(std::move(h)), dir(root / house.name) {
    fs::create_directories(dir / "cli");
    state = (dir / "state.db").string();
    for (int c = 0; c < kClients; ++c) {
      std::vector<std::string> args{"token", "create", "load" + std::to_string(c), "--role", "robot", "--state", state};
      for (const auto& f : house.facts) args.insert(args.end(), {"--facts", f});
      const auto t = hestia::testing::run_program(HESTIA_BIN, args, dir / "cli");
      if (t.code != 0) {
        error = "hestia token create: " + t.err;
        return;
      }
      tokens.push_back(t.out.substr(0, t.out.find('\n')));
    }
    std::vector<std::string> serve{"--state", state};
    if (g.workers > 0) serve.insert(serve.end(), {"--workers", std::to_string(g.workers)});
    for (const auto& f : house.facts) serve.insert(serve.end(), {"--facts", f});
    server = std::make_unique<hestia::testing::Server>(dir, serve);
    port = server->wait_port();
    if (port == 0) {
      error = "the server did not start: " + server->err();
      return;
    }
    for (int i = 0; i < kStreams; ++i) streams.push_back(std::make_unique<CountingStream>(port, tokens[static_cast<std::size_t>(i) % tokens.size()]));
    for (int i = 0; i < 500; ++i) {
      if (std::all_of(streams.begin(), streams.end(), [](auto& s) { return s->status() == 200; })) return;
      std::this_thread::sleep_for(10ms);
    }
    error = "the event streams did not open";
  }
  ~Service() {
    streams.clear();
    if (server) server->stop(SIGTERM);
  }
};

fs::path bench_dir() {
  static const fs::path d = fs::temp_directory_path() / ("hestia_serve_load_bench_" + std::to_string(::getpid()));
  return d;
}

HouseSpec thesis() { return {"thesis", {}, "kitchen", "bedroom", "door_three"}; }

HouseSpec house10k() {
  static HouseSpec spec = [] {
    const hestia::bench::House h = hestia::bench::generate_house(10000);
    fs::create_directories(bench_dir());
    const fs::path file = bench_dir() / "house10k.pl";
    hestia::bench::write_facts(h, file);
    const auto& [a, b] = h.pairs.front();
    return HouseSpec{"house10k", {file.string()}, h.nodes[a].name, h.nodes[b].name, h.nodes[h.toggle_door].name};
  }();
  return spec;
}

Service& service(const HouseSpec& spec) {
  static std::map<std::string, std::unique_ptr<Service>> all;
  auto& s = all[spec.name];
  if (!s) s = std::make_unique<Service>(spec, bench_dir());
  return *s;
}

// CPU seconds: this process, and the server's from /proc/PID/stat.
double self_cpu() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) / 1e6;
}
double proc_cpu(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');  // the command name may hold spaces
  if (close == std::string::npos) return 0;
  std::istringstream rest(text.substr(close + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {  // fields 14 and 15: utime, stime (clock ticks)
    if (i == 14) utime = std::stod(field);
    if (i == 15) stime = std::stod(field);
  }
  return (utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}
long rss_kb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return 0;
}

struct Result {
  std::vector<double> route_ms, door_ms;
  long errors = 0;
  double wall_s = 0, gen_cpu_s = 0, server_cpu_s = 0;
};

// Runs `total` requests from kClients threads; rate 0: closed loop, else
// open loop at `rate` requests/s in all. `every`/`progress`: called (from
// one client thread) each time `every` more requests are done.
Result run_load(Service& s, long total, double rate, long every = 0,
                const std::function<void(long)>& progress = {}) {
  Result out;
  std::mutex mu;
  std::atomic<long> done{0};
  const std::string route = "/api/v1/route?from=" + s.house.from + "&to=" + s.house.to;
  const std::string door = "/api/v1/doors/" + s.house.door;
  const double cpu0 = self_cpu(), server0 = proc_cpu(s.server->pid());
  const auto start = Clock::now() + 1500ms;
  std::vector<std::thread> clients;
  for (int c = 0; c < kClients; ++c)
    clients.emplace_back([&, c] {
      httplib::Client client("127.0.0.1", s.port);
      client.set_bearer_token_auth(s.tokens[static_cast<std::size_t>(c) % s.tokens.size()].c_str());
      client.set_keep_alive(true);
      client.set_tcp_nodelay(true);
      client.set_read_timeout(30, 0);
      std::vector<double> routes, doors;
      long errors = 0;
      bool closed = false;
      const long mine = total / kClients + (c < total % kClients ? 1 : 0);
      // Connected before the clock starts: 50 connects at once overflow
      // cpp-httplib's listen backlog (5), and a dropped SYN costs 1 s.
      client.Get("/api/v1/health");
      std::this_thread::sleep_until(start);
      for (long k = 0; k < mine; ++k) {
        // The k-th request of client c is the (k * kClients + c)-th of the run.
        const long n = k * kClients + c;
        auto t0 = Clock::now();
        if (rate > 0) {
          t0 = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(n / rate));
          std::this_thread::sleep_until(t0);
        }
        const bool is_door = (k + c) % 10 == 9;  // 10 %, every client mixing both kinds
        if (is_door) closed = !closed;
        const httplib::Result r =
            is_door ? client.Put(door.c_str(), closed ? R"({"state":"closed"})" : R"({"state":"open"})",
                                 "application/json")
                    : client.Get(route.c_str());
        const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        if (!r || (r->status != 200 && r->status != 422)) {
          if (++errors <= 3)
            std::cerr << "load: client " << c << " request " << k << ": " << (is_door ? "PUT door" : "GET route")
                      << " failed after " << ms << " ms: "
                      << (r ? "status " + std::to_string(r->status) + " " + r->body : httplib::to_string(r.error()))
                      << "\n";
        }
        (is_door ? doors : routes).push_back(ms);
        const long d = ++done;
        if (every > 0 && d % every == 0 && progress) progress(d);
      }
      std::lock_guard lock(mu);
      out.route_ms.insert(out.route_ms.end(), routes.begin(), routes.end());
      out.door_ms.insert(out.door_ms.end(), doors.begin(), doors.end());
      out.errors += errors;
    });
  for (auto& t : clients) t.join();
  out.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  out.gen_cpu_s = self_cpu() - cpu0;
  out.server_cpu_s = proc_cpu(s.server->pid()) - server0;
  return out;
}

double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

void report(benchmark::State& state, Result& r) {
  const double n = static_cast<double>(r.route_ms.size() + r.door_ms.size());
  state.SetIterationTime(r.wall_s);
  state.counters["requests"] = n;
  state.counters["rps"] = n / r.wall_s;
  state.counters["route_p50_ms"] = quantile(r.route_ms, 0.50);
  state.counters["route_p99_ms"] = quantile(r.route_ms, 0.99);
  state.counters["door_p50_ms"] = quantile(r.door_ms, 0.50);
  state.counters["door_p99_ms"] = quantile(r.door_ms, 0.99);
  state.counters["errors"] = static_cast<double>(r.errors);
  state.counters["gen_cpu_pct"] = 100 * r.gen_cpu_s / r.wall_s;
  state.counters["server_cpu_pct"] = 100 * r.server_cpu_s / r.wall_s;
}

void BM_Load(benchmark::State& state, HouseSpec (*house)(), double rate) {
  Service& s = service(house());
  if (!s.error.empty()) return state.SkipWithError(s.error.c_str());
  for (auto _ : state) {
    const long total = rate > 0 ? static_cast<long>(rate * g.open_seconds) : g.requests;
    Result r = run_load(s, total, rate);
    report(state, r);
  }
}

void BM_FreshRoute(benchmark::State& state, HouseSpec (*house)()) {
  Service& s = service(house());
  if (!s.error.empty()) return state.SkipWithError(s.error.c_str());
  std::vector<std::string> args{"route", s.house.from, s.house.to, "--json", "--state", s.state};
  for (const auto& f : s.house.facts) args.insert(args.end(), {"--facts", f});
  std::vector<double> ms;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    const auto r = hestia::testing::run_program(HESTIA_BIN, args, s.dir / "cli");
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    if (r.code != 0 && r.code != 2) return state.SkipWithError(("hestia route: " + r.err).c_str());
    state.SetIterationTime(ms.back() / 1e3);
  }
  state.counters["p50_ms"] = quantile(ms, 0.50);
  state.counters["p99_ms"] = quantile(ms, 0.99);
}

void BM_Soak(benchmark::State& state) {
  Service& s = service(thesis());
  if (!s.error.empty()) return state.SkipWithError(s.error.c_str());
  const pid_t pid = s.server->pid();
  for (auto _ : state) {
    std::vector<std::pair<long, long>> samples{{0, rss_kb(pid)}};
    std::mutex mu;
    const long every = std::max(1L, g.soak / 10);
    Result r = run_load(s, g.soak, 0, every, [&](long done) {
      std::lock_guard lock(mu);
      samples.emplace_back(done, rss_kb(pid));
    });
    samples.emplace_back(g.soak, rss_kb(pid));
    report(state, r);
    long peak = 0;
    for (const auto& [n, kb] : samples) {
      std::cerr << "soak: after " << n << " requests the server's VmRSS is " << kb << " kB\n";
      peak = std::max(peak, kb);
    }
    state.counters["rss_start_kb"] = static_cast<double>(samples.front().second);
    state.counters["rss_max_kb"] = static_cast<double>(peak);
    state.counters["rss_end_kb"] = static_cast<double>(samples.back().second);
    long frames = 0;
    for (const auto& st : s.streams) frames += st->frames();
    state.counters["stream_frames"] = static_cast<double>(frames);
  }
}

bool take_flag(const std::string& arg, const char* name, double& value) {
  const std::string prefix = std::string("--") + name + "=";
  if (arg.rfind(prefix, 0) != 0) return false;
  value = std::stod(arg.substr(prefix.size()));
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    double v = 0;
    const std::string a = argv[i];
    if (take_flag(a, "requests", v)) g.requests = static_cast<long>(v);
    else if (take_flag(a, "open-seconds", v)) g.open_seconds = v;
    else if (take_flag(a, "soak", v)) g.soak = static_cast<long>(v);
    else if (take_flag(a, "fresh-runs", v)) g.fresh_runs = static_cast<int>(v);
    else if (take_flag(a, "workers", v)) g.workers = static_cast<int>(v);
    else rest.push_back(argv[i]);
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  using benchmark::RegisterBenchmark;
  for (auto [name, house] : {std::pair{"thesis", &thesis}, std::pair{"house10k", &house10k}}) {
    RegisterBenchmark((std::string("Load/") + name + "/closed").c_str(), BM_Load, house, 0.0)
        ->Iterations(1)->UseManualTime()->Unit(benchmark::kMillisecond);
    RegisterBenchmark((std::string("Load/") + name + "/open1000").c_str(), BM_Load, house, 1000.0)
        ->Iterations(1)->UseManualTime()->Unit(benchmark::kMillisecond);
    RegisterBenchmark((std::string("FreshRoute/") + name).c_str(), BM_FreshRoute, house)
        ->Iterations(std::string(name) == "thesis" ? g.fresh_runs : std::max(1, g.fresh_runs / 5))
        ->UseManualTime()->Unit(benchmark::kMillisecond);
  }
  RegisterBenchmark("Soak", BM_Soak)->Iterations(1)->UseManualTime()->Unit(benchmark::kMillisecond);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::error_code ec;
  fs::remove_all(bench_dir(), ec);
  return 0;
}
