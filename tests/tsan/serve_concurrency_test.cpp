// `hestia serve`'s concurrency in one process (issue #15): run_server on a
// thread of the test, and many clients at once on threads of their own
// (cpp-httplib's client): route queries, door PUTs, GET /state while the
// controller loop drives, open event streams, tokens made and revoked by a
// second TokenStore on the same file, the rate limiter under contention,
// and the SIGTERM stop with requests in flight.
//
// Why in process: ThreadSanitizer sees races only inside one process. The
// end-to-end tests in tests/controller start the real `hestia` as a child,
// so a TSan build of them would check the client and not the server. Here
// the server's threads (the pool, the event feed's watcher, the controller
// loop, the connection watch, the log retention, the signal watcher) and
// the clients all run under it. scripts/test.sh runs these tests in its
// ThreadSanitizer stage (docs/testing.md); they run in every other build
// too, as ordinary tests of the server under load.
#include <gtest/gtest.h>
#include <httplib.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <regex>
#include <set>
#include <streambuf>
#include <string>
#include <thread>
#include <vector>

#include "serve/server.hpp"
#include "server_text.hpp"
#include "serve/tokens.hpp"
#include "serve_process.hpp"  // EventStream: a client of GET /api/v1/events on a thread of its own

namespace {

namespace fs = std::filesystem;
namespace serve = hestia::controller::serve;
using hestia::testing::EventStream;
using hestia::testing::SseEvent;
using nlohmann::json;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

// Generous: a ThreadSanitizer build runs 5-15 times slower, on a shared machine.
constexpr auto kArrives = 60s;
constexpr const char* kMorning = HESTIA_SCRIPTS_DIR "/thesis_morning.pl";

// SIGTERM and SIGINT blocked in the test's thread before any other starts,
// so every thread inherits the mask and the process's SIGTERM waits for
// the server's sigwait, as in `hestia serve` (server.cpp).
void block_stop_signals() {
  sigset_t s;
  sigemptyset(&s);
  sigaddset(&s, SIGINT);
  sigaddset(&s, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &s, nullptr);
}

class ServeConcurrencyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    block_stop_signals();
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("hestia_tsan_" + std::to_string(::getpid()) + "_" + info->name());
    fs::create_directories(dir_);
    options_.kb.state = (dir_ / "state.db").string();
    options_.listen = "127.0.0.1:0";
    // Fewer than the default 64 + 64 threads: enough for every client
    // here to be served at once, and a quicker start under TSan.
    options_.workers = 16;
    options_.max_streams = 8;
    options_.rate_limit = "1000000/s";  // the load test is not throttled; RateLimitHoldsUnderContention is
  }
  void TearDown() override {
    if (server_.joinable()) stop();
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  // A token made as `hestia token create` makes it: in the tokens file.
  std::string token(const std::string& name, serve::Role role) {
    serve::TokenStore store(serve::TokenStore::beside(options_.kb.state));
    return store.create(name, role, 0);
  }

  // run_server on a thread; the port from its start line. `ask`: and a
  // first request answered (see below); without it, start() returns as
  // soon as the start line is out, before the server may even listen.
  void start(bool ask = true) {
    ended_ = false;
    port_ = 0;
    err_.clear();  // the start line looked for is this start's
    server_ = std::thread([this] {
      try {
        code_ = serve::run_server(options_, out_stream_, err_stream_);
      } catch (const std::exception& e) {
        err_stream_ << "run_server threw: " << e.what() << "\n";
        code_ = -1;
      }
      ended_ = true;
    });
    const std::regex url(R"(http://127\.0\.0\.1:([0-9]+))");
    for (const auto until = Clock::now() + kArrives; Clock::now() < until && !ended_;) {
      std::smatch m;
      const std::string text = err_.text();
      if (std::regex_search(text, m, url)) {
        port_ = std::stoi(m[1]);
        if (!ask) return;
        // A first request from this thread, before any client thread
        // exists: libcpp-httplib (not instrumented) compiles its response
        // line's regex as a function-local static on first use, and the
        // guard's fast path (an atomic load in its code) is invisible to
        // TSan, so two clients' first requests at once were reported as a
        // race inside the library. Made here, the threads started later
        // are ordered after it.
        const auto health = httplib::Client("127.0.0.1", port_).Get("/api/v1/health");
        ASSERT_TRUE(health && health->status == 200) << err_.text();
        return;
      }
      std::this_thread::sleep_for(10ms);
    }
    FAIL() << "no start line: " << err_.text();
  }
  // SIGTERM, as systemd or Ctrl-C stops it; its exit code.
  int stop() {
    ::kill(::getpid(), SIGTERM);
    server_.join();
    return code_;
  }

  httplib::Client client(const std::string& token) const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(30, 0);
    c.set_bearer_token_auth(token.c_str());
    return c;
  }

  fs::path dir_;
  serve::ServeOptions options_;
  hestia::testing::ServerText out_, err_;
  std::ostream out_stream_{&out_}, err_stream_{&err_};
  std::thread server_;
  std::atomic<int> code_{-1};
  std::atomic<bool> ended_{false};
  int port_ = 0;
};

std::vector<std::int64_t> door_ids(const std::vector<SseEvent>& events) {
  std::vector<std::int64_t> ids;
  for (const auto& e : events)
    if (e.event == "door") ids.push_back(std::stoll(e.id));
  return ids;
}

// Clients at once, each on its own keep-alive connection: route queries,
// doors, state (the loop's robot), the log, queries in the sandbox, door
// PUTs; four event streams open throughout. Every request is answered,
// every committed door change reaches every stream once and in order, and
// SIGTERM with requests in flight stops the server with 0 and ends the
// streams.
TEST_F(ServeConcurrencyTest, ManyClientsAndStreamsAtOnceThenSigterm) {
  const std::string viewer = token("tablet", serve::Role::Viewer);
  const std::string robot = token("bot", serve::Role::Robot);
  options_.loop.robot = "kitchen";  // the loop runs the house's tasks on the real clock
  start();
  ASSERT_GT(port_, 0);

  // One stream after the other has its first line: libcpp-httplib (not
  // instrumented) makes a static string of its chunked encoding on first
  // use, and two streams' first chunks at once were reported as a race
  // inside it (its guard's fast path is invisible to TSan, as below).
  std::vector<std::unique_ptr<EventStream>> streams;
  for (int i = 0; i < 4; ++i) {
    streams.push_back(std::make_unique<EventStream>(port_, i % 2 ? robot : viewer));
    ASSERT_EQ(streams.back()->status(kArrives), 200) << streams.back()->text();
    ASSERT_TRUE(streams.back()->wait_text(": hestia events", kArrives)) << streams.back()->text();
  }

  constexpr int kClients = 6, kRequests = 30;
  std::mutex mu;
  std::vector<std::int64_t> seqs;        // of every PUT that got a 2xx
  std::vector<std::string> failures;     // what was not as expected
  std::vector<std::thread> clients;
  for (int c = 0; c < kClients; ++c)
    clients.emplace_back([&, c] {
      httplib::Client reader = client(viewer), writer = client(robot);
      auto fail = [&](const std::string& what) {
        std::lock_guard lock(mu);
        failures.push_back("client " + std::to_string(c) + ": " + what);
      };
      for (int i = 0; i < kRequests; ++i) {
        std::set<int> ok{200};
        httplib::Result r = [&] {
          switch ((c + i) % 7) {
            case 0: {
              const std::string door = c % 2 ? "door_one" : "door_two";
              auto put = writer.Put(("/api/v1/doors/" + door).c_str(),
                                    json{{"state", i % 2 ? "open" : "closed"}, {"source", "tsan"}}.dump(),
                                    "application/json");
              if (put && put->status == 200) {
                std::lock_guard lock(mu);
                seqs.push_back(json::parse(put->body).at("seq").get<std::int64_t>());
              }
              return put;
            }
            case 1:
            case 2:
              ok = {200, 422};  // 422: a client just closed the door on the way
              return reader.Get("/api/v1/route?from=kitchen&to=bedroom");
            case 3: return reader.Get("/api/v1/doors");
            case 4: return reader.Get("/api/v1/state");
            case 5: return reader.Get("/api/v1/log?limit=5");
            default:
              // 503 time_limit_exceeded: the sandbox's fixed 2 s is wall
              // time, which a TSan build on a loaded machine can run over.
              ok = {200, 503};
              return reader.Post("/api/v1/query", R"j({"goal":"door(D)"})j", "application/json");
          }
        }();
        if (!r)
          fail("request " + std::to_string(i) + ": " + httplib::to_string(r.error()));
        else if (!ok.count(r->status))
          fail("request " + std::to_string(i) + ": " + std::to_string(r->status) + " " + r->body);
      }
    });
  for (auto& t : clients) t.join();
  EXPECT_TRUE(failures.empty()) << ::testing::PrintToString(failures);
  ASSERT_FALSE(seqs.empty());

  // Every stream has every committed change, in seq order, once.
  std::sort(seqs.begin(), seqs.end());
  for (auto& s : streams) {
    std::vector<std::int64_t> got;
    for (const auto until = Clock::now() + kArrives; Clock::now() < until;) {
      got = door_ids(s->events());
      if (got.size() >= seqs.size()) break;
      std::this_thread::sleep_for(20ms);
    }
    EXPECT_EQ(got, seqs) << s->text();
  }

  // SIGTERM while two clients keep asking: those in flight are answered,
  // the rest find the server gone; it exits 0 and ends the streams.
  std::atomic<bool> asked{false};
  std::atomic<int> answered{0};
  std::vector<std::thread> busy;
  for (int c = 0; c < 2; ++c)
    busy.emplace_back([&] {
      httplib::Client reader = client(viewer);
      while (!ended_) {
        const auto r = reader.Get("/api/v1/route?from=kitchen&to=bedroom");
        asked = true;
        if (!r) break;  // the server stopped taking requests
        if (r->status != 200 && r->status != 422) {
          std::lock_guard lock(mu);
          failures.push_back("in flight: " + std::to_string(r->status) + " " + r->body);
        }
        ++answered;
      }
    });
  while (!asked) std::this_thread::sleep_for(1ms);
  EXPECT_EQ(stop(), 0) << err_.text();
  for (auto& t : busy) t.join();
  EXPECT_GT(answered.load(), 0);
  EXPECT_TRUE(failures.empty()) << ::testing::PrintToString(failures);
  for (auto& s : streams) EXPECT_TRUE(s->wait_end(kArrives)) << s->text();
  EXPECT_NE(err_.text().find("stopped"), std::string::npos) << err_.text();
}

// The controller loop plays the thesis morning fast while clients read
// /state (the loop's robot, from another thread) and a stream watches: the
// medication is done, and every answer was whole.
TEST_F(ServeConcurrencyTest, TheLoopDrivesWhileClientsReadItsState) {
  const std::string viewer = token("tablet", serve::Role::Viewer);
  options_.loop.script = kMorning;
  options_.loop.speed = 100;
  start();
  ASSERT_GT(port_, 0);
  EventStream s(port_, viewer, {}, "/api/v1/events?since=0");
  ASSERT_EQ(s.status(kArrives), 200) << s.text();
  std::atomic<bool> done{false};
  std::atomic<int> poses{0}, bad{0};
  std::vector<std::thread> readers;
  for (int c = 0; c < 3; ++c)
    readers.emplace_back([&] {
      httplib::Client reader = client(viewer);
      while (!done) {
        const auto r = reader.Get("/api/v1/state");
        if (!r || r->status != 200) {
          ++bad;
          break;
        }
        if (json::parse(r->body)["robot"].is_object()) ++poses;
      }
    });
  const auto finished = s.wait_for(
      [](const SseEvent& e) {
        if (e.event != "decision") return false;
        const json j = json::parse(e.data);
        return j["subject"] == "medication" && j["detail"].value("decision", "") == "done";
      },
      kArrives);
  done = true;
  for (auto& t : readers) t.join();
  EXPECT_TRUE(finished) << s.text() << err_.text();
  EXPECT_EQ(bad.load(), 0);
  EXPECT_GT(poses.load(), 0);
  EXPECT_EQ(stop(), 0) << err_.text();
}

// Tokens made and revoked by a second TokenStore on the same file (as
// `hestia token` does from another process) while clients use them; the
// rate limiter's buckets taken from many threads at once: of the requests
// of one token, exactly its burst plus what its rate refilled get through.
TEST_F(ServeConcurrencyTest, TokensChangeAndTheRateLimitHoldsUnderContention) {
  const std::string viewer = token("tablet", serve::Role::Viewer);
  options_.rate_limit = "1/s";
  options_.rate_burst = 8;
  start();
  ASSERT_GT(port_, 0);

  constexpr int kThreads = 4, kEach = 10;
  std::atomic<int> passed{0}, limited{0}, other{0};
  std::atomic<bool> late{false};  // a token made while the others ask
  const auto began = Clock::now();
  std::vector<std::thread> threads;
  for (int c = 0; c < kThreads; ++c)
    threads.emplace_back([&] {
      httplib::Client reader = client(viewer);
      for (int i = 0; i < kEach; ++i) {
        const auto r = reader.Get("/api/v1/doors");
        if (r && r->status == 200)
          ++passed;
        else if (r && r->status == 429 && r->has_header("Retry-After"))
          ++limited;
        else
          ++other;
      }
    });
  threads.emplace_back([&] {
    serve::TokenStore store(serve::TokenStore::beside(options_.kb.state));
    for (int i = 0; i < 5; ++i) {
      const std::string name = "visitor" + std::to_string(i);
      const std::string t = store.create(name, serve::Role::Viewer, 0);
      const auto before = client(t).Get("/api/v1/doors");
      store.revoke(name);
      const auto after = client(t).Get("/api/v1/doors");
      if (!before || before->status != 200 || !after || after->status != 401) late = true;
    }
  });
  for (auto& t : threads) t.join();
  const double elapsed = std::chrono::duration<double>(Clock::now() - began).count();
  EXPECT_FALSE(late) << "a token made (or revoked) while the server ran was not taken (or refused) at once";
  EXPECT_EQ(other.load(), 0);
  EXPECT_EQ(passed + limited, kThreads * kEach);
  // The burst, plus at most one a second since the first took from it.
  EXPECT_GE(passed.load(), 8);
  EXPECT_LE(passed.load(), 8 + static_cast<int>(std::ceil(elapsed)) + 1) << elapsed << " s";
  EXPECT_EQ(stop(), 0) << err_.text();
}

// SIGTERM the moment the start line is out, while the server's main
// thread starts the feed, the loop and listening, and its signal thread
// waits for httplib to be running before it may stop it: each time it
// stops cleanly with 0, and the next start on the same state file is
// not refused (the lock went with the last).
TEST_F(ServeConcurrencyTest, SigtermRightAfterTheStartLineStopsCleanly) {
  options_.loop.robot = "kitchen";
  for (int i = 0; i < 3; ++i) {
    start(/*ask=*/false);
    ASSERT_GT(port_, 0);
    EXPECT_EQ(stop(), 0) << err_.text();
  }
  start();
  ASSERT_GT(port_, 0);
  EXPECT_EQ(stop(), 0) << err_.text();
}

// The event log's retention prunes (every second, to 2 KiB) while robots
// change doors and streams resume from the start of the log (read from
// the store page by page as the pruning deletes): every change is
// committed, each stream's ids only grow, none comes twice, and what a
// stream missed to the pruning it is told of (a gap) instead.
TEST_F(ServeConcurrencyTest, RetentionPrunesWhileDoorsChangeAndStreamsResume) {
  const std::string robot = token("bot", serve::Role::Robot);
  options_.log_max_size = "2KiB";
  options_.log_prune_every_s = 1;
  options_.controller = false;  // only the doors write to the log
  start();
  ASSERT_GT(port_, 0);
  std::atomic<int> committed{0}, refused{0}, sent{0};
  std::atomic<std::int64_t> last_seq{0};
  std::vector<std::unique_ptr<EventStream>> streams;
  std::vector<std::thread> writers;
  // 25 changes each at least, and on until the log has been pruned while
  // they write (once a second): under TSan and a loaded machine 25 could
  // all land before the first prune (CI, 2026-12-25). At most 400 each.
  const auto pruned = [&] { return err_.text().find("pruned ") != std::string::npos; };
  for (int c = 0; c < 3; ++c)
    writers.emplace_back([&, c] {
      httplib::Client bot = client(robot);
      const std::string door = c == 0 ? "door_one" : c == 1 ? "door_two" : "door_four";
      for (int i = 0; i < 400 && (i < 25 || !pruned()); ++i) {
        ++sent;
        const auto r = bot.Put(("/api/v1/doors/" + door).c_str(), json{{"state", i % 2 ? "open" : "closed"}}.dump(),
                               "application/json");
        if (!r || r->status != 200) {
          ++refused;
          continue;
        }
        ++committed;
        const std::int64_t seq = json::parse(r->body).at("seq").get<std::int64_t>();
        for (std::int64_t was = last_seq; seq > was && !last_seq.compare_exchange_weak(was, seq);) {
        }
        std::this_thread::sleep_for(20ms);  // spread over a few prunes
      }
    });
  for (int k = 0; k < 3; ++k) {  // resumed from the start while the others write and the log is pruned
    std::this_thread::sleep_for(400ms);
    streams.push_back(std::make_unique<EventStream>(port_, robot, httplib::Headers{}, "/api/v1/events?since=0"));
    // Its first chunk before the next stream's (see ManyClients... above).
    ASSERT_TRUE(streams.back()->wait_text(": hestia events", kArrives)) << streams.back()->text();
  }
  for (auto& t : writers) t.join();
  EXPECT_EQ(refused.load(), 0);
  EXPECT_GE(committed.load(), 75);
  EXPECT_EQ(committed.load(), sent.load());
  EXPECT_TRUE(pruned()) << err_.text();
  for (auto& s : streams) {
    ASSERT_EQ(s->status(kArrives), 200) << s->text();
    const auto last = s->wait_for([&](const SseEvent& e) { return e.id == std::to_string(last_seq.load()); }, kArrives);
    EXPECT_TRUE(last) << s->text();
    std::int64_t previous = 0;
    for (const auto& e : s->events()) {
      if (e.id.empty()) continue;  // a gap, a pose: no id
      EXPECT_GT(std::stoll(e.id), previous) << s->text();
      previous = std::stoll(e.id);
    }
  }
  EXPECT_EQ(stop(), 0) << err_.text();
  EXPECT_NE(err_.text().find("pruned "), std::string::npos) << err_.text();
}

// The house replaced (PUT /facts: checked, renamed, reloaded) while
// clients ask routes and queries, check facts, post and delete hazards:
// every answer is whole and of the house before or after an edit, never
// an error; the last edit is what the engine knows. (POST /tests is not
// here: it runs `hestia test` as a child of /proc/self/exe, which in this
// process is the test binary, and a child is outside TSan's view anyway.)
TEST_F(ServeConcurrencyTest, TheHouseIsReplacedWhileClientsAsk) {
  fs::create_directories(dir_ / "house");
  for (const char* f : {"thesis_house.pl", "thesis_house.plt"})
    fs::copy_file(fs::path(HESTIA_FACTS_DIR) / f, dir_ / "house" / f);
  options_.kb.facts = {(dir_ / "house").string()};
  const std::string viewer = token("tablet", serve::Role::Viewer);
  const std::string robot = token("bot", serve::Role::Robot);
  const std::string carer = token("nurse", serve::Role::Caretaker);
  start();
  ASSERT_GT(port_, 0);
  const std::string old_text = [&] {
    std::ifstream in(dir_ / "house" / "thesis_house.pl");
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  const std::string new_text = old_text + "\nroom(pantry).\nconnection(kitchen, pantry, east, 100).\n";

  std::mutex mu;
  std::vector<std::string> failures;
  auto expect = [&](const httplib::Result& r, std::set<int> ok, const std::string& what) {
    if (r && ok.count(r->status)) return;
    std::lock_guard lock(mu);
    failures.push_back(what + ": " + (r ? std::to_string(r->status) + " " + r->body : httplib::to_string(r.error())));
  };
  std::atomic<bool> edited{false};
  std::vector<std::thread> threads;
  threads.emplace_back([&] {  // the caretaker edits the house four times
    httplib::Client c = client(carer);
    for (int i = 0; i < 4; ++i)
      expect(c.Put("/api/v1/facts/thesis_house.pl", i % 2 ? old_text : new_text, "text/plain"), {200}, "PUT facts");
    edited = true;
  });
  for (int k = 0; k < 2; ++k)
    threads.emplace_back([&, k] {  // readers, until the edits are done
      httplib::Client c = client(viewer);
      for (int i = 0; !edited || i < 8; ++i) {
        switch ((k + i) % 6) {
          case 0: expect(c.Get("/api/v1/route?from=kitchen&to=bedroom"), {200}, "route"); break;
          case 1:  // 503: the sandbox's 2 s of wall time (see above)
            expect(c.Post("/api/v1/query", R"j({"goal":"room(R)"})j", "application/json"), {200, 503}, "query");
            break;
          case 2: expect(c.Get("/api/v1/waypoints?from=kitchen&to=bedroom"), {200}, "waypoints"); break;
          case 3: expect(c.Get("/api/v1/tasks"), {200}, "tasks"); break;
          case 4: expect(c.Get("/api/v1/people"), {200}, "people"); break;
          default:
            expect(c.Post("/api/v1/facts/check", "room(attic).\n", "text/plain"), {200}, "facts/check");
            break;
        }
      }
    });
  threads.emplace_back([&] {  // the robot sees boxes, the caretaker clears them
    httplib::Client bot = client(robot), nurse = client(carer);
    for (int i = 0; i < 4; ++i) {
      const std::string id = "box_" + std::to_string(i);
      expect(bot.Post("/api/v1/hazards",
                      json{{"id", id}, {"kind", "obstacle"}, {"room", "corridor"}, {"shape", "circle"},
                           {"center", {3, 0}}, {"radius", 0.2}}
                          .dump(),
                      "application/json"),
             {201}, "POST hazard " + id);
      expect(bot.Get("/api/v1/hazards"), {200}, "hazards");
      expect(nurse.Delete(("/api/v1/hazards/" + id).c_str()), {200}, "DELETE hazard " + id);
    }
  });
  for (auto& t : threads) t.join();
  EXPECT_TRUE(failures.empty()) << ::testing::PrintToString(failures);
  // The last edit put the old text back: no pantry.
  const auto last = client(viewer).Post("/api/v1/query", R"j({"goal":"room(pantry)"})j", "application/json");
  ASSERT_TRUE(last);
  EXPECT_EQ(last->status, 200);
  EXPECT_EQ(json::parse(last->body), json::array()) << last->body;
  EXPECT_EQ(stop(), 0) << err_.text();
}

}  // namespace
