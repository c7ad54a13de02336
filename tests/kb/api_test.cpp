// The typed facade hestia::kb::api against the real engine and the bundled
// thesis house, and the robot-set state as the knowledge base starts it.
#include "hestia/kb/api.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "hestia/kb/knowledge_base.hpp"

namespace hestia::kb {
namespace {
namespace fs = std::filesystem;

class ApiTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "hestia_api_XXXXXX").string();
    ASSERT_NE(mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
    KnowledgeBase kb({});  // the thesis house, no robot-set state
  }
  void TearDown() override {
    api::clear_robot_state(Engine::instance());
    fs::remove_all(dir_);
  }
  Engine& e() { return Engine::instance(); }
  fs::path dir_;
};

TEST_F(ApiTest, HouseFacts) {
  EXPECT_TRUE(api::is_room(e(), "kitchen"));
  EXPECT_FALSE(api::is_room(e(), "door_one"));
  EXPECT_TRUE(api::is_door(e(), "door_one"));
  const auto doors = api::doors(e());
  EXPECT_NE(std::find(doors.begin(), doors.end(), "door_four"), doors.end());
  auto w = api::waypoint(e(), "kitchen");
  ASSERT_TRUE(w);
  EXPECT_EQ(w->node, "kitchen");
  EXPECT_FALSE(api::waypoint(e(), "nowhere"));
  EXPECT_EQ(api::waypoints(e()).size(), 12u);
  EXPECT_FALSE(api::regions(e()).empty());
  EXPECT_FALSE(api::connections(e()).empty());
  EXPECT_NO_THROW(api::must_be_node(e(), "kitchen"));
  EXPECT_THROW(api::must_be_node(e(), "kitchn"), PrologError);
  EXPECT_EQ(api::suggestions(e(), "door", "door_on"), std::vector<std::string>{"door_one"});
  EXPECT_EQ(api::suggestions(e(), "person", "anna"), std::vector<std::string>{"ana"});
  EXPECT_TRUE(api::suggestions(e(), "planet", "x").empty());  // a bad kind is no suggestion, not an error
  auto t = api::task(e(), "medication");
  ASSERT_TRUE(t);
  EXPECT_EQ(t->person, "ana");
  EXPECT_EQ(t->room, "kitchen");
}

TEST_F(ApiTest, DoorsAndRoutes) {
  auto r = api::route(e(), "kitchen", "bedroom");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->path.front(), "kitchen");
  EXPECT_EQ(r->path.back(), "bedroom");
  EXPECT_EQ(r->actions.size(), r->path.size() - 1);
  EXPECT_EQ(api::route_blockers(e(), "kitchen", "bedroom"), std::vector<std::string>{});

  EXPECT_THROW(api::check_door_state(e(), "door_four", "ajar"), PrologError);
  EXPECT_THROW(api::check_door_state(e(), "door_for", "closed"), PrologError);
  api::set_door_state(e(), {"door_four", "closed", "test", 5.0});
  const api::DoorStatus d = api::door_state(e(), "door_four");
  EXPECT_EQ(d.state, "closed");
  EXPECT_EQ(d.source, "test");
  EXPECT_DOUBLE_EQ(d.time, 5.0);
  EXPECT_FALSE(api::route(e(), "kitchen", "bedroom"));
  EXPECT_EQ(api::route_blockers(e(), "kitchen", "bedroom"), std::vector<std::string>{"door_four"});
  EXPECT_FALSE(api::all_route_blockers(e(), "kitchen", "bedroom").empty());
  const auto reach = api::reachable(e(), "kitchen");
  EXPECT_EQ(std::find(reach.begin(), reach.end(), "bedroom"), reach.end());
  // Options are the rules' own: opening the door for this question only.
  EXPECT_TRUE(api::route(e(), "kitchen", "bedroom",
                         Value::list({Value::compound("open", {Value::list({Value::atom("door_four")})})})));
  EXPECT_THROW(api::door_state(e(), "door_for"), PrologError);
  const auto all = api::door_states(e());
  EXPECT_EQ(all.size(), api::doors(e()).size());
}

TEST_F(ApiTest, HazardsPeopleObjects) {
  EXPECT_EQ(api::shape_term(e(), "circle(4.0, 0.2, 0.3)").to_prolog(), "circle(4.0,0.2,0.3)");
  EXPECT_THROW(api::shape_term(e(), "circle(X, 0.2, 0.3)"), PrologError);
  HazardRecord h{"bag1", "obstacle", "corridor", hazard::Circle{4.0, 0.2, 0.3}, 0.9, "test", 1.0};
  EXPECT_NO_THROW(api::check_observed_hazard(e(), h));
  api::add_observed_hazard(e(), h);
  const auto observed = api::observed_hazards(e());
  ASSERT_EQ(observed.size(), 1u);
  EXPECT_EQ(observed[0].id, "bag1");
  const auto zones = api::hazard_zones(e());
  EXPECT_TRUE(std::any_of(zones.begin(), zones.end(),
                          [](const api::HazardZone& z) { return z.id == "bag1" && z.origin == "observed"; }));
  EXPECT_FALSE(api::hazard_status(e(), "no_such_hazard", 0, 1, Value::list({})));
  api::remove_observed_hazard(e(), "bag1");
  api::remove_observed_hazard(e(), "bag1");  // gone already: nothing
  EXPECT_TRUE(api::observed_hazards(e()).empty());

  EXPECT_TRUE(api::declared_person(e(), "ana"));
  api::enroll_person(e(), "zoe", "Zoe");
  EXPECT_FALSE(api::declared_person(e(), "zoe"));
  api::see_person(e(), {"zoe", "kitchen", 7.0, "test"});
  auto l = api::person_location(e(), "zoe");
  ASSERT_TRUE(l);
  EXPECT_EQ(l->room, "kitchen");
  api::forget_person(e(), "zoe");
  EXPECT_THROW(api::person_location(e(), "zoe"), PrologError);  // no longer a person

  EXPECT_THROW(api::check_object(e(), {"b", "box", "kitchn", 0, 0, 0, 1, 1, 1, 0, "", 0}), PrologError);
  api::replace_objects(e(), {{"b", "box", "kitchen", 0, 0, 0, 1, 1, 1, 0, "", 0}});
  ASSERT_EQ(api::objects(e()).size(), 1u);
  EXPECT_EQ(api::objects(e())[0].room, "kitchen");
}

// A snapshot holds every kind of robot-set state, and restoring it brings
// back exactly that.
TEST_F(ApiTest, RobotStateSnapshotRestore) {
  api::set_door_state(e(), {"door_one", "closed", "test", 1.0});
  api::add_observed_hazard(e(), {"bag1", "obstacle", "corridor", hazard::Circle{4.0, 0.2, 0.3}, 0.9, "test", 1.0});
  api::enroll_person(e(), "zoe", "Zoe");
  api::see_person(e(), {"zoe", "kitchen", 7.0, "test"});
  api::replace_objects(e(), {{"b", "box", "kitchen", 0, 0, 0, 1, 1, 1, 0, "", 0}});
  const Value snapshot = api::robot_state_snapshot(e());
  api::clear_robot_state(e());
  EXPECT_EQ(api::door_state(e(), "door_one").state, "open");
  EXPECT_TRUE(api::observed_hazards(e()).empty());
  EXPECT_TRUE(api::sightings(e()).empty());
  EXPECT_TRUE(api::objects(e()).empty());
  auto people = api::people(e());
  EXPECT_EQ(std::count_if(people.begin(), people.end(), [](auto& p) { return p.first == "zoe"; }), 0);
  api::restore_robot_state(e(), snapshot);
  EXPECT_EQ(api::door_state(e(), "door_one").state, "closed");
  EXPECT_EQ(api::observed_hazards(e()).size(), 1u);
  EXPECT_EQ(api::sightings(e()).size(), 1u);
  EXPECT_EQ(api::objects(e()).size(), 1u);
  EXPECT_FALSE(api::declared_person(e(), "zoe"));
  EXPECT_TRUE(api::person_location(e(), "zoe"));
  EXPECT_THROW(api::restore_robot_state(e(), Value::atom("nope")), PrologError);
}

// A knowledge base starts from its own state only: what another one (with
// another state file) learned, objects and enrolled people included, is
// gone.
TEST_F(ApiTest, KnowledgeBaseStartsWithoutAnotherStatesRobotSetState) {
  {
    KnowledgeBase::Options o;
    o.state = dir_ / "a.db";
    KnowledgeBase kb(o);
    kb.set_door_state("door_one", "closed", "test", 1.0);
    kb.set_objects({{"b", "box", "kitchen", 0, 0, 0, 1, 1, 1, 0, "", 0}}, "test", 2.0);
    kb.enroll_person({"zoe", "Zoe", 1.0}, {{"zoe", "lbp", {1.0f}, "", 1.0}}, "test");
    kb.record_sighting({"zoe", "kitchen", 3.0, "test"});
  }
  KnowledgeBase kb({});
  EXPECT_EQ(api::door_state(e(), "door_one").state, "open");
  EXPECT_TRUE(api::objects(e()).empty());
  EXPECT_TRUE(api::sightings(e()).empty());
  auto people = api::people(e());
  EXPECT_EQ(std::count_if(people.begin(), people.end(), [](auto& p) { return p.first == "zoe"; }), 0);
}

TEST_F(ApiTest, TasksAndScripts) {
  auto w = api::task_window(e(), "medication", 1765616400.0);  // 2025-12-13 09:00 UTC
  ASSERT_TRUE(w);
  EXPECT_DOUBLE_EQ(w->second - w->first, 15 * 60.0);
  EXPECT_FALSE(api::task_window(e(), "no_such_task", 0.0));
  const fs::path script = dir_ / "bad_script.pl";
  {
    std::FILE* f = std::fopen(script.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("start(.\n", f);
    std::fclose(f);
  }
  const api::ScriptRead read = api::read_script(e(), script.string());
  ASSERT_FALSE(read.diagnostics.empty());
  EXPECT_EQ(read.diagnostics[0].severity, Diagnostic::Severity::Error);
}

// --- state listing ------------------------------------------------------------

// The listing `hestia state` prints: every door (robot-set or not) and
// exactly the robot-set hazards, sightings and objects the engine holds.
TEST_F(ApiTest, StateListingHoldsWhatTheRobotSet) {
  auto l = api::state_listing(e());
  EXPECT_EQ(l.doors.size(), api::doors(e()).size());
  EXPECT_TRUE(l.hazards.empty());
  EXPECT_TRUE(l.sightings.empty());
  EXPECT_TRUE(l.objects.empty());
  api::set_door_state(e(), {"door_one", "closed", "test", 5.0});
  api::add_observed_hazard(e(), {"bag1", "obstacle", "corridor", hazard::Box{{1, 2, 0.3}, {0.5, 0.4, 0.6}, 0.5}, 0.9,
                                 "test", 1.0});
  api::see_person(e(), {"ana", "kitchen", 7.0, "test"});
  api::replace_objects(e(), {{"b", "box", "kitchen", 0, 0, 0, 1, 1, 1, 0, "", 0}});
  l = api::state_listing(e());
  const auto one = std::find_if(l.doors.begin(), l.doors.end(), [](const auto& d) { return d.door == "door_one"; });
  ASSERT_NE(one, l.doors.end());
  EXPECT_EQ(one->state, "closed");
  EXPECT_EQ(one->source, "test");
  EXPECT_EQ(one->time, 5.0);
  ASSERT_EQ(l.hazards.size(), 1u);
  EXPECT_EQ(l.hazards[0].shape, (HazardShape{hazard::Box{{1, 2, 0.3}, {0.5, 0.4, 0.6}, 0.5}}));
  EXPECT_EQ(l.hazards[0].confidence, 0.9);
  ASSERT_EQ(l.sightings.size(), 1u);
  EXPECT_EQ(l.sightings[0].person, "ana");
  EXPECT_EQ(l.sightings[0].time, 7.0);
  ASSERT_EQ(l.objects.size(), 1u);
  EXPECT_EQ(l.objects[0].label, "box");
}

// What the CLI application asks (controller/app): names to complete and
// suggest, the wording of an unknown predicate, and a bounded list of
// blocking door sets.
TEST_F(ApiTest, NamesAndPredicatesTheCliShows) {
  const auto rooms = api::rooms(e());
  ASSERT_FALSE(rooms.empty());
  EXPECT_EQ(rooms.front(), "kitchen");  // fact order: the first room of the thesis house
  for (const auto& r : rooms) EXPECT_TRUE(api::is_room(e(), r)) << r;
  const auto nodes = api::nodes(e());
  EXPECT_TRUE(std::is_sorted(nodes.begin(), nodes.end()));
  EXPECT_NE(std::find(nodes.begin(), nodes.end(), "door_one"), nodes.end());
  EXPECT_NE(std::find(nodes.begin(), nodes.end(), "kitchen"), nodes.end());
  EXPECT_GE(nodes.size(), rooms.size() + api::doors(e()).size());

  const Value pi = Value::compound("/", {Value::atom("rout"), Value::integer(3)});
  const std::string text = api::unknown_predicate_text(e(), pi);
  EXPECT_NE(text.find("route/3"), std::string::npos) << text;
  const auto preds = api::visible_predicates(e());
  EXPECT_NE(std::find_if(preds.begin(), preds.end(), [](const auto& p) { return p.name == "route" && p.arity == 3; }),
            preds.end());
  EXPECT_EQ(std::find_if(preds.begin(), preds.end(), [](const auto& p) { return p.name.starts_with("$"); }),
            preds.end());

  api::set_door_state(e(), {"door_four", "closed", "test", 5.0});
  const auto every = api::all_route_blockers(e(), "kitchen", "bedroom");
  ASSERT_FALSE(every.empty());
  const auto one = api::all_route_blockers(e(), "kitchen", "bedroom", Value::list({}), 1);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one.front(), every.front());
  EXPECT_TRUE(api::all_route_blockers(e(), "kitchen", "bedroom", Value::list({}), 0).empty());
}

}  // namespace
}  // namespace hestia::kb
