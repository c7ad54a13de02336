// `hestia serve`'s live events (issue #15): how long a door change takes to
// reach a client connected to GET /api/v1/events, in one run:
//
//   PutDoorToEvent   PUT /api/v1/doors/door_one (a robot token) until its
//                    event is whole on the stream; goal p99 <= 50 ms.
//   CliDoorToEvent   `hestia door open|close door_two --state S` beside the
//                    server: from the change's commit (the record's own
//                    time, wall clock) until its event is on the stream;
//                    goal <= 200 ms. The whole command (process start, facts
//                    loaded, commit, event) is reported too.
//
// The real binary on a free port with a temp state file; the client is
// cpp-httplib's, on the same 2-core machine. Latencies are the iteration
// times (manual time); p50/p99/max are counters, in milliseconds.
//
//   serve_events_bench                       (build/bench/serve_events_bench)
#include <benchmark/benchmark.h>
#include <httplib.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "serve_process.hpp"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace std::chrono_literals;
using hestia::testing::EventStream;
using hestia::testing::SseEvent;

// One server, one token and one connected stream for the whole run.
struct Service {
  fs::path dir = fs::temp_directory_path() / ("hestia_serve_events_bench_" + std::to_string(::getpid()));
  std::string state = (dir / "state.db").string();
  std::string token;
  std::unique_ptr<hestia::testing::Server> server;
  int port = 0;
  std::unique_ptr<EventStream> stream;
  std::string error;

  Service() {
    fs::create_directories(dir / "cli");
    const auto t = hestia::testing::run_program(HESTIA_BIN, {"token", "create", "bench", "--role", "robot", "--state", state},
                                                dir / "cli");
    if (t.code != 0) {
      error = "hestia token create: " + t.err;
      return;
    }
    token = t.out.substr(0, t.out.find('\n'));
    server = std::make_unique<hestia::testing::Server>(dir, std::vector<std::string>{"--state", state});
    port = server->wait_port();
    if (port == 0) {
      error = "the server did not start: " + server->err();
      return;
    }
    stream = std::make_unique<EventStream>(port, token);
    if (stream->status() != 200 || !stream->wait_text(": hestia events", 10s)) error = "no event stream";
  }
  ~Service() {
    stream.reset();
    if (server) server->stop(SIGTERM);
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  // The event with this seq, waiting up to 5 s.
  std::optional<SseEvent> event(std::int64_t seq) {
    const std::string id = std::to_string(seq);
    return stream->wait_for([&](const SseEvent& e) { return e.id == id; }, 5s);
  }
};

Service& service() {
  static Service s;
  return s;
}

double ms(std::chrono::duration<double> d) { return d.count() * 1e3; }

void percentiles(benchmark::State& state, std::vector<double> v, const std::string& prefix = "") {
  if (v.empty()) return;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))]; };
  state.counters[prefix + "p50_ms"] = at(0.50);
  state.counters[prefix + "p99_ms"] = at(0.99);
  state.counters[prefix + "max_ms"] = v.back();
}

// "2026-12-17T04:54:03.06Z" (iso_time's form) as seconds since the epoch.
double epoch_of(const std::string& iso) {
  std::tm tm{};
  double seconds = 0;
  if (std::sscanf(iso.c_str(), "%d-%d-%dT%d:%d:%lfZ", &tm.tm_year, &tm.tm_mon, &tm.tm_mday, &tm.tm_hour,
                  &tm.tm_min, &seconds) != 6)
    return 0;
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  return static_cast<double>(timegm(&tm)) + seconds;
}

void BM_PutDoorToEvent(benchmark::State& state) {
  Service& s = service();
  if (!s.error.empty()) return state.SkipWithError(s.error.c_str());
  httplib::Client client("127.0.0.1", s.port);
  client.set_bearer_token_auth(s.token.c_str());
  client.set_keep_alive(true);
  client.set_tcp_nodelay(true);
  std::vector<double> lat, answer;
  bool closed = false;
  for (auto _ : state) {
    closed = !closed;
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = client.Put("/api/v1/doors/door_one", json{{"state", closed ? "closed" : "open"}}.dump(),
                              "application/json");
    if (!r || r->status != 200) return state.SkipWithError("the PUT failed");
    answer.push_back(ms(std::chrono::steady_clock::now() - t0));
    const auto ev = s.event(json::parse(r->body)["seq"].get<std::int64_t>());
    if (!ev) return state.SkipWithError("no event within 5 s");
    lat.push_back(ms(ev->at - t0));
    state.SetIterationTime(lat.back() / 1e3);
  }
  percentiles(state, lat);
  percentiles(state, answer, "put_answer_");
}
BENCHMARK(BM_PutDoorToEvent)->Iterations(300)->UseManualTime()->Unit(benchmark::kMillisecond);

void BM_CliDoorToEvent(benchmark::State& state) {
  Service& s = service();
  if (!s.error.empty()) return state.SkipWithError(s.error.c_str());
  std::vector<double> commit, whole;
  bool closed = false;
  for (auto _ : state) {
    closed = !closed;
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = hestia::testing::run_program(
        HESTIA_BIN, {"door", closed ? "close" : "open", "door_two", "--state", s.state, "--json"}, s.dir / "cli");
    if (r.code != 0) return state.SkipWithError(("hestia door: " + r.err).c_str());
    const auto ev = s.event(json::parse(r.out)["seq"].get<std::int64_t>());
    if (!ev) return state.SkipWithError(("no event within 5 s: " + r.out + s.stream->text().substr(0, 2000)).c_str());
    const double recorded = epoch_of(json::parse(ev->data)["time"].get<std::string>());
    const double arrived = std::chrono::duration<double>(ev->wall.time_since_epoch()).count();
    commit.push_back((arrived - recorded) * 1e3);
    whole.push_back(ms(ev->at - t0));
    state.SetIterationTime(commit.back() / 1e3);
  }
  percentiles(state, commit);
  percentiles(state, whole, "command_");
}
BENCHMARK(BM_CliDoorToEvent)->Iterations(40)->UseManualTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
