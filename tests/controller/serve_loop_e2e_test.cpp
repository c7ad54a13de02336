// End-to-end tests of the controller loop inside `hestia serve` (serve/
// loop.hpp): the real server playing a task script (--sim) on a fast clock
// (--speed), watched through the real event stream and GET /api/v1/state.
#include <gtest/gtest.h>
#include <httplib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "serve_fixture.hpp"

namespace {

using namespace std::chrono_literals;
using hestia::testing::EventStream;
using hestia::testing::Server;
using hestia::testing::SseEvent;
using nlohmann::json;

// The thesis morning (08:50 to 09:10) at 100 times real time: 12 s.
const std::string kMorning = std::string(HESTIA_SCRIPTS_DIR) + "/thesis_morning.pl";
constexpr auto kWhole = 40s;  // generous: the machine is shared

class ServeLoopTest : public hestia::testing::ServeFixture {
 protected:
  json state(const std::string& token) {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(10, 0);
    c.set_bearer_token_auth(token.c_str());
    const auto r = c.Get("/api/v1/state");
    EXPECT_TRUE(r);
    if (!r) return json();
    EXPECT_EQ(r->status, 200) << r->body;
    return json::parse(r->body);
  }
  // A durable record's detail.decision (or "route" for a route record).
  static std::string what(const SseEvent& e) {
    if (e.event != "decision") return "";
    const json d = json::parse(e.data)["detail"];
    return d.value("kind", "") == "route" ? "route" : d.value("decision", "");
  }
};

// The morning plays live: the medication starts, its route is planned, the
// robot's pose streams (never faster than 5 Hz, never with an id), the
// script's door change comes through the log, and the task is done.
TEST_F(ServeLoopTest, SimPlaysTheMorningIntoTheEventStream) {
  const std::string viewer = token("tablet", "viewer");
  start({"--sim", kMorning, "--speed", "100"});
  // ?since=0: every durable record, whenever the stream connected.
  EventStream s(port_, viewer, {}, "/api/v1/events?since=0");
  ASSERT_EQ(s.status(), 200) << s.text();
  const auto done = s.wait_for(
      [](const SseEvent& e) {
        if (e.event != "decision") return false;
        const json j = json::parse(e.data);
        return j["subject"] == "medication" && j["detail"].value("decision", "") == "done";
      },
      kWhole);
  ASSERT_TRUE(done) << s.text() << server_->err();
  const std::vector<SseEvent> got = s.events();
  // The first event at or after `from` that `p` holds for, or -1.
  auto index = [&](const std::function<bool(const SseEvent&)>& p, long from = 0) -> long {
    const auto it = std::find_if(got.begin() + std::max(from, 0L), got.end(), p);
    return it == got.end() ? -1 : it - got.begin();
  };
  const long serve = index([&](const SseEvent& e) { return what(e) == "serve"; });
  const long route = index([&](const SseEvent& e) { return what(e) == "route"; });
  // The robot drives the route: poses follow it (the first pose, of the
  // robot at its dock, may come before).
  const long pose = index([](const SseEvent& e) { return e.event == "pose"; }, route);
  const long door = index([](const SseEvent& e) {
    if (e.event != "door") return false;
    const json j = json::parse(e.data);
    return j["subject"] == "door_one" && j["detail"]["state"] == "closed" && j["detail"]["source"] == "script";
  });
  const long replan = index([&](const SseEvent& e) { return what(e) == "replan"; });
  const long end = index([&](const SseEvent& e) { return what(e) == "done"; });
  ASSERT_GE(serve, 0) << s.text();
  EXPECT_LT(serve, route) << s.text();
  EXPECT_LT(route, pose) << s.text();
  EXPECT_GE(route, 0) << s.text();
  EXPECT_LT(pose, end) << s.text();
  EXPECT_GE(door, 0) << s.text();
  EXPECT_GT(replan, door) << "door_one closed on the way ahead: a re-plan follows\n" << s.text();
  EXPECT_LT(door, end);

  // Poses: transient (no id, not in the log), with a place, at most 5 Hz
  // on the wall clock (the feed's 200 ms interval; 150 ms allows for the
  // client's own scheduling).
  std::vector<SseEvent> poses;
  for (const auto& e : got)
    if (e.event == "pose") poses.push_back(e);
  ASSERT_GE(poses.size(), 5u) << s.text();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_TRUE(poses[i].id.empty()) << poses[i].data;
    const json p = json::parse(poses[i].data);
    EXPECT_TRUE(p["x"].is_number() && p["y"].is_number() && p["yaw"].is_number()) << poses[i].data;
    EXPECT_TRUE(p["time"].is_string() && p["status"].is_string()) << poses[i].data;
    if (i > 0) {
      EXPECT_GE(poses[i].at - poses[i - 1].at, 150ms) << "pose " << i;
    }
  }
  const double span = std::chrono::duration<double>(poses.back().at - poses.front().at).count();
  EXPECT_LE((poses.size() - 1) / span, 5.5) << poses.size() << " poses in " << span << " s";
  const json log = json::parse(cli({"log", "--json"}).out);
  for (const auto& r : log) EXPECT_NE(r["kind"], "pose") << r.dump();

  // GET /state shows the robot, with what it is doing.
  const json st = state(viewer);
  ASSERT_TRUE(st["robot"].is_object()) << st.dump();
  EXPECT_TRUE(st["robot"]["pose"].is_object()) << st.dump();
  EXPECT_EQ(st["robot"]["script"], kMorning);
  EXPECT_EQ(st["robot"]["speed"], 100);
  EXPECT_EQ(server_->stop(), 0) << server_->err();
}

// GET /api/v1/state: the robot's pose moves while it drives.
TEST_F(ServeLoopTest, StateShowsAPoseThatMoves) {
  const std::string viewer = token("tablet", "viewer");
  start({"--sim", kMorning, "--speed", "100"});
  EventStream s(port_, viewer, {}, "/api/v1/events");
  ASSERT_EQ(s.status(), 200);
  ASSERT_TRUE(s.wait_for([](const SseEvent& e) { return e.event == "pose"; }, kWhole)) << s.text();
  const json a = state(viewer)["robot"];
  std::this_thread::sleep_for(500ms);
  const json b = state(viewer)["robot"];
  ASSERT_TRUE(a["pose"].is_object() && b["pose"].is_object()) << a.dump() << b.dump();
  const double moved = std::hypot(b["pose"]["x"].get<double>() - a["pose"]["x"].get<double>(),
                                  b["pose"]["y"].get<double>() - a["pose"]["y"].get<double>()) +
                       std::abs(b["pose"]["yaw"].get<double>() - a["pose"]["yaw"].get<double>());
  EXPECT_GT(moved, 0.0) << a.dump() << "\n" << b.dump();
  EXPECT_TRUE(a["running"].get<bool>());
  EXPECT_NE(a["time"], b["time"]);
  EXPECT_FALSE(a["status"].get<std::string>().empty());
}

// SIGTERM ends the loop mid-run within the 2 s bound; the task under way
// is logged unfinished, and the stop is clean (exit 0).
TEST_F(ServeLoopTest, SigtermEndsTheLoopWithinTwoSeconds) {
  const std::string viewer = token("tablet", "viewer");
  start({"--sim", kMorning, "--speed", "100"});
  EventStream s(port_, viewer, {}, "/api/v1/events?since=0");
  ASSERT_TRUE(s.wait_for([&](const SseEvent& e) { return what(e) == "route"; }, kWhole)) << s.text();
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(server_->stop(SIGTERM), 0) << server_->err();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 2s);
  bool unfinished = false;
  for (const auto& r : json::parse(cli({"log", "--json"}).out))
    unfinished |= r["kind"] == "decision" && r["detail"].value("decision", "") == "unfinished";
  EXPECT_TRUE(unfinished) << "the task under way when it stopped is logged unfinished";
}

// Without --sim the loop runs the house's tasks on the real clock, the base
// at --robot; a robot node without a waypoint is refused before listening.
TEST_F(ServeLoopTest, RealClockLoopAndItsBadOptions) {
  const std::string viewer = token("tablet", "viewer");
  start({"--robot", "kitchen"});
  const json st = state(viewer);
  ASSERT_TRUE(st["robot"].is_object()) << st.dump();
  EXPECT_TRUE(st["robot"]["script"].is_null());
  EXPECT_EQ(st["robot"]["speed"], 1);
  EXPECT_EQ(server_->stop(), 0) << server_->err();

  Server bad(dir_, {"--state", state_, "--robot", "kitchn"});
  EXPECT_EQ(bad.wait_port(), 0);
  EXPECT_NE(bad.wait_exit(), 0);
  EXPECT_NE(bad.err().find("--robot kitchn"), std::string::npos) << bad.err();
  EXPECT_NE(bad.err().find("kitchen"), std::string::npos) << "a suggestion\n" << bad.err();
  Server slow(dir_, {"--state", state_, "--sim", kMorning, "--speed", "0"});
  EXPECT_EQ(slow.wait_port(), 0);
  EXPECT_NE(slow.wait_exit(), 0);
  EXPECT_NE(slow.err().find("--speed"), std::string::npos) << slow.err();
}

// The controller off: no robot in /state (the other serve tests run so).
TEST_F(ServeLoopTest, ControllerOffHasNoRobot) {
  const std::string viewer = token("tablet", "viewer");
  start({"--controller", "off"});
  EXPECT_TRUE(state(viewer)["robot"].is_null());
}

}  // namespace
