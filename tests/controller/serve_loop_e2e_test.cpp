// End-to-end tests of the controller loop inside `hestia serve` (serve/
// loop.hpp): the real server playing a task script (--sim) on a fast clock
// (--speed), watched through the real event stream and GET /api/v1/state.
#include <gtest/gtest.h>
#include <httplib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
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
  static json detail(const SseEvent& e) { return json::parse(e.data)["detail"]; }
  // A script of its own in the test's folder: the robot in the kitchen, Ana
  // in the bedroom at the far end of the house (kitchen > door_one > ... >
  // door_four > bedroom, 13.5 m and two turns: some 30 s at 0.5 m/s), and
  // `tasks` (default: the house's medication, due at once by its reminder).
  std::string far_script(const std::string& tasks = "tasks(house).") {
    const std::string file = (dir_ / "far.pl").string();
    std::ofstream(file) << "title(\"to ana in the bedroom\").\n"
                           "start(date(2026, 12, 13), 8:55).\n"
                           "robot(kitchen).\n"
                           "run_for(30).\n"
                        << tasks << "\n"
                        << "at(8:55, person_seen(ana, bedroom)).\n";
    return file;
  }
  // Waits for the first route record of the run (the robot sets off).
  std::optional<SseEvent> route_planned(EventStream& s) {
    return s.wait_for([](const SseEvent& e) { return what(e) == "route"; }, kWhole);
  }
  // The first decision `kind` at or after position `from` that `p` holds
  // for, waiting for it; its position in the stream's events, or -1.
  long wait_decision(EventStream& s, const std::string& kind, const std::function<bool(const json&)>& p,
                     std::size_t from = 0) {
    const auto e = s.wait_for([&](const SseEvent& ev) { return what(ev) == kind && p(detail(ev)); }, kWhole, from);
    if (!e) return -1;
    const auto got = s.events();
    for (std::size_t i = from; i < got.size(); ++i)
      if (got[i].id == e->id) return static_cast<long>(i);
    return -1;
  }
  static bool mentions(const json& d, const std::string& field, const std::string& word) {
    return d.value(field, "").find(word) != std::string::npos;
  }
  static bool blocked_by(const json& d, const std::string& door) {
    const json doors = d["blocked"].value("doors", json::array());
    return std::find(doors.begin(), doors.end(), door) != doors.end();
  }
  int put_door(const std::string& token, const std::string& door, const std::string& state) {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(10, 0);
    c.set_bearer_token_auth(token.c_str());
    const auto r = c.Put(("/api/v1/doors/" + door).c_str(), json{{"state", state}}.dump(), "application/json");
    return r ? r->status : 0;
  }
  // The decisions in the durable log (`hestia log --json`), as "decision"
  // or "route" (what()'s words).
  std::vector<std::string> logged_decisions() {
    std::vector<std::string> out;
    for (const auto& r : json::parse(cli({"log", "--json"}).out))
      if (r["kind"] == "decision")
        out.push_back(r["detail"].value("kind", "") == "route" ? "route" : r["detail"].value("decision", ""));
    return out;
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

// A PUT closing a door on the route being driven: the loop re-plans (a
// `replan` decision naming the door), and as the thesis house has no other
// way to the bedroom, waits (`wait`, blocked by that door); opening it
// again re-plans onto a route through it. The reactions of `hestia run`
// to its script's door events, for a change made over the API.
TEST_F(ServeLoopTest, PutDoorClosedOnTheRouteReplans) {
  const std::string viewer = token("tablet", "viewer");
  const std::string robot = token("robot", "robot");
  start({"--sim", far_script(), "--speed", "5"});
  EventStream s(port_, viewer, {}, "/api/v1/events?since=0");
  const auto route = route_planned(s);
  ASSERT_TRUE(route) << s.text() << server_->err();
  const json first = detail(*route);
  ASSERT_NE(std::find(first["path"].begin(), first["path"].end(), "door_four"), first["path"].end()) << first.dump();
  ASSERT_EQ(put_door(robot, "door_four", "closed"), 200);
  const long replan = wait_decision(s, "replan", [](const json& d) { return mentions(d, "why", "door_four closed"); });
  ASSERT_GE(replan, 0) << "a PUT closing door_four ahead makes the loop re-plan\n" << s.text() << server_->err();
  const long wait = wait_decision(s, "wait", [](const json& d) { return blocked_by(d, "door_four"); }, replan);
  ASSERT_GT(wait, replan) << "no other way: the task waits, blocked by door_four\n" << s.text();
  EXPECT_NE(json::parse(s.events()[wait].data)["detail"]["message"].get<std::string>().find("please open door_four"),
            std::string::npos)
      << s.events()[wait].data;

  ASSERT_EQ(put_door(robot, "door_four", "open"), 200);
  const long again = wait_decision(s, "replan", [](const json& d) { return mentions(d, "why", "door_four opened"); }, wait);
  ASSERT_GT(again, wait) << s.text();
  const auto next = s.wait_for([](const SseEvent& e) { return what(e) == "route"; }, kWhole, again);
  ASSERT_TRUE(next) << "the re-plan's new route follows it\n" << s.text();
  const json path = detail(*next)["path"];
  EXPECT_NE(std::find(path.begin(), path.end(), "door_four"), path.end()) << next->data;
  EXPECT_EQ(detail(*next)["to"], "bedroom") << next->data;

  // The same decisions are in the durable log.
  const auto logged = logged_decisions();
  for (const char* w : {"serve", "replan", "wait"})
    EXPECT_NE(std::find(logged.begin(), logged.end(), w), logged.end()) << w;
  EXPECT_EQ(server_->stop(), 0) << server_->err();
}

// `hestia door close` on the same state file while the server drives: the
// server's watcher syncs it into the engine and the loop re-plans as for a
// PUT. The script's own one-minute task then ends while it waits: started
// (`serve`) and `missed` are on the event stream and in the log.
TEST_F(ServeLoopTest, CliDoorCloseOnTheRouteReplansAndTheTaskIsMissed) {
  const std::string viewer = token("tablet", "viewer");
  start({"--sim", far_script("task(pills, ana, medication, kitchen, daily(8:55)).\ntask_duration(pills, 1)."),
         "--speed", "5"});
  EventStream s(port_, viewer, {}, "/api/v1/events?since=0");
  ASSERT_TRUE(route_planned(s)) << s.text() << server_->err();
  const auto r = cli({"door", "close", "door_four"});
  ASSERT_EQ(r.code, 0) << r.err;
  const long replan = wait_decision(s, "replan", [](const json& d) { return mentions(d, "why", "door_four closed"); });
  ASSERT_GE(replan, 0) << "a CLI change reaches the loop as a PUT does\n" << s.text() << server_->err();
  const long wait = wait_decision(s, "wait", [](const json& d) { return blocked_by(d, "door_four"); }, replan);
  ASSERT_GT(wait, replan) << s.text();
  const long missed = wait_decision(s, "missed", [](const json&) { return true; }, wait);
  ASSERT_GT(missed, wait) << "the one-minute task ends while the robot waits\n" << s.text();
  EXPECT_EQ(json::parse(s.events()[missed].data)["subject"], "pills");
  const long serve = wait_decision(s, "serve", [](const json&) { return true; });
  EXPECT_GE(serve, 0);
  EXPECT_LT(serve, replan);
  const auto logged = logged_decisions();
  for (const char* w : {"serve", "replan", "wait", "missed"})
    EXPECT_NE(std::find(logged.begin(), logged.end(), w), logged.end()) << w;
  EXPECT_EQ(server_->stop(), 0) << server_->err();
}

// A hazard posted on the route ahead (a spill, which the rules avoid, in
// the corridor, which no way bypasses): a re-plan naming it, then a wait
// for it to be cleared; deleting it re-plans onto the route again.
TEST_F(ServeLoopTest, PostedHazardOnTheRouteReplans) {
  const std::string viewer = token("tablet", "viewer");
  const std::string caretaker = token("carer", "caretaker");
  start({"--sim", far_script(), "--speed", "5"});
  EventStream s(port_, viewer, {}, "/api/v1/events?since=0");
  ASSERT_TRUE(route_planned(s)) << s.text() << server_->err();
  httplib::Client c("127.0.0.1", port_);
  c.set_read_timeout(10, 0);
  c.set_bearer_token_auth(caretaker.c_str());
  const auto r = c.Post("/api/v1/hazards",
                        R"({"id":"wet","kind":"spill","room":"corridor","shape":"circle","center":[3.8,0.0],"radius":0.4})",
                        "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  const long replan = wait_decision(s, "replan", [](const json& d) { return mentions(d, "why", "hazard wet (spill) in corridor"); });
  ASSERT_GE(replan, 0) << s.text() << server_->err();
  const long wait = wait_decision(s, "wait", [](const json& d) { return d["blocked"].contains("hazards"); }, replan);
  ASSERT_GT(wait, replan) << s.text();
  const auto del = c.Delete("/api/v1/hazards/wet");
  ASSERT_TRUE(del);
  ASSERT_EQ(del->status, 200) << del->body;
  const long again = wait_decision(s, "replan", [](const json& d) { return mentions(d, "why", "hazard wet cleared"); }, wait);
  ASSERT_GT(again, wait) << s.text();
  EXPECT_TRUE(s.wait_for([](const SseEvent& e) { return what(e) == "route"; }, kWhole, again)) << s.text();
  EXPECT_EQ(server_->stop(), 0) << server_->err();
}

// The controller off: no robot in /state (the other serve tests run so).
TEST_F(ServeLoopTest, ControllerOffHasNoRobot) {
  const std::string viewer = token("tablet", "viewer");
  start({"--controller", "off"});
  EXPECT_TRUE(state(viewer)["robot"].is_null());
}

}  // namespace
