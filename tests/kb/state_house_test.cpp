// Hazard shapes (one C++ type, its Prolog term and its JSON form), the
// schema migration that stores them structurally, and a state per house:
// the default file of each house, the house a file belongs to, adopting
// the records of the old single default file, and pruning records the
// facts no longer support. Real SQLite files in temporary folders, the real
// engine, XDG_DATA_HOME pointed at a temporary folder.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <string>

#include "hestia/kb/hazard_shape.hpp"
#include "hestia/kb/hazard_shape_json.hpp"
#include "hestia/kb/knowledge_base.hpp"
#include "hestia/kb/state_store.hpp"
#include "env_guard.hpp"
#include "state_v4_schema.hpp"

namespace hestia::kb {
namespace {
namespace fs = std::filesystem;
using Code = StateError::Code;

void sql(const fs::path& file, const std::string& text) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  const int rc = sqlite3_exec(db, text.c_str(), nullptr, nullptr, &err);
  const std::string msg = err ? err : "";
  sqlite3_free(err);
  sqlite3_close(db);
  ASSERT_EQ(rc, SQLITE_OK) << msg;
}

class StateHouseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("hestia-house-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    xdg_.emplace("XDG_DATA_HOME", (dir_ / "data").string());
  }
  void TearDown() override {
    xdg_.reset();
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  // A copy of the default house in a folder of its own: another house
  // with the same rooms and doors.
  fs::path house_copy(const std::string& name) {
    const fs::path folder = dir_ / name;
    fs::create_directories(folder);
    fs::copy_file(Engine::default_house(), folder / "house.pl");
    return folder;
  }

  fs::path dir_;
  std::optional<EnvGuard> xdg_;
};

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// --- the shape type ------------------------------------------------------------

TEST(HazardShape, TermRoundTripForEveryShape) {
  const HazardShape shapes[] = {hazard::Circle{1.0, 2.0, 0.5}, hazard::Polygon{{{0, 0}, {2, 0}, {2, 1.5}}},
                                hazard::Box{{1, 2, 0.3}, {0.5, 0.4, 0.6}, 0.78}, hazard::Sphere{{-1, 2, 0.9}, 0.2}};
  const char* terms[] = {"circle(1.0,2.0,0.5)", "polygon([point(0.0,0.0),point(2.0,0.0),point(2.0,1.5)])",
                         "box(1.0,2.0,0.3,0.5,0.4,0.6,0.78)", "sphere(-1.0,2.0,0.9,0.2)"};
  for (std::size_t i = 0; i < std::size(shapes); ++i) {
    const Value t = to_term(shapes[i]);
    EXPECT_EQ(t.to_prolog(), terms[i]);
    EXPECT_EQ(shape_from_term(t), shapes[i]);
    EXPECT_EQ(shape_from_json(shape_to_json(shapes[i])), shapes[i]);
  }
  // Integers in a term convert.
  EXPECT_EQ(shape_from_term(Value::compound("circle", {Value::integer(1), Value::integer(2), Value::integer(1)})),
            (HazardShape{hazard::Circle{1, 2, 1}}));
}

TEST(HazardShape, TheRulesAcceptTheSameShapes) {
  Engine& e = Engine::instance();
  for (const HazardShape& s : {HazardShape{hazard::Circle{1, 2, 0.5}}, HazardShape{hazard::Box{{1, 2, 0}, {1, 1, 1}, 0}},
                               HazardShape{hazard::Sphere{{1, 2, 0}, 1}},
                               HazardShape{hazard::Polygon{{{0, 0}, {1, 0}, {1, 1}}}}})
    EXPECT_TRUE(e.first("hazards:hazard_shape(S)", {{"S", to_term(s)}})) << to_term(s).to_prolog();
  EXPECT_FALSE(e.first("hazards:hazard_shape(S)", {{"S", to_term(hazard::Circle{1, 2, 0})}}));
  EXPECT_TRUE(shape_problem(hazard::Circle{1, 2, 0}));
}

TEST(HazardShape, JsonFormIsTheOneHazardsPrints) {
  EXPECT_EQ(shape_to_json(hazard::Box{{1, 2, 0.5}, {0.5, 0.25, 1}, 0.5}).dump(),
            R"({"center":[1.0,2.0,0.5],"shape":"box","size":[0.5,0.25,1.0],"yaw":0.5})");
  EXPECT_EQ(shape_to_json<nlohmann::ordered_json>(hazard::Sphere{{1, 2, 0.5}, 0.25}).dump(),
            R"({"shape":"sphere","center":[1.0,2.0,0.5],"radius":0.25})");
  EXPECT_EQ(shape_to_json(hazard::Circle{1, 2, 0.5}).dump(), R"({"center":[1.0,2.0],"radius":0.5,"shape":"circle"})");
  EXPECT_EQ(shape_to_json(hazard::Polygon{{{0, 0}, {1, 0}, {1, 1}}}).dump(),
            R"({"points":[[0.0,0.0],[1.0,0.0],[1.0,1.0]],"shape":"polygon"})");
}

TEST(HazardShape, BadShapesAreRefusedNamingWhatIsWrong) {
  auto msg = [](auto f) -> std::string {
    try {
      f();
    } catch (const ShapeError& e) {
      return e.what();
    }
    ADD_FAILURE() << "accepted";
    return "";
  };
  EXPECT_TRUE(has(msg([] { shape_from_term(Value::compound("square", {Value::real(1)})); }), "is not circle(X, Y, R)"));
  EXPECT_TRUE(has(msg([] { shape_from_term(Value::compound("circle", {Value::real(1), Value::atom("x"), Value::real(1)})); }),
                  "x is not a number"));
  EXPECT_TRUE(has(msg([] { shape_from_term(to_term(hazard::Sphere{{0, 0, 0}, -1})); }), "radius must be > 0"));
  EXPECT_TRUE(has(msg([] { shape_from_json(nlohmann::json::parse(R"({"shape":"cone"})")); }),
                  "expected circle, polygon, box or sphere"));
  EXPECT_TRUE(has(msg([] { shape_from_json(nlohmann::json::parse(R"({"shape":"box","center":[1,2],"size":[1,1,1],"yaw":0})")); }),
                  "\"center\" must be a list of 3 numbers"));
  EXPECT_TRUE(has(msg([] { shape_from_json(nlohmann::json::parse(R"({"shape":"sphere","center":[1,2,3]})")); }),
                  "\"radius\" is missing"));
}

// --- schema 5: shapes stored structurally ------------------------------------

// A version 4 file's records: hazard shapes as Prolog text.
constexpr const char* kV4Records = R"sql(
INSERT INTO door_state VALUES ('door_one', 'closed', 1.0, 'cli');
INSERT INTO hazard VALUES
  ('bag_1', 'obstacle', 'corridor', 'box(1.0000,2.0000,0.3000,0.5000,0.4000,0.6000,0.7854)', 0.9, 'perception', 2.0),
  ('knife_1', 'knife', 'kitchen', 'sphere(-3,1.5,0.9,0.1)', 0.8, 'perception', 3.0),
  ('spill', 'spill', 'kitchen', 'circle(1.0, 2.0, 0.5)', 1.0, 'cli', 4.0),
  ('rug', 'trip', 'bedroom', 'polygon([point(0,0), point(1.5,0),
     point(1.5,1e-1)])', 1.0, 'cli', 5.0),
  ('odd', 'spill', 'kitchen', 'blob(1+1)', 0.5, 'cli', 6.0);
INSERT INTO person_seen VALUES ('ana', 'kitchen', 7.0, 'perception');
INSERT INTO event(time, kind, subject, detail) VALUES (1.0, 'door', 'door_one', '{}'),
  (2.0, 'hazard_added', 'bag_1', '{"shape":"box(1.0000,2.0000,0.3000,0.5000,0.4000,0.6000,0.7854)"}');
)sql";

void make_v4_file(const fs::path& db) {
  sql(db, testing::kStateV4Schema);
  sql(db, kV4Records);
}

TEST_F(StateHouseTest, Version4ShapesMigrateToStructuredKeepingEveryRecord) {
  const fs::path db = dir_ / "v4.db";
  make_v4_file(db);
  StateStore s(db);
  EXPECT_EQ(s.schema_version(), StateStore::kSchemaVersion);
  const auto hz = s.hazards();
  ASSERT_EQ(hz.size(), 4u);
  EXPECT_EQ(hz[0].id, "bag_1");
  EXPECT_EQ(hz[0].shape, (HazardShape{hazard::Box{{1, 2, 0.3}, {0.5, 0.4, 0.6}, 0.7854}}));
  EXPECT_EQ(hz[0].confidence, 0.9);
  EXPECT_EQ(hz[0].time, 2.0);
  EXPECT_EQ(hz[1].shape, (HazardShape{hazard::Sphere{{-3, 1.5, 0.9}, 0.1}}));
  EXPECT_EQ(hz[2].id, "rug");
  EXPECT_EQ(hz[2].shape, (HazardShape{hazard::Polygon{{{0, 0}, {1.5, 0}, {1.5, 0.1}}}}));
  EXPECT_EQ(hz[3].shape, (HazardShape{hazard::Circle{1, 2, 0.5}}));
  // The one that is no shape is kept, not lost.
  const auto odd = s.unreadable_hazards();
  ASSERT_EQ(odd.size(), 1u);
  EXPECT_EQ(odd[0].id, "odd");
  EXPECT_EQ(odd[0].shape_text, "blob(1+1)");
  EXPECT_EQ(s.doors().size(), 1u);
  EXPECT_EQ(s.sightings().size(), 1u);
  EXPECT_EQ(s.events().size(), 2u);  // the log as it was written
  EXPECT_EQ(s.last_seq(), 2);
  // Stored as the JSON form, checked by the table itself.
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &raw), SQLITE_OK);
  EXPECT_NE(sqlite3_exec(raw, "UPDATE hazard SET shape = 'circle(1,2,3)'", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(raw);
  // The knowledge base replays the readable ones and warns about the other.
  KnowledgeBase::Options o;
  o.state = db;
  KnowledgeBase kb(o);
  EXPECT_TRUE(kb.engine().first("hazard_zone(bag_1, obstacle, corridor, box(_, _, _, _, _, _, _), observed)"));
  EXPECT_TRUE(kb.engine().first("hazard_zone(rug, _, bedroom, polygon(_), observed)"));
  bool warned = false;
  for (const auto& w : kb.warnings()) warned |= has(w.to_string(), "hazard odd") && has(w.message, "blob(1+1)");
  EXPECT_TRUE(warned);
}

TEST_F(StateHouseTest, ShapesFromPrologTextThatAreNoShapeStayUnreadable) {
  const fs::path db = dir_ / "v4.db";
  make_v4_file(db);
  sql(db, "INSERT INTO hazard VALUES ('h2', 'k', 'kitchen', 'circle(1,2,0)', 1, 'cli', 1),"
          "('h3', 'k', 'kitchen', 'circle(1,2)', 1, 'cli', 1), ('h4', 'k', 'kitchen', 'circle(1,2,1) x', 1, 'cli', 1)");
  StateStore s(db);
  EXPECT_EQ(s.hazards().size(), 4u);
  EXPECT_EQ(s.unreadable_hazards().size(), 4u);
}

// --- a state per house ----------------------------------------------------------

TEST_F(StateHouseTest, DefaultPathIsPerHouseUnderXdg) {
  const fs::path p = StateStore::default_path("/homes/flat");
  EXPECT_EQ(p.parent_path().parent_path(), dir_ / "data" / "hestia" / "houses");
  EXPECT_EQ(p.filename(), "state.db");
  EXPECT_TRUE(std::regex_match(p.parent_path().filename().string(), std::regex("flat-[0-9a-f]{12}")))
      << p;
  EXPECT_EQ(StateStore::default_path("/homes/flat"), p);                // stable
  EXPECT_NE(StateStore::default_path("/other/flat"), p);                // same name, another house
  EXPECT_EQ(StateStore::house_folder_name("/x/thesis_house.pl").substr(0, 13), "thesis_house-");
  EXPECT_EQ(StateStore::house_folder_name("/x/my house!").substr(0, 9), "my_house_");
  EXPECT_EQ(StateStore::legacy_default_path(), dir_ / "data" / "hestia" / "state.db");
  EnvGuard relative("XDG_DATA_HOME", "relative/ignored");
  EnvGuard home("HOME", "/home/robot");
  EXPECT_EQ(StateStore::legacy_default_path(), fs::path("/home/robot/.local/share/hestia/state.db"));
}

TEST_F(StateHouseTest, KnowledgeBaseUsesTheHousesOwnDefaultFile) {
  const fs::path a = house_copy("flat_a"), b = house_copy("flat_b");
  KnowledgeBase::Options oa;
  oa.facts = {a};
  oa.default_state = true;
  {
    KnowledgeBase kb(oa);
    ASSERT_TRUE(kb.store());
    EXPECT_EQ(kb.store()->path(), StateStore::default_path(KnowledgeBase::house_of({a})));
    EXPECT_EQ(kb.store()->house(), fs::canonical(a).string());
    kb.set_door_state("door_one", "closed", "cli", 1.0);
  }
  KnowledgeBase::Options ob = oa;
  ob.facts = {b};
  KnowledgeBase kb(ob);
  EXPECT_NE(kb.store()->path(), StateStore::default_path(KnowledgeBase::house_of({a})));
  EXPECT_TRUE(kb.store()->doors().empty());
  EXPECT_TRUE(kb.warnings().empty());
  // Without default_state and --state: facts only.
  KnowledgeBase::Options none;
  none.facts = {a};
  EXPECT_FALSE(KnowledgeBase(none).store());
}

TEST_F(StateHouseTest, AFileOfAnotherHouseIsNotReplayedNorWritten) {
  const fs::path a = house_copy("flat_a"), b = house_copy("flat_b");
  const fs::path db = dir_ / "shared.db";
  KnowledgeBase::Options o;
  o.facts = {a};
  o.state = db;
  {
    KnowledgeBase kb(o);
    kb.set_door_state("door_one", "closed", "cli", 1.0);
    kb.enroll_person({"bo", "Bo", 1.0}, {{"bo", "lbp", {1.0f}, "", 1.0}}, "cli");
  }
  o.facts = {b};
  KnowledgeBase kb(o);
  ASSERT_EQ(kb.warnings().size(), 1u);
  const std::string w = kb.warnings()[0].to_string();
  EXPECT_TRUE(has(w, db.string() + ": warning: this state file belongs to the house 'flat_a'")) << w;
  EXPECT_TRUE(has(w, "leave out --state")) << w;
  EXPECT_FALSE(has(w, ":0:0:")) << w;
  EXPECT_FALSE(kb.engine().first("doors:state(door_one, closed)"));
  EXPECT_TRUE(kb.engine().first("house:person(bo, _)"));  // people are not house specific
  try {
    kb.set_door_state("door_one", "open", "cli", 2.0);
    ADD_FAILURE() << "wrote a door into another house's file";
  } catch (const StateError& e) {
    EXPECT_EQ(e.code(), Code::OtherHouse);
    EXPECT_TRUE(has(e.what(), "flat_a")) << e.what();
  }
  EXPECT_EQ(kb.store()->doors().at(0).state, "closed");
}

// The one default file of older versions, with records of two houses.
void make_legacy(const fs::path& file) {
  StateStore s(file);
  s.set_door({"door_one", "closed", "cli", 1.0});
  s.set_door({"garage_door", "open", "cli", 2.0});  // another house's
  s.put_hazard({"spill", "spill", "kitchen", hazard::Circle{1, 2, 0.5}, 1.0, "cli", 3.0});
  s.put_hazard({"oil", "spill", "garage", hazard::Circle{9, 9, 1}, 1.0, "cli", 4.0});  // another house's
  s.record_sighting({"ana", "kitchen", 5.0, "perception"});
  s.enroll_person({"bo", "Bo", 6.0}, {{"bo", "lbp", {1.0f, 2.0f}, "", 6.0}}, "cli");
  s.append_event("decision", "", R"({"why":"test"})", 7.0);
}

TEST_F(StateHouseTest, LegacyDefaultFileMovesItsRecordsToTheHouse) {
  const fs::path legacy = StateStore::legacy_default_path();
  make_legacy(legacy);
  const fs::path a = house_copy("flat_a");
  KnowledgeBase::Options o;
  o.facts = {a};
  o.default_state = true;
  {
    KnowledgeBase kb(o);
    const StateStore& s = *kb.store();
    EXPECT_EQ(s.path(), StateStore::default_path(kb.house()));
    ASSERT_EQ(s.doors().size(), 1u);
    EXPECT_EQ(s.doors()[0].door, "door_one");
    ASSERT_EQ(s.hazards().size(), 1u);
    EXPECT_EQ(s.hazards()[0].id, "spill");
    EXPECT_EQ(s.sightings().size(), 1u);
    EXPECT_EQ(s.persons().size(), 1u);
    EXPECT_EQ(s.person_samples().size(), 1u);
    EXPECT_EQ(s.meta("adopted_from"), legacy.string());
    const auto ev = s.events();
    ASSERT_EQ(ev.size(), 8u);  // the old log, then the adoption
    EXPECT_EQ(ev.back().kind, "state_adopted");
    EXPECT_TRUE(kb.engine().first("doors:state(door_one, closed)"));
    EXPECT_TRUE(kb.engine().first("hazard_zone(spill, _, kitchen, _, observed)"));
    bool noted = false;
    for (const auto& w : kb.warnings())
      noted |= w.code == "state_adopted" && w.file == legacy.string() && has(w.message, s.path().string()) &&
               has(w.message, "1 door states, 1 hazards");
    EXPECT_TRUE(noted);
  }
  {
    // The old file keeps what belongs elsewhere, and the people; the log moved.
    StateStore old(legacy);
    ASSERT_EQ(old.doors().size(), 1u);
    EXPECT_EQ(old.doors()[0].door, "garage_door");
    ASSERT_EQ(old.hazards().size(), 1u);
    EXPECT_EQ(old.hazards()[0].id, "oil");
    EXPECT_TRUE(old.sightings().empty());
    EXPECT_EQ(old.persons().size(), 1u);
    ASSERT_EQ(old.events().size(), 1u);
    EXPECT_EQ(old.events()[0].kind, "state_released");
    EXPECT_FALSE(old.meta("log_adopted_by").empty());
  }
  // Idempotent: a second start adopts nothing again.
  {
    KnowledgeBase kb(o);
    for (const auto& w : kb.warnings()) EXPECT_NE(w.code, "state_adopted") << w.to_string();
    EXPECT_EQ(kb.store()->events().size(), 8u);
  }
  // Another house takes the people too, but not the log (it moved).
  const fs::path b = house_copy("flat_b");
  o.facts = {b};
  KnowledgeBase kb(o);
  EXPECT_TRUE(kb.store()->doors().empty());  // garage_door is no door of flat_b either
  EXPECT_EQ(kb.store()->persons().size(), 1u);
  EXPECT_EQ(kb.store()->events().size(), 1u);  // only its own state_adopted
}

TEST_F(StateHouseTest, AnInterruptedAdoptionLosesNothing) {
  // The house's file exists (made, say, by a start that crashed before its
  // adoption committed): the adoption happens at the next start.
  const fs::path legacy = StateStore::legacy_default_path();
  make_legacy(legacy);
  const fs::path a = house_copy("flat_a");
  { StateStore made(StateStore::default_path(KnowledgeBase::house_of({a}))); }
  KnowledgeBase::Options o;
  o.facts = {a};
  o.default_state = true;
  KnowledgeBase kb(o);
  EXPECT_EQ(kb.store()->doors().size(), 1u);
  EXPECT_EQ(kb.store()->hazards().size(), 1u);
}

TEST_F(StateHouseTest, PruneRemovesWhatTheFactsNoLongerSupport) {
  const fs::path db = dir_ / "state.db";
  {
    StateStore s(db);
    s.set_door({"door_one", "closed", "cli", 1.0});
    s.set_door({"door_nine", "open", "cli", 2.0});  // the house lost this door
    s.put_hazard({"oil", "spill", "garage", hazard::Circle{9, 9, 1}, 1.0, "cli", 3.0});  // and this room
    s.record_sighting({"ana", "garage", 4.0, "perception"});
    s.replace_objects({{"microwave_1", "microwave", "kitchen", -3, 1, 0.9, -2.6, 1.4, 1.2, 400, "", 0},
                       {"bike_1", "bike", "garage", 9, 9, 0, 10, 10, 1, 80, "", 0}},
                      "perception", 5.0);
  }
  KnowledgeBase::Options o;
  o.state = db;
  {
    KnowledgeBase kb(o);
    EXPECT_EQ(kb.warnings().size(), 4u);
    const auto preview = kb.prune(/*dry_run=*/true, "cli", 10.0);
    std::vector<std::string> names;
    for (const auto& p : preview) names.push_back(p.kind + " " + p.id);
    EXPECT_EQ(names, (std::vector<std::string>{"door door_nine", "hazard oil", "object bike_1", "sighting ana"}));
    EXPECT_FALSE(preview[1].why.empty());
    EXPECT_EQ(kb.store()->doors().size(), 2u);  // a dry run changes nothing
    const auto before = kb.store()->events().size();
    const auto pruned = kb.prune(false, "cli", 10.0);
    EXPECT_EQ(pruned.size(), 4u);
    EXPECT_EQ(kb.store()->doors().size(), 1u);
    EXPECT_TRUE(kb.store()->hazards().empty());
    EXPECT_TRUE(kb.store()->sightings().empty());
    ASSERT_EQ(kb.store()->objects().size(), 1u);
    EXPECT_EQ(kb.store()->objects()[0].id, "microwave_1");
    const auto ev = kb.store()->events();
    ASSERT_EQ(ev.size(), before + 4);  // one logged event each (the objects: one map)
    EXPECT_EQ(ev[before].kind, "door_removed");
    EXPECT_EQ(ev[before].subject, "door_nine");
    EXPECT_EQ(ev[before + 1].kind, "hazard_removed");
    EXPECT_EQ(ev[before + 2].kind, "sighting_removed");
    EXPECT_EQ(ev[before + 3].kind, "objects_mapped");
    EXPECT_TRUE(kb.prune(false, "cli", 11.0).empty());
  }
  KnowledgeBase kb(o);
  EXPECT_TRUE(kb.warnings().empty());
  EXPECT_TRUE(kb.engine().first("doors:state(door_one, closed)"));
  EXPECT_TRUE(kb.engine().first("object(microwave_1, _, _, _)"));
}

TEST(Diagnostic, NoPositionMeansNoZeros) {
  Diagnostic d;
  d.file = "/tmp/state.db";
  d.severity = Diagnostic::Severity::Warning;
  d.code = "not_replayed";
  d.message = "m";
  EXPECT_EQ(d.to_string(), "/tmp/state.db: warning: m [not_replayed]");
  d.line = 3;
  d.column = 7;
  EXPECT_EQ(d.to_string(), "/tmp/state.db:3:7: warning: m [not_replayed]");
}

}  // namespace
}  // namespace hestia::kb
