// The controller's parts in-process: the simulated base's kinematics,
// localization, the clocks, and the loop itself on the real embedded
// engine with a real state file (decisions in the event log).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "hestia/controller/clock.hpp"
#include "hestia/controller/localization.hpp"
#include "hestia/controller/route.hpp"
#include "hestia/controller/scheduler.hpp"
#include "hestia/controller/script.hpp"
#include "hestia/controller/sim_base.hpp"
#include "hestia/kb/knowledge_base.hpp"

namespace hestia::controller {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;

// --- SimBase ------------------------------------------------------------

TEST(SimBase, DrivesStraightAtItsSpeed) {
  SimBase b({0, 0, 0}, {0.5, 1.0});
  b.follow({{"a", {1.0, 0, 0}}});
  EXPECT_TRUE(b.step(1.0).empty());
  EXPECT_NEAR(b.pose().x, 0.5, 1e-12);
  const auto r = b.step(1.0);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].node, "a");
  EXPECT_TRUE(b.idle());
  EXPECT_NEAR(b.odometer(), 1.0, 1e-12);
}

TEST(SimBase, TurnsInPlaceFirstThenFacesTheLastYaw) {
  SimBase b({0, 0, 0}, {1.0, 1.0});
  b.follow({{"up", {0, 1.0, kPi}}});
  b.step(kPi / 2 - 0.01);  // still turning: no motion
  EXPECT_NEAR(b.pose().x, 0, 1e-12);
  EXPECT_NEAR(b.pose().y, 0, 1e-12);
  b.step(0.01 + 1.0);  // turned, then drove 1 m
  EXPECT_NEAR(b.pose().y, 1.0, 1e-12);
  EXPECT_FALSE(b.idle()) << "it still turns to the waypoint's own yaw";
  const auto r = b.step(kPi / 2);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_NEAR(b.pose().yaw, kPi, 1e-9);
}

TEST(SimBase, PassesSeveralWaypointsInOneStepInOrder) {
  SimBase b({0, 0, 0}, {1.0, 1.0});
  b.follow({{"a", {1, 0, 0}}, {"b", {2, 0, 0}}, {"c", {3, 0, 0}}});
  const auto r = b.step(2.5);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].node, "a");
  EXPECT_EQ(r[1].node, "b");
  EXPECT_NEAR(b.pose().x, 2.5, 1e-12);
  EXPECT_EQ(b.remaining().size(), 1u);
}

TEST(SimBase, ShortTurnDirection) {
  SimBase b({0, 0, 0.9 * kPi}, {1.0, 1.0});
  b.follow({{"a", {-1, -0.2, 0}}});  // heading about -0.94 pi: turn through pi, not back
  b.step(0.05);
  EXPECT_GT(b.pose().yaw, 0.9 * kPi);
}

TEST(SimBase, RefusesBadConfigAndSteps) {
  EXPECT_THROW(SimBase({0, 0, 0}, {0.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(SimBase({0, 0, 0}, {1.0, std::nan("")}), std::invalid_argument);
  SimBase b({0, 0, 0}, {1.0, 1.0});
  EXPECT_THROW(b.step(-1), std::invalid_argument);
  EXPECT_NO_THROW(b.step(0));
}

TEST(SimBase, WrapAngle) {
  EXPECT_NEAR(wrap_angle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi / 2 + 4 * kPi), -kPi / 2, 1e-12);
}

// --- localization -----------------------------------------------------------

const std::vector<Region> kRegions = {
    {"kitchen", {{-4, -2.5}, {0, -2.5}, {0, 2.5}, {-4, 2.5}}},
    {"corridor", {{0, -1}, {10.5, -1}, {10.5, 1}, {0, 1}}},
    // An L-shaped room: concave.
    {"hall", {{20, 0}, {24, 0}, {24, 1}, {21, 1}, {21, 4}, {20, 4}}},
};
const std::vector<NodePoint> kWaypoints = {
    {"kitchen", {-2, 0}}, {"door_one", {0, 0}}, {"corridor", {3.8, 0}}, {"hall", {20.5, 0.5}}};

TEST(Localize, OnAWaypointFirst) {
  const Location l = localize({0.01, 0.0, 0}, kRegions, kWaypoints);
  EXPECT_EQ(l.node, "door_one");
  EXPECT_EQ(l.how, Location::How::AtWaypoint);
}

TEST(Localize, RoomWhoseRegionContainsThePose) {
  const Location l = localize({-3.0, 1.0, 0}, kRegions, kWaypoints);
  EXPECT_EQ(l.node, "kitchen");
  EXPECT_EQ(l.how, Location::How::InRegion);
  EXPECT_EQ(localize({7.0, 0.5, 0}, kRegions, kWaypoints).node, "corridor");
}

TEST(Localize, SharedBorderGoesToTheFirstName) {
  // x = 0 is the border of kitchen and corridor.
  const Location l = localize({0.0, 0.7, 0}, kRegions, kWaypoints);
  EXPECT_EQ(l.node, "corridor");
  EXPECT_EQ(l.how, Location::How::InRegion);
}

TEST(Localize, ConcaveRegion) {
  EXPECT_EQ(localize({20.5, 3.5, 0}, kRegions, kWaypoints).node, "hall");
  const Location outside = localize({23, 3, 0}, kRegions, kWaypoints);  // in the L's notch
  EXPECT_EQ(outside.how, Location::How::Nearest);
  EXPECT_EQ(outside.node, "hall");
}

TEST(Localize, NearestWaypointOutsideEveryRegion) {
  const Location l = localize({5.0, 3.0, 0}, kRegions, kWaypoints);
  EXPECT_EQ(l.node, "corridor");
  EXPECT_EQ(l.how, Location::How::Nearest);
  EXPECT_NEAR(l.distance, std::hypot(1.2, 3.0), 1e-12);
  EXPECT_EQ(describe(l), "corridor (the nearest waypoint, 3.23 m away)");
}

TEST(Localize, NothingKnown) {
  const Location l = localize({0, 0, 0}, {}, {});
  EXPECT_EQ(l.how, Location::How::None);
  EXPECT_EQ(l.node, "");
}

TEST(Clock, SimulatedClockJumpsAndNeverGoesBack) {
  SimClock c(100);
  c.sleep_until(160.5);
  EXPECT_EQ(c.now(), 160.5);
  c.sleep_until(10);
  EXPECT_EQ(c.now(), 160.5);
  RealClock r;
  EXPECT_GT(r.now(), 1.7e9);
}

// The one form of a time in JSON: whole seconds without a fraction, a
// fraction to the millisecond only when there is one.
TEST(Clock, IsoTimeHasAFractionOnlyWhenTheTimeHasOne) {
  constexpr double kNine = 1797411600.0;  // 2026-12-16T09:00:00Z
  EXPECT_EQ(iso_time(kNine), "2026-12-16T09:00:00Z");
  EXPECT_EQ(iso_time(kNine + 0.5), "2026-12-16T09:00:00.5Z");
  EXPECT_EQ(iso_time(kNine + 0.125), "2026-12-16T09:00:00.125Z");
  EXPECT_EQ(iso_time(kNine + 0.9996), "2026-12-16T09:00:01Z");  // rounds to the millisecond, carries
  EXPECT_EQ(iso_time(kNine + 0.0004), "2026-12-16T09:00:00Z");
  EXPECT_EQ(iso_time(0), "1970-01-01T00:00:00Z");
  EXPECT_EQ(iso_time(std::nan("")), "?");
}

// A house's local time (the timelines of hestia run): the clock shifted by
// the zone's offset, ISO with the offset instead of the Z.
TEST(Clock, LocalTimeCarriesTheZonesOffset) {
  constexpr double kNine = 1797411600.0;  // 2026-12-16T09:00:00Z
  EXPECT_EQ(iso_time(kNine, 3600), "2026-12-16T10:00:00+01:00");
  EXPECT_EQ(iso_time(kNine + 0.5, 3600), "2026-12-16T10:00:00.5+01:00");
  EXPECT_EQ(iso_time(kNine, -(9 * 3600 + 30 * 60)), "2026-12-15T23:30:00-09:30");
  EXPECT_EQ(iso_time(kNine, 0), iso_time(kNine));
  EXPECT_EQ(clock_text(kNine, 3600), "10:00:00");
  EXPECT_EQ(clock_text(kNine, -3600), "08:00:00");
  EXPECT_EQ(clock_text(kNine), "09:00:00");
}

// --- the loop on the real engine ------------------------------------------------

class Collect : public TimelineSink {
 public:
  void entry(const TimelineEntry& e) override { entries.push_back(e); }
  void tick(double now, const std::string&) override {
    EXPECT_GE(now, last_tick);
    last_tick = now;
    ++ticks;
  }
  std::vector<TimelineEntry> entries;
  double last_tick = 0;
  int ticks = 0;
};

class Loop : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hestia_loop_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& text) {
    const fs::path p = dir_ / "script.pl";
    std::ofstream(p) << text;
    return p;
  }
  fs::path dir_;
};

// The one route object: the rules' breakdown, as every command prints it.
TEST_F(Loop, RouteJsonBreaksTheCostDown) {
  kb::KnowledgeBase kb({{}, dir_ / "state.db", false});
  auto plain = kb::api::route(kb.engine(), "kitchen", "bedroom");
  ASSERT_TRUE(plain);
  EXPECT_EQ(route_json("kitchen", "bedroom", *plain).dump(),
            R"({"from":"kitchen","to":"bedroom","path":["kitchen","door_one","interior_corridor_one","corridor",)"
            R"("interior_corridor_two","interior_corridor_three","door_four","bedroom"],"actions":["cd","cd","fc","fc",)"
            R"("fc","cd","cd"],"directions":["east","east","east","east","east","south","south"],"cost":700,)"
            R"("distance":700,"penalties":[]})");
  EXPECT_EQ(route_cost_text("kitchen", *plain), "cost 700");

  kb.set_door_state("door_four", "unknown", "test", 1.0);
  kb.add_hazard({"basket", "obstacle", "corridor", hestia::kb::hazard::Circle{3.0, 0.0, 0.3}, 1.0, "test", 1.0});
  auto r = kb::api::route(kb.engine(), "kitchen", "bedroom");
  ASSERT_TRUE(r);
  const auto j = route_json("kitchen", "bedroom", *r);
  EXPECT_EQ(j["cost"], 1000);
  EXPECT_EQ(j["distance"], 700);
  EXPECT_EQ(j["penalties"].dump(),
            R"([{"kind":"hazard","node":"corridor","hazard":"basket","hazard_kind":"obstacle","cost":200},)"
            R"({"kind":"unknown_door","node":"door_four","cost":100}])");
  EXPECT_EQ(route_cost_text("kitchen", *r),
            "cost 1000: 700 distance + 200 for the hazard basket (obstacle) in corridor + 100 for door_four, "
            "whose state is unknown");
  // hazards(ignore): the same house, as if nothing had been seen.
  auto ignored = kb::api::route(kb.engine(), "kitchen", "bedroom",
                                kb::Value::list({kb::Value::compound("hazards", {kb::Value::atom("ignore")})}));
  ASSERT_TRUE(ignored);
  EXPECT_EQ(ignored->cost.as_int(), 800);
  ASSERT_EQ(ignored->penalties.size(), 1u);

  // A hazard to avoid: no route, and the rules say which hazard is why.
  kb.add_hazard({"wet", "spill", "corridor", hestia::kb::hazard::Circle{3.0, 0.0, 0.3}, 1.0, "test", 1.0});
  EXPECT_FALSE(kb::api::route(kb.engine(), "kitchen", "bedroom"));
  EXPECT_EQ(kb::api::route_hazard_blockers(kb.engine(), "kitchen", "bedroom"), std::vector<std::string>{"wet"});
}

TEST_F(Loop, ServesATaskAndLogsEveryDecision) {
  kb::KnowledgeBase kb({{}, dir_ / "state.db", false});
  const Script s = load_script(kb.engine(), write(
      "start(date(2026,12,13), 8:54). robot(living_room). run_for(8).\n"
      "task(pills, ana, medication, kitchen, daily(9:00)). task_reminder(pills, 5).\n"
      "at(8:55:10, door_closed(door_one)). at(8:57, door_opened(door_one)). at(9:01, task_done(pills)).\n"));
  SimClock clock(s.start);
  Collect sink;
  Controller ctl(kb, clock, s, sink);
  const RunSummary sum = ctl.run();
  EXPECT_EQ(clock.now(), s.end);
  EXPECT_EQ(sink.ticks, 8 * 60 + 1);
  ASSERT_EQ(sum.tasks.size(), 1u);
  EXPECT_EQ(sum.tasks[0].task, "pills");
  EXPECT_EQ(sum.tasks[0].outcome, "done");
  EXPECT_EQ(sum.replans, 2);  // door closed ahead, door opened
  EXPECT_EQ(sum.waits, 1);
  EXPECT_NEAR(sum.distance_m, 11.5, 0.3);  // living room -> kitchen, with the wait at the door
  std::size_t logged = 0;
  for (const auto& e : sink.entries) logged += e.kind == "decision" || e.kind == "route";
  std::size_t in_store = 0;
  for (const auto& ev : kb.store()->events())
    if (ev.kind == "decision") {
      ++in_store;
      EXPECT_GE(ev.time, s.start);
      EXPECT_LE(ev.time, s.end);
    }
  EXPECT_EQ(in_store, logged);
  // The controller's own sighting: Ana arrived in the kitchen.
  ASSERT_EQ(kb.store()->sightings().size(), 1u);
  EXPECT_EQ(kb.store()->sightings()[0].room, "kitchen");
  EXPECT_EQ(kb.store()->sightings()[0].source, "controller");
  // The trail ends where the robot stopped: at the kitchen's waypoint.
  ASSERT_FALSE(sum.trails.empty());
  EXPECT_NEAR(sum.trails.back().poses.back().x, -2.0, 1e-9);
  EXPECT_NEAR(sum.trails.back().poses.back().y, 0.0, 1e-9);
}

TEST_F(Loop, ScriptErrorsCarryTheirPositions) {
  kb::KnowledgeBase kb({{}, {}, false});
  try {
    load_script(kb.engine(), write("start(date(2026,12,13), 8:54).\nrobot(atic).\n"));
    FAIL() << "accepted a bad script";
  } catch (const ScriptError& e) {
    ASSERT_FALSE(e.diagnostics().empty());
    bool found = false;
    for (const auto& d : e.diagnostics()) found = found || (d.line == 2 && d.column == 7 && d.code == "unknown_name");
    EXPECT_TRUE(found) << e.what();
  }
}

TEST_F(Loop, NonPositiveTickRefused) {
  kb::KnowledgeBase kb({{}, dir_ / "state.db", false});
  const Script s = load_script(kb.engine(), write("start(date(2026,12,13), 8:54). robot(kitchen). run_for(1). tasks(house).\n"));
  SimClock clock(s.start);
  Collect sink;
  ControllerOptions zero;
  zero.tick_s = 0.0;
  EXPECT_THROW(Controller(kb, clock, s, sink, zero), std::invalid_argument);
}

// hestia serve's loop: a script stopped from outside ends at once, with
// its task under way unfinished and the end entry; an endless run (the
// house's tasks on the real clock) ends only so. Poses reach the sink's
// robot() every tick.
TEST_F(Loop, StopEndsARunAndAnEndlessOne) {
  kb::KnowledgeBase kb({{}, dir_ / "state.db", false});
  Script s = load_script(kb.engine(), write("start(date(2026,12,13), 8:54). robot(kitchen). run_for(30). tasks(house).\n"));
  struct Poses : Collect {
    void robot(double, const Pose& p, const std::string& what) override {
      poses.push_back(p);
      status = what;
    }
    std::vector<Pose> poses;
    std::string status;
  } sink;
  SimClock clock(s.start);
  ControllerOptions o;
  o.stop = [&] { return clock.now() >= s.start + 120; };  // two minutes in: driving to ana
  const RunSummary sum = Controller(kb, clock, s, sink, o).run();
  EXPECT_EQ(clock.now(), s.start + 120);
  ASSERT_FALSE(sum.tasks.empty());
  EXPECT_EQ(sum.tasks.front().outcome, "unfinished");
  EXPECT_EQ(sink.entries.back().kind, "end");
  EXPECT_EQ(sink.poses.size(), static_cast<std::size_t>(sink.ticks));
  EXPECT_FALSE(sink.status.empty());

  kb::KnowledgeBase kb2({{}, dir_ / "state2.db", false});
  Script endless = load_script(kb2.engine(), write("start(date(2026,12,13), 6:00). robot(kitchen). run_for(1). tasks(house).\n"));
  endless.end = std::numeric_limits<double>::infinity();
  SimClock clock2(endless.start);
  Collect sink2;
  ControllerOptions o2;
  o2.keep_trails = false;
  o2.stop = [&] { return sink2.ticks >= 50; };
  const RunSummary sum2 = Controller(kb2, clock2, endless, sink2, o2).run();
  EXPECT_EQ(sink2.ticks, 50);
  EXPECT_TRUE(sum2.trails.empty());
  EXPECT_NE(sink2.entries.front().message.find("until stopped"), std::string::npos) << sink2.entries.front().message;
}

// ScaledClock: `speed` simulated seconds a wall second; interrupt() ends a
// wait at once, from another thread.
TEST(ScaledClockTest, RunsFasterAndStopsWaiting) {
  using namespace std::chrono;
  ScaledClock c(1000.0, 100.0);
  EXPECT_NEAR(c.now(), 1000.0, 1.0);
  const auto t0 = steady_clock::now();
  c.sleep_until(1010.0);  // 10 simulated seconds: 0.1 s
  const double waited = duration<double>(steady_clock::now() - t0).count();
  EXPECT_GE(c.now(), 1010.0);
  EXPECT_GE(waited, 0.09);
  EXPECT_LT(waited, 1.0);
  std::thread stopper([&] {
    std::this_thread::sleep_for(milliseconds(50));
    c.interrupt();
  });
  const auto t1 = steady_clock::now();
  c.sleep_until(1e9);  // years: only the interrupt ends it
  stopper.join();
  EXPECT_LT(duration<double>(steady_clock::now() - t1).count(), 1.0);
  EXPECT_TRUE(c.interrupted());
  c.sleep_until(c.now() + 1000);  // after an interrupt, every wait returns at once
  EXPECT_THROW(ScaledClock(0, 0), std::invalid_argument);
  EXPECT_THROW(ScaledClock(0, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace hestia::controller
