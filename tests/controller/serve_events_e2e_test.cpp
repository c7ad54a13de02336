// End-to-end tests of `hestia serve`'s live event stream (GET
// /api/v1/events, Server-Sent Events): the real server on a free port, real
// HTTP, and the real CLI changing the same state file beside it.
#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "serve_fixture.hpp"

namespace {

using hestia::testing::EventStream;
using hestia::testing::Server;
using hestia::testing::SseEvent;
using nlohmann::json;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

// Generous: what is asserted is that it arrives; how fast is
// bench/serve_events_bench.cpp's business.
constexpr auto kArrives = 10s;

class ServeEventsTest : public hestia::testing::ServeFixture {
 protected:
  std::unique_ptr<EventStream> stream(const std::string& token, httplib::Headers headers = {},
                                      const std::string& path = "/api/v1/events") {
    return std::make_unique<EventStream>(port_, token, std::move(headers), path);
  }
  httplib::Client client(const std::string& token) {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(10, 0);
    c.set_bearer_token_auth(token.c_str());
    return c;
  }
  // PUT /doors/{door}; the event log seq it answers with.
  std::int64_t put_door(const std::string& token, const std::string& door, const std::string& state) {
    const auto r = client(token).Put(("/api/v1/doors/" + door).c_str(), json{{"state", state}}.dump(),
                                     "application/json");
    EXPECT_TRUE(r);
    if (!r) return 0;
    EXPECT_EQ(r->status, 200) << r->body;
    return json::parse(r->body).value("seq", std::int64_t{0});
  }
  static std::vector<std::int64_t> ids(const std::vector<SseEvent>& events) {
    std::vector<std::int64_t> out;
    for (const auto& e : events) out.push_back(e.id.empty() ? 0 : std::stoll(e.id));
    return out;
  }
};

// A PUT's door change comes as `event: door` with the log's seq as its id
// and, as data, exactly the record `hestia log --json` prints.
TEST_F(ServeEventsTest, APutsDoorChangeArrivesWithItsSeqAndTheLogsJson) {
  const std::string robot = token("bot", "robot");
  start();
  auto s = stream(robot);
  ASSERT_EQ(s->status(), 200) << s->text();
  EXPECT_EQ(s->content_type(), "text/event-stream");
  ASSERT_TRUE(s->wait_text(": hestia events", kArrives));  // subscribed
  const std::int64_t seq = put_door(robot, "door_one", "closed");
  ASSERT_GT(seq, 0);
  const auto ev = s->wait_for([](const SseEvent&) { return true; }, kArrives);
  ASSERT_TRUE(ev) << s->text();
  EXPECT_EQ(ev->id, std::to_string(seq));
  EXPECT_EQ(ev->event, "door");
  const hestia::testing::Run log = cli({"log", "--json"});
  ASSERT_EQ(log.code, 0) << log.err;
  const json records = json::parse(log.out);
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(json::parse(ev->data), records[0]);
  EXPECT_EQ(records[0]["detail"]["source"], "token:bot");
  // Once: the server's own change is published by the same one path.
  EXPECT_FALSE(s->wait_for([](const SseEvent&) { return true; }, 300ms, 1)) << s->text();
}

// Reconnecting with Last-Event-ID: N (or ?since=N) gets exactly the
// records after N from the log, then the live ones: no gap, no duplicate.
TEST_F(ServeEventsTest, ResumeGetsExactlyTheMissedRecordsThenLiveOnes) {
  const std::string robot = token("bot", "robot");
  start();
  const std::int64_t a = put_door(robot, "door_one", "closed");
  const std::int64_t b = put_door(robot, "door_two", "closed");
  const std::int64_t c = put_door(robot, "door_one", "open");
  ASSERT_LT(a, b);
  ASSERT_LT(b, c);
  auto s = stream(robot, {{"Last-Event-ID", std::to_string(a)}});
  ASSERT_EQ(s->status(), 200);
  auto got = s->wait_count(2, kArrives);
  EXPECT_EQ(ids(got), (std::vector<std::int64_t>{b, c})) << s->text();
  const std::int64_t d = put_door(robot, "door_three", "closed");
  got = s->wait_count(3, kArrives);
  EXPECT_EQ(ids(got), (std::vector<std::int64_t>{b, c, d})) << s->text();
  EXPECT_EQ(json::parse(got[2].data)["subject"], "door_three");
  EXPECT_FALSE(s->wait_for([](const SseEvent&) { return true; }, 300ms, 3)) << s->text();

  auto since = stream(robot, {}, "/api/v1/events?since=" + std::to_string(c));
  EXPECT_EQ(ids(since->wait_count(1, kArrives)), (std::vector<std::int64_t>{d})) << since->text();
  auto all = stream(robot, {}, "/api/v1/events?since=0");
  EXPECT_EQ(ids(all->wait_count(4, kArrives)), (std::vector<std::int64_t>{a, b, c, d})) << all->text();
}

// `hestia door close` on the same state file while the server runs
// reaches its engine (GET /doors, /route) and its stream.
TEST_F(ServeEventsTest, ACliChangeReachesTheEngineAndTheStream) {
  const std::string viewer = token("tablet", "viewer");
  start();
  auto s = stream(viewer);
  ASSERT_EQ(s->status(), 200);
  ASSERT_TRUE(s->wait_text(": hestia events", kArrives));
  const hestia::testing::Run r = cli({"door", "close", "door_one"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto ev = s->wait_for([](const SseEvent& e) { return e.event == "door"; }, kArrives);
  ASSERT_TRUE(ev) << s->text();
  const json data = json::parse(ev->data);
  EXPECT_EQ(data["subject"], "door_one");
  EXPECT_EQ(data["detail"]["state"], "closed");
  EXPECT_EQ(data["detail"]["source"], "cli");
  // The event is published after the engine believes it.
  const auto doors = client(viewer).Get("/api/v1/doors");
  ASSERT_TRUE(doors);
  bool closed = false;
  const json listed = json::parse(doors->body);
  for (const auto& d : listed["doors"])
    if (d["door"] == "door_one") closed = d["state"] == "closed" && d["source"] == "cli";
  EXPECT_TRUE(closed) << doors->body;
  const auto route = client(viewer).Get("/api/v1/route?from=kitchen&to=bedroom");
  ASSERT_TRUE(route);
  EXPECT_EQ(route->status, 422) << route->body;
  EXPECT_EQ(json::parse(route->body)["blocked_by"], json::array({"door_one"}));
  // And the next one: a CLI command closing the file must not take the
  // server's view of it away (it once did, when the server opened the file
  // a second time and so lost its locks).
  ASSERT_EQ(cli({"door", "open", "door_one"}).code, 0);
  const auto again = s->wait_for([](const SseEvent& e) { return e.event == "door"; }, kArrives, 1);
  ASSERT_TRUE(again) << s->text();
  EXPECT_EQ(json::parse(again->data)["detail"]["state"], "open");
  const auto open = client(viewer).Get("/api/v1/route?from=kitchen&to=bedroom");
  ASSERT_TRUE(open);
  EXPECT_EQ(open->status, 200) << open->body;
}

TEST_F(ServeEventsTest, NoTokenIs401AndABadLastEventIdIs400) {
  const std::string viewer = token("tablet", "viewer");
  start();
  auto none = stream("");
  EXPECT_EQ(none->status(), 401);
  ASSERT_TRUE(none->wait_end(kArrives));
  EXPECT_EQ(json::parse(none->text())["error"], "unauthorized");
  auto bad = stream(viewer, {{"Last-Event-ID", "12x"}});
  EXPECT_EQ(bad->status(), 400);
  ASSERT_TRUE(bad->wait_end(kArrives));
  const json body = json::parse(bad->text());
  EXPECT_EQ(body["error"], "usage");
  EXPECT_NE(body["message"].get<std::string>().find("12x"), std::string::npos);
}

// Streams have threads of their own: with one request worker and both
// stream slots taken, requests still answer; one more stream is 503.
TEST_F(ServeEventsTest, StreamsOverTheLimitAre503AndNeverStarveRequests) {
  const std::string viewer = token("tablet", "viewer");
  start({"--workers", "1", "--max-streams", "2"});
  auto one = stream(viewer), two = stream(viewer);
  ASSERT_EQ(one->status(), 200);
  ASSERT_EQ(two->status(), 200);
  ASSERT_TRUE(two->wait_text(": hestia events", kArrives));
  auto three = stream(viewer);
  EXPECT_EQ(three->status(), 503);
  ASSERT_TRUE(three->wait_end(kArrives));
  const json body = json::parse(three->text());
  EXPECT_EQ(body["error"], "too_many_streams");
  EXPECT_EQ(body["max_streams"], 2);
  for (int i = 0; i < 5; ++i) {
    const auto r = client(viewer).Get("/api/v1/doors");
    ASSERT_TRUE(r) << "request " << i << " got no answer while two streams are open";
    EXPECT_EQ(r->status, 200);
  }
}

TEST_F(ServeEventsTest, AnIdleStreamGetsHeartbeats) {
  const std::string viewer = token("tablet", "viewer");
  start({"--heartbeat", "1"});
  auto s = stream(viewer);
  ASSERT_EQ(s->status(), 200);
  EXPECT_TRUE(s->wait_text(": heartbeat\n\n", kArrives)) << s->text();
  EXPECT_TRUE(s->events().empty());  // comments are not events
}

// SIGTERM with streams open: each ends with a last comment and the server
// exits 0 within the 2 s stop bound (not after a heartbeat or a timeout).
TEST_F(ServeEventsTest, SigtermWithOpenStreamsExits0Promptly) {
  const std::string viewer = token("tablet", "viewer");
  start();
  auto one = stream(viewer), two = stream(viewer);
  ASSERT_TRUE(one->wait_text(": hestia events", kArrives));
  ASSERT_TRUE(two->wait_text(": hestia events", kArrives));
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(server_->stop(SIGTERM), 0) << server_->err();
  const auto took = std::chrono::steady_clock::now() - t0;
  EXPECT_LT(took, 2s) << std::chrono::duration<double>(took).count() << " s";
  EXPECT_TRUE(one->wait_end(kArrives));
  EXPECT_TRUE(two->wait_end(kArrives));
  EXPECT_NE(one->text().find(": the server is stopping"), std::string::npos) << one->text();
  EXPECT_NE(server_->err().find("hestia: stopped"), std::string::npos);
}

}  // namespace
