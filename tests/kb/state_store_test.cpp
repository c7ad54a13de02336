// StateStore on real SQLite files, each test in its own temporary folder:
// round trips, the event log, reopening, migration from version 1, files
// that must be refused (newer, damaged, foreign, locked, read-only, a
// directory) and left unchanged, input checks, and forgetting a person
// down to the bytes of the file.
#include "hestia/kb/state_store.hpp"

#include "hestia/kb/knowledge_base.hpp"
#include "env_guard.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace hestia::kb {
namespace {
namespace fs = std::filesystem;
using Code = StateError::Code;

// The version-1 schema as it was released (kept here verbatim, so the
// migration is tested against a file made without StateStore).
constexpr const char* kV1Schema =
    "CREATE TABLE door_state(door TEXT PRIMARY KEY, "
    "state TEXT CHECK(state IN ('open','closed','unknown')), time REAL);"
    "PRAGMA user_version = 1;";

class RawDb {
 public:
  explicit RawDb(const fs::path& file, int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE) {
    if (sqlite3_open_v2(file.c_str(), &db_, flags, nullptr) != SQLITE_OK)
      throw std::runtime_error("raw open failed: " + std::string(sqlite3_errmsg(db_)));
  }
  RawDb(const RawDb&) = delete;
  RawDb& operator=(const RawDb&) = delete;
  ~RawDb() { sqlite3_close_v2(db_); }
  void exec(const std::string& sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      std::string msg = err ? err : "?";
      sqlite3_free(err);
      throw std::runtime_error("raw exec failed: " + msg + " in " + sql);
    }
  }
  std::string text(const std::string& sql) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) != SQLITE_OK)
      throw std::runtime_error("raw prepare failed: " + std::string(sqlite3_errmsg(db_)));
    std::string out;
    if (sqlite3_step(s) == SQLITE_ROW && sqlite3_column_text(s, 0))
      out = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
    sqlite3_finalize(s);
    return out;
  }
  std::int64_t integer(const std::string& sql) { return std::stoll(text(sql)); }

 private:
  sqlite3* db_ = nullptr;
};

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << bytes;
}

unsigned mode_of(const fs::path& p) {
  struct stat st {};
  if (::stat(p.c_str(), &st) != 0) return 0;
  return st.st_mode & 07777;
}

// Runs `f`, expects a StateError with `code` whose message names `file`.
template <typename F>
StateError expect_state_error(F&& f, Code code, const fs::path& file) {
  try {
    f();
  } catch (const StateError& e) {
    EXPECT_EQ(to_string(e.code()), std::string(to_string(code))) << e.what();
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    EXPECT_EQ(e.file(), file);
    return e;
  }
  ADD_FAILURE() << "expected a StateError (" << to_string(code) << ")";
  return StateError(code, file, "none", "");
}

class StateStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("hestia-state-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    db_ = dir_ / "state.db";
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir_, ec);
  }

  // A version-1 file with two doors, made with raw SQL.
  void make_v1_file() {
    RawDb raw(db_);
    raw.exec(kV1Schema);
    raw.exec(
        "INSERT INTO door_state VALUES ('door_one', 'open', 10.0), ('door_two', 'closed', 20.5)");
  }

  // A valid state file of a few pages, closed (so no -wal).
  void make_filled_file() {
    StateStore s(db_);
    for (int i = 0; i < 120; ++i)
      s.record_sighting({"person_with_a_rather_long_name_" + std::to_string(i),
                         "room_" + std::to_string(i % 7), 1.0 * i, "perception"});
  }

  fs::path dir_;
  fs::path db_;
};

TEST_F(StateStoreTest, CreatesFileMode0600AndFolders0700) {
  const fs::path file = dir_ / "a" / "b" / "state.db";
  StateStore s(file);
  EXPECT_EQ(s.path(), file);
  EXPECT_EQ(s.schema_version(), StateStore::kSchemaVersion);
  EXPECT_FALSE(s.read_only());
  EXPECT_EQ(mode_of(file), 0600u);
  EXPECT_EQ(mode_of(dir_ / "a"), 0700u);
  EXPECT_EQ(mode_of(dir_ / "a" / "b"), 0700u);
  s.set_door({"door_one", "open", "cli", 1.0});
  ASSERT_TRUE(fs::exists(file.string() + "-wal"));
  EXPECT_EQ(mode_of(file.string() + "-wal"), 0600u);
}

TEST_F(StateStoreTest, NewFileIsWalCurrentVersionAndLeavesNoTemporaryFiles) {
  { StateStore s(db_); }
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"state.db"});
  RawDb raw(db_);
  EXPECT_EQ(raw.integer("PRAGMA user_version"), StateStore::kSchemaVersion);
  EXPECT_EQ(raw.text("PRAGMA journal_mode"), "wal");
  EXPECT_EQ(raw.text("PRAGMA integrity_check"), "ok");
}

TEST_F(StateStoreTest, ConnectionSettings) {
  StateStore s(db_);
  s.set_door({"d", "open", "cli", 1.0});
  // The pragmas are per connection; check what a second connection sees of
  // the file, and that the store's own writes went through the WAL.
  RawDb raw(db_);
  EXPECT_EQ(raw.text("PRAGMA journal_mode"), "wal");
  EXPECT_GT(fs::file_size(db_.string() + "-wal"), 0u);
}

TEST_F(StateStoreTest, ObjectMapIsReplacedAsAWhole) {
  StateStore s(db_);
  EXPECT_TRUE(s.objects().empty());
  s.replace_objects({{"tv_1", "tv", "living_room", 6, 4, 0.5, 7, 4.2, 1.2, 900, "", 0},
                     {"microwave_1", "microwave", "kitchen", -3, 1, 0.9, -2.6, 1.4, 1.2, 400, "", 0}},
                    "perception", 10.0);
  const auto seq = s.replace_objects({{"tv_1", "tv", "living_room", 6, 4, 0.5, 7, 4.3, 1.2, 950, "", 0},
                                      {"kettle_1", "kettle", "unknown", 20, 20, 0, 20.2, 20.2, 0.3, 50, "", 0}},
                                     "perception", 11.0);
  const auto objs = s.objects();
  ASSERT_EQ(objs.size(), 2u);
  EXPECT_EQ(objs[0].id, "kettle_1");
  EXPECT_EQ(objs[1].id, "tv_1");
  EXPECT_EQ(objs[1].max_y, 4.3);
  EXPECT_EQ(objs[1].points, 950);
  EXPECT_EQ(objs[1].source, "perception");
  EXPECT_EQ(objs[1].time, 11.0);
  const auto ev = s.events();
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[1].seq, seq);
  EXPECT_EQ(ev[1].kind, "objects_mapped");
  EXPECT_EQ(ev[1].detail, R"({"objects":2,"added":["kettle_1"],"removed":["microwave_1"],"source":"perception"})");

  // Bad input writes nothing.
  const auto bad = [&](std::vector<ObjectRecord> v) {
    EXPECT_THROW(s.replace_objects(v, "perception", 12.0), StateError);
  };
  bad({{"a_1", "a", "kitchen", 1, 0, 0, 0, 1, 1, 1, "", 0}});  // min above max
  bad({{"a_1", "a", "kitchen", 0, 0, 0, std::nan(""), 1, 1, 1, "", 0}});
  bad({{"a_1", "a", "kitchen", 0, 0, 0, 1, 1, 1, 1, "", 0}, {"a_1", "a", "kitchen", 0, 0, 0, 1, 1, 1, 1, "", 0}});
  bad({{"", "a", "kitchen", 0, 0, 0, 1, 1, 1, 1, "", 0}});
  EXPECT_EQ(s.objects().size(), 2u);
  EXPECT_EQ(s.events().size(), 2u);
  EXPECT_THROW(s.append_event("objects_mapped", "", "{}", 13.0), StateError);
}

TEST_F(StateStoreTest, DoorRoundTripAndUpsert) {
  StateStore s(db_);
  EXPECT_TRUE(s.doors().empty());
  const auto a = s.set_door({"door_two", "closed", "perception", 100.25});
  const auto b = s.set_door({"door_one", "open", "cli", 101.5});
  const auto c = s.set_door({"door_two", "unknown", "cli", 102.0});
  EXPECT_EQ(a, 1);
  EXPECT_EQ(b, 2);
  EXPECT_EQ(c, 3);
  const auto doors = s.doors();
  ASSERT_EQ(doors.size(), 2u);
  EXPECT_EQ(doors[0].door, "door_one");
  EXPECT_EQ(doors[0].state, "open");
  EXPECT_EQ(doors[0].source, "cli");
  EXPECT_EQ(doors[0].time, 101.5);
  EXPECT_EQ(doors[1].door, "door_two");
  EXPECT_EQ(doors[1].state, "unknown");
  EXPECT_EQ(doors[1].source, "cli");
  EXPECT_EQ(doors[1].time, 102.0);
  const auto ev = s.events();
  ASSERT_EQ(ev.size(), 3u);
  EXPECT_EQ(ev[0].kind, "door");
  EXPECT_EQ(ev[0].subject, "door_two");
  EXPECT_EQ(ev[0].time, 100.25);
  EXPECT_EQ(ev[0].detail, R"({"state":"closed","previous":null,"source":"perception"})");
  EXPECT_EQ(ev[2].detail, R"({"state":"unknown","previous":"closed","source":"cli"})");
}

TEST_F(StateStoreTest, HazardRoundTripUpsertAndRemove) {
  StateStore s(db_);
  HazardRecord h{"h1", "spill", "kitchen", hazard::Circle{1.0, 2.0, 0.5}, 0.5, "perception", 10.0};
  const auto a = s.put_hazard(h);
  s.put_hazard({"h0", "box", "hall", hazard::Box{{0, 0, 0.5}, {1, 1, 1}, 0.25}, 1.0, "cli", 11.0});
  h.confidence = 0.75;
  h.shape = hazard::Circle{1.5, 2.0, 0.5};
  const auto b = s.put_hazard(h);
  EXPECT_LT(a, b);
  auto hz = s.hazards();
  ASSERT_EQ(hz.size(), 2u);
  EXPECT_EQ(hz[0].id, "h0");
  EXPECT_EQ(hz[1].id, "h1");
  EXPECT_EQ(hz[1].kind, "spill");
  EXPECT_EQ(hz[1].room, "kitchen");
  EXPECT_EQ(hz[1].shape, (HazardShape{hazard::Circle{1.5, 2.0, 0.5}}));
  EXPECT_EQ(hz[0].shape, (HazardShape{hazard::Box{{0, 0, 0.5}, {1, 1, 1}, 0.25}}));
  EXPECT_EQ(hz[1].confidence, 0.75);
  EXPECT_EQ(hz[1].source, "perception");
  EXPECT_EQ(hz[1].time, 10.0);

  const auto ev = s.events();
  ASSERT_EQ(ev.size(), 3u);
  EXPECT_EQ(ev[0].kind, "hazard_added");
  EXPECT_EQ(ev[0].detail,
            R"j({"kind":"spill","room":"kitchen","shape":"circle","center":[1.0,2.0],"radius":0.5,)j"
            R"j("confidence":0.5,)j"
            R"j("source":"perception","replaced":false})j");
  EXPECT_NE(ev[2].detail.find(R"("replaced":true)"), std::string::npos);

  EXPECT_EQ(s.remove_hazard("nope", "cli", 12.0), 0);
  EXPECT_EQ(s.events().size(), 3u);  // nothing written for an absent hazard
  const auto c = s.remove_hazard("h1", "cli", 12.0);
  EXPECT_EQ(c, 4);
  hz = s.hazards();
  ASSERT_EQ(hz.size(), 1u);
  EXPECT_EQ(hz[0].id, "h0");
  const auto last = s.events().back();
  EXPECT_EQ(last.kind, "hazard_removed");
  EXPECT_EQ(last.subject, "h1");
  EXPECT_EQ(last.detail, R"({"kind":"spill","room":"kitchen","source":"cli"})");
}

TEST_F(StateStoreTest, SightingKeepsLastSeen) {
  StateStore s(db_);
  s.record_sighting({"maria", "kitchen", 5.0, "perception"});
  s.record_sighting({"ana", "hall", 6.0, "perception"});
  s.record_sighting({"maria", "bedroom", 7.0, "cli"});
  const auto seen = s.sightings();
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].person, "ana");
  EXPECT_EQ(seen[1].person, "maria");
  EXPECT_EQ(seen[1].room, "bedroom");
  EXPECT_EQ(seen[1].time, 7.0);
  EXPECT_EQ(seen[1].source, "cli");
  const auto ev = s.events();
  ASSERT_EQ(ev.size(), 3u);
  EXPECT_EQ(ev[2].kind, "person_seen");
  EXPECT_EQ(ev[2].subject, "maria");
  EXPECT_EQ(ev[2].detail, R"({"room":"bedroom","source":"cli"})");
}

TEST_F(StateStoreTest, EveryMutationAppendsExactlyOneEvent) {
  StateStore s(db_);
  std::vector<std::int64_t> seqs;
  seqs.push_back(s.set_door({"d1", "open", "cli", 1.0}));
  seqs.push_back(s.put_hazard({"h", "spill", "kitchen", hazard::Circle{0, 0, 1}, 0.9, "perception", 2.0}));
  seqs.push_back(s.record_sighting({"p", "hall", 3.0, "perception"}));
  seqs.push_back(s.remove_hazard("h", "cli", 4.0));
  seqs.push_back(s.forget_person("p", 5.0));
  const auto ev = s.events();
  // forget_person deleted p's sighting event.
  ASSERT_EQ(ev.size(), 4u);
  std::vector<std::string> kinds;
  for (const auto& e : ev) kinds.push_back(e.kind);
  EXPECT_EQ(kinds, (std::vector<std::string>{"door", "hazard_added", "hazard_removed",
                                             "person_forgotten"}));
  EXPECT_EQ(ev.back().seq, seqs.back());
  EXPECT_EQ(s.last_seq(), 5);
  for (std::size_t i = 1; i < seqs.size(); ++i) EXPECT_EQ(seqs[i], seqs[i - 1] + 1);
  RawDb raw(db_);
  EXPECT_EQ(raw.integer("SELECT count(*) FROM event"), 4);
}

TEST_F(StateStoreTest, AppendEventRecordsADecisionWithoutChangingState) {
  StateStore s(db_);
  s.set_door({"d1", "open", "cli", 1.0});
  const auto seq = s.append_event("decision", "medication", R"({"decision":"start","to":"bedroom"})", 2.5);
  EXPECT_EQ(seq, 2);
  EXPECT_EQ(s.append_event("decision", "", "{}", 3.0), 3);
  const auto ev = s.events();
  ASSERT_EQ(ev.size(), 3u);
  EXPECT_EQ(ev[1].kind, "decision");
  EXPECT_EQ(ev[1].subject, "medication");
  EXPECT_EQ(ev[1].detail, R"({"decision":"start","to":"bedroom"})");
  EXPECT_DOUBLE_EQ(ev[1].time, 2.5);
  EXPECT_EQ(ev[2].subject, "");
  ASSERT_EQ(s.doors().size(), 1u);  // no state changed
  EXPECT_TRUE(s.hazards().empty());
  EXPECT_TRUE(s.sightings().empty());
  s = StateStore(db_);  // durable
  EXPECT_EQ(s.events().size(), 3u);
}

TEST_F(StateStoreTest, AppendEventRefusesBadInputAndWritesNothing) {
  StateStore s(db_);
  auto refused = [&](const std::string& kind, const std::string& detail, double t, const char* names) {
    try {
      s.append_event(kind, "x", detail, t);
      ADD_FAILURE() << "accepted " << kind << " " << detail;
    } catch (const StateError& e) {
      EXPECT_EQ(e.code(), Code::InvalidArgument);
      EXPECT_NE(std::string(e.what()).find(names), std::string::npos) << e.what();
    }
  };
  refused("door", "{}", 1.0, "written by the store itself");
  refused("person_seen", "{}", 1.0, "written by the store itself");
  refused("", "{}", 1.0, "kind is empty");
  refused("decision", "[1,2]", 1.0, "not a JSON object");
  refused("decision", "", 1.0, "detail is empty");
  refused("decision", "{}", std::nan(""), "not a finite number");
  EXPECT_EQ(s.last_seq(), 0);
  StateStore ro(db_, StateStore::Options{.read_only = true});
  try {
    ro.append_event("decision", "x", "{}", 1.0);
    ADD_FAILURE() << "a read-only store accepted an event";
  } catch (const StateError& e) {
    EXPECT_EQ(e.code(), Code::ReadOnly);
  }
}

TEST_F(StateStoreTest, SeqsAreNeverReused) {
  StateStore s(db_);
  s.set_door({"d1", "open", "cli", 1.0});
  s.record_sighting({"p", "hall", 2.0, "perception"});  // seq 2, deleted below
  s.forget_person("p", 3.0);                            // seq 3
  EXPECT_EQ(s.set_door({"d1", "closed", "cli", 4.0}), 4);
  EXPECT_EQ(s.last_seq(), 4);
}

TEST_F(StateStoreTest, ReopenPersists) {
  {
    StateStore s(db_);
    s.set_door({"door_one", "closed", "cli", 1.0});
    s.put_hazard({"h1", "spill", "kitchen", hazard::Sphere{{1.0, 2.0, 0.3}, 0.5}, 0.5, "perception", 2.0});
    s.record_sighting({"maria", "kitchen", 3.0, "perception"});
  }
  StateStore s(db_);
  ASSERT_EQ(s.doors().size(), 1u);
  EXPECT_EQ(s.doors()[0].state, "closed");
  ASSERT_EQ(s.hazards().size(), 1u);
  EXPECT_EQ(s.hazards()[0].shape, (HazardShape{hazard::Sphere{{1.0, 2.0, 0.3}, 0.5}}));
  ASSERT_EQ(s.sightings().size(), 1u);
  EXPECT_EQ(s.sightings()[0].room, "kitchen");
  EXPECT_EQ(s.events().size(), 3u);
  EXPECT_EQ(s.set_door({"door_one", "open", "cli", 4.0}), 4);
}

TEST_F(StateStoreTest, MigratesVersion1File) {
  make_v1_file();
  {
    RawDb raw(db_);
    ASSERT_EQ(raw.integer("PRAGMA user_version"), 1);
    ASSERT_EQ(raw.text("PRAGMA journal_mode"), "delete");
  }
  {
    StateStore s(db_);
    EXPECT_EQ(s.schema_version(), StateStore::kSchemaVersion);
    const auto doors = s.doors();
    ASSERT_EQ(doors.size(), 2u);
    EXPECT_EQ(doors[0].door, "door_one");
    EXPECT_EQ(doors[0].state, "open");
    EXPECT_EQ(doors[0].source, "unknown");
    EXPECT_EQ(doors[0].time, 10.0);
    EXPECT_EQ(doors[1].door, "door_two");
    EXPECT_EQ(doors[1].state, "closed");
    EXPECT_EQ(doors[1].source, "unknown");
    EXPECT_EQ(doors[1].time, 20.5);
    EXPECT_TRUE(s.events().empty());
    EXPECT_TRUE(s.hazards().empty());
    EXPECT_EQ(s.set_door({"door_one", "closed", "cli", 30.0}), 1);
    EXPECT_EQ(s.events()[0].detail, R"({"state":"closed","previous":"open","source":"cli"})");
  }
  RawDb raw(db_);
  EXPECT_EQ(raw.integer("PRAGMA user_version"), StateStore::kSchemaVersion);
  EXPECT_EQ(raw.text("PRAGMA journal_mode"), "wal");
  EXPECT_EQ(raw.text("PRAGMA integrity_check"), "ok");
  // Opening again is a no-op.
  StateStore again(db_);
  EXPECT_EQ(again.doors().size(), 2u);
}

// Version 2 as released: the event log's kinds fixed by a CHECK.
constexpr const char* kV2Schema =
    "CREATE TABLE door_state(door TEXT PRIMARY KEY, "
    "state TEXT CHECK(state IN ('open','closed','unknown')), time REAL, "
    "source TEXT NOT NULL DEFAULT 'unknown');"
    "CREATE TABLE hazard(id TEXT PRIMARY KEY NOT NULL, kind TEXT NOT NULL, room TEXT NOT NULL, "
    "shape TEXT NOT NULL, confidence REAL NOT NULL CHECK(confidence >= 0 AND confidence <= 1), "
    "source TEXT NOT NULL, time REAL NOT NULL);"
    "CREATE TABLE person_seen(person TEXT PRIMARY KEY NOT NULL, room TEXT NOT NULL, time REAL NOT NULL, "
    "source TEXT NOT NULL);"
    "CREATE TABLE event(seq INTEGER PRIMARY KEY AUTOINCREMENT, time REAL NOT NULL, kind TEXT NOT NULL "
    "CHECK(kind IN ('door','hazard_added','hazard_removed','person_seen','person_forgotten')), "
    "subject TEXT NOT NULL, detail TEXT NOT NULL);"
    "CREATE INDEX event_by_time ON event(time);"
    "CREATE INDEX event_by_subject ON event(subject);"
    "PRAGMA user_version = 2;";

TEST_F(StateStoreTest, MigratesVersion2EventLogKeepingSeqs) {
  {
    RawDb raw(db_);
    raw.exec(kV2Schema);
    raw.exec(
        "INSERT INTO door_state VALUES ('door_one', 'closed', 10.0, 'cli');"
        "INSERT INTO event(seq, time, kind, subject, detail) VALUES "
        "(1, 10.0, 'door', 'door_one', '{}'), (5, 11.0, 'person_seen', 'ana', '{\"room\":\"kitchen\"}');"
        "UPDATE sqlite_sequence SET seq = 7 WHERE name = 'event';");  // 6, 7 were forgotten
  }
  StateStore s(db_);
  EXPECT_EQ(s.schema_version(), StateStore::kSchemaVersion);
  const auto ev = s.events();
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].seq, 1);
  EXPECT_EQ(ev[1].seq, 5);
  EXPECT_EQ(ev[1].detail, R"({"room":"kitchen"})");
  EXPECT_EQ(s.last_seq(), 7);
  EXPECT_EQ(s.append_event("decision", "medication", "{}", 12.0), 8);
  EXPECT_EQ(s.set_door({"door_one", "open", "cli", 13.0}), 9);
  RawDb raw(db_);
  EXPECT_EQ(raw.text("PRAGMA integrity_check"), "ok");
  EXPECT_EQ(raw.integer("SELECT count(*) FROM sqlite_master WHERE name IN ('event_by_time', 'event_by_subject')"), 2);
}

TEST_F(StateStoreTest, FailedMigrationRollsBack) {
  make_v1_file();
  {
    RawDb raw(db_);
    raw.exec("CREATE TABLE hazard(x)");  // step 2 cannot create its table
  }
  EXPECT_THROW(StateStore{db_}, StateError);
  RawDb raw(db_);
  EXPECT_EQ(raw.integer("PRAGMA user_version"), 1);
  EXPECT_EQ(raw.integer("SELECT count(*) FROM door_state"), 2);
  EXPECT_EQ(
      raw.integer("SELECT count(*) FROM pragma_table_info('door_state') WHERE name = 'source'"), 0);
  EXPECT_EQ(raw.integer("SELECT count(*) FROM sqlite_schema WHERE name = 'event'"), 0);
}

TEST_F(StateStoreTest, NewerVersionRefusedAndUnchanged) {
  {
    RawDb raw(db_);
    raw.exec(
        "CREATE TABLE door_state(door TEXT PRIMARY KEY, state TEXT, time REAL, source TEXT);"
        "INSERT INTO door_state VALUES ('d', 'open', 1.0, 'cli');"
        "PRAGMA user_version = " + std::to_string(StateStore::kSchemaVersion + 1) + ";");
  }
  const auto before = read_bytes(db_);
  const auto e = expect_state_error([&] { StateStore s(db_); }, Code::TooNew, db_);
  const std::string msg = e.what();
  EXPECT_NE(msg.find("version " + std::to_string(StateStore::kSchemaVersion + 1)), std::string::npos) << msg;
  EXPECT_NE(msg.find("version " + std::to_string(StateStore::kSchemaVersion)), std::string::npos) << msg;
  EXPECT_NE(msg.find("upgrade Hestia"), std::string::npos) << msg;
  EXPECT_EQ(read_bytes(db_), before);
  // Read-only too.
  expect_state_error([&] { StateStore s(db_, {.read_only = true}); }, Code::TooNew, db_);
  EXPECT_EQ(read_bytes(db_), before);
}

TEST_F(StateStoreTest, RandomBytesRefusedAndUnchanged) {
  std::string junk;
  for (int i = 0; i < 8192; ++i) junk += static_cast<char>((i * 7919 + 13) % 251);
  write_bytes(db_, junk);
  const auto e = expect_state_error([&] { StateStore s(db_); }, Code::Corrupt, db_);
  EXPECT_NE(std::string(e.what()).find("move it aside"), std::string::npos) << e.what();
  EXPECT_EQ(read_bytes(db_), junk);
}

TEST_F(StateStoreTest, GarbageAfterSqliteHeaderRefusedAndUnchanged) {
  std::string junk("SQLite format 3\0", 16);
  for (int i = 0; i < 8192; ++i) junk += static_cast<char>((i * 31 + 7) % 256);
  write_bytes(db_, junk);
  expect_state_error([&] { StateStore s(db_); }, Code::Corrupt, db_);
  EXPECT_EQ(read_bytes(db_), junk);
}

TEST_F(StateStoreTest, TruncatedFileRefusedAndUnchanged) {
  make_filled_file();
  auto bytes = read_bytes(db_);
  ASSERT_GT(bytes.size(), 4u * 4096);
  bytes.resize(bytes.size() / 2);
  write_bytes(db_, bytes);
  expect_state_error([&] { StateStore s(db_); }, Code::Corrupt, db_);
  EXPECT_EQ(read_bytes(db_), bytes);
}

TEST_F(StateStoreTest, GarbledPagesRefusedAndUnchanged) {
  make_filled_file();
  auto bytes = read_bytes(db_);
  ASSERT_GT(bytes.size(), 4u * 4096);
  for (std::size_t i = 2 * 4096; i < 6 * 4096; ++i)
    bytes[i] = static_cast<char>(i * 13);  // pages 3-6
  write_bytes(db_, bytes);
  expect_state_error([&] { StateStore s(db_); }, Code::Corrupt, db_);
  EXPECT_EQ(read_bytes(db_), bytes);
}

TEST_F(StateStoreTest, EmptyFileRefusedAndUnchanged) {
  write_bytes(db_, "");
  const auto e = expect_state_error([&] { StateStore s(db_); }, Code::Corrupt, db_);
  EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos) << e.what();
  EXPECT_EQ(fs::file_size(db_), 0u);
}

TEST_F(StateStoreTest, ForeignSqliteDatabasesRefused) {
  {
    RawDb raw(db_);
    raw.exec("CREATE TABLE recipes(name TEXT)");
  }
  const auto before = read_bytes(db_);
  expect_state_error([&] { StateStore s(db_); }, Code::Corrupt, db_);
  EXPECT_EQ(read_bytes(db_), before);

  const fs::path other = dir_ / "other.db";
  {
    RawDb raw(other);
    raw.exec("CREATE TABLE recipes(name TEXT); PRAGMA user_version = 2;");
  }
  const auto before2 = read_bytes(other);
  const auto e = expect_state_error([&] { StateStore s(other); }, Code::Corrupt, other);
  EXPECT_NE(std::string(e.what()).find("not the tables"), std::string::npos) << e.what();
  EXPECT_EQ(read_bytes(other), before2);
}

TEST_F(StateStoreTest, LockedFileRefusedWithinBusyTimeout) {
  { StateStore s(db_); }
  RawDb other(db_);
  other.exec(
      "BEGIN IMMEDIATE; INSERT INTO door_state(door, state, time, source) VALUES ('x', 'open', 1, "
      "'raw');");
  const auto t0 = std::chrono::steady_clock::now();
  const auto e =
      expect_state_error([&] { StateStore s(db_, {.busy_timeout_ms = 300}); }, Code::Locked, db_);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t0)
          .count();
  EXPECT_GE(ms, 250);
  EXPECT_LT(ms, 3000);
  EXPECT_NE(std::string(e.what()).find("300 ms"), std::string::npos) << e.what();
  other.exec("ROLLBACK");
  EXPECT_NO_THROW(StateStore(db_, {.busy_timeout_ms = 300}));
}

TEST_F(StateStoreTest, WriteWhileLockedFailsAndWritesNothing) {
  StateStore s(db_, {.busy_timeout_ms = 200});
  s.set_door({"d", "open", "cli", 1.0});
  RawDb other(db_);
  other.exec("BEGIN IMMEDIATE");
  const auto t0 = std::chrono::steady_clock::now();
  expect_state_error([&] { s.set_door({"d", "closed", "cli", 2.0}); }, Code::Locked, db_);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t0)
          .count();
  EXPECT_GE(ms, 150);
  EXPECT_LT(ms, 3000);
  EXPECT_EQ(s.doors()[0].state, "open");  // readers are not blocked (WAL)
  other.exec("COMMIT");
  EXPECT_EQ(s.events().size(), 1u);
  EXPECT_EQ(s.set_door({"d", "closed", "cli", 3.0}), 2);
}

TEST_F(StateStoreTest, ReadOnlyOptionRefusesWrites) {
  {
    StateStore s(db_);
    s.set_door({"d", "open", "cli", 1.0});
  }
  const auto before = read_bytes(db_);
  StateStore ro(db_, {.read_only = true});
  EXPECT_TRUE(ro.read_only());
  ASSERT_EQ(ro.doors().size(), 1u);
  EXPECT_EQ(ro.events().size(), 1u);
  const auto e = expect_state_error(
      [&] {
        ro.set_door({"d", "closed", "cli", 2.0});
      },
      Code::ReadOnly, db_);
  EXPECT_NE(std::string(e.what()).find("read-only"), std::string::npos) << e.what();
  expect_state_error(
      [&] {
        ro.put_hazard({"h", "k", "r", hazard::Circle{0, 0, 1}, 1.0, "cli", 1.0});
      },
      Code::ReadOnly, db_);
  expect_state_error([&] { ro.remove_hazard("h", "cli", 1.0); }, Code::ReadOnly, db_);
  expect_state_error([&] { ro.record_sighting({"p", "r", 1.0, "cli"}); }, Code::ReadOnly, db_);
  expect_state_error([&] { ro.forget_person("p", 1.0); }, Code::ReadOnly, db_);
  EXPECT_EQ(ro.doors()[0].state, "open");
  EXPECT_EQ(read_bytes(db_), before);
}

TEST_F(StateStoreTest, ReadOnlyOptionDoesNotCreateOrMigrate) {
  const fs::path absent = dir_ / "sub" / "state.db";
  expect_state_error([&] { StateStore s(absent, {.read_only = true}); }, Code::NotFound, absent);
  EXPECT_FALSE(fs::exists(dir_ / "sub"));

  make_v1_file();
  expect_state_error([&] { StateStore s(db_, {.read_only = true}); }, Code::NeedsMigration, db_);
  RawDb raw(db_);
  EXPECT_EQ(raw.integer("PRAGMA user_version"), 1);
}

TEST_F(StateStoreTest, WriteProtectedFileRefused) {
  if (::geteuid() == 0) GTEST_SKIP() << "running as root: chmod does not stop root from writing";
  { StateStore s(db_); }
  fs::permissions(db_, fs::perms::owner_read);
  expect_state_error([&] { StateStore s(db_); }, Code::ReadOnly, db_);
}

TEST_F(StateStoreTest, WriteProtectedFolderRefused) {
  if (::geteuid() == 0) GTEST_SKIP() << "running as root: chmod does not stop root from writing";
  const fs::path locked = dir_ / "locked";
  fs::create_directory(locked);
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
  const fs::path file = locked / "state.db";
  expect_state_error([&] { StateStore s(file); }, Code::Permission, file);
  EXPECT_FALSE(fs::exists(file));
}

TEST_F(StateStoreTest, DirectoryPathRefused) {
  const fs::path folder = dir_ / "folder.db";
  fs::create_directory(folder);
  const auto e = expect_state_error([&] { StateStore s(folder); }, Code::NotAFile, folder);
  EXPECT_NE(std::string(e.what()).find("directory"), std::string::npos) << e.what();
  EXPECT_TRUE(fs::is_directory(folder));
  EXPECT_TRUE(fs::is_empty(folder));
}

TEST_F(StateStoreTest, ParentThatIsAFileRefused) {
  write_bytes(dir_ / "plain", "x");
  const fs::path file = dir_ / "plain" / "state.db";
  expect_state_error([&] { StateStore s(file); }, Code::NotAFile, file);
}

TEST_F(StateStoreTest, InvalidInputsRejectedNamingTheValue) {
  StateStore s(db_);
  auto msg = [&](auto&& f) {
    try {
      f();
    } catch (const StateError& e) {
      EXPECT_EQ(e.code(), Code::InvalidArgument) << e.what();
      return std::string(e.what());
    }
    ADD_FAILURE() << "no StateError";
    return std::string();
  };
  EXPECT_NE(msg([&] {
              s.set_door({"door_one", "ajar", "cli", 1.0});
            }).find("'ajar'"),
            std::string::npos);
  EXPECT_NE(msg([&] {
              s.set_door({"", "open", "cli", 1.0});
            }).find("door name is empty"),
            std::string::npos);
  EXPECT_NE(msg([&] {
              s.set_door({"d", "open", "", 1.0});
            }).find("source is empty"),
            std::string::npos);
  EXPECT_NE(msg([&] {
              s.set_door({"d", "open", "cli", std::nan("")});
            }).find("not a finite"),
            std::string::npos);
  msg([&] { s.set_door({"d", "open", "cli", std::numeric_limits<double>::infinity()}); });
  msg([&] { s.set_door({"bad\xff", "open", "cli", 1.0}); });
  msg([&] { s.set_door({"two\nlines", "open", "cli", 1.0}); });
  msg([&] { s.set_door({std::string(StateStore::kMaxNameBytes + 1, 'd'), "open", "cli", 1.0}); });
  EXPECT_NE(msg([&] {
              s.put_hazard({"h", "spill", "kitchen", hazard::Circle{0, 0, 1}, 1.5, "cli", 1.0});
            }).find("confidence"),
            std::string::npos);
  msg([&] { s.put_hazard({"h", "spill", "kitchen", hazard::Circle{0, 0, 1}, std::nan(""), "cli", 1.0}); });
  // Shapes are checked as the rules check them.
  EXPECT_NE(msg([&] { s.put_hazard({"h", "spill", "kitchen", hazard::Circle{0, 0, 0}, 0.5, "cli", 1.0}); })
                .find("radius must be > 0"),
            std::string::npos);
  msg([&] { s.put_hazard({"h", "spill", "kitchen", hazard::Polygon{{{0, 0}, {1, 1}}}, 0.5, "cli", 1.0}); });
  msg([&] {
    s.put_hazard({"h", "spill", "kitchen", hazard::Box{{0, 0, 0}, {1, 1, 1}, std::nan("")}, 0.5, "cli", 1.0});
  });
  msg([&] {
    s.put_hazard({"h", "spill", "kitchen", hazard::Sphere{{0, 0, 0}, -1}, 0.5, "cli", 1.0});
  });
  msg([&] { s.record_sighting({"", "hall", 1.0, "cli"}); });
  msg([&] { s.remove_hazard("", "cli", 1.0); });
  msg([&] { s.forget_person("", 1.0); });
  msg([&] { s.events(std::nan("")); });
  EXPECT_TRUE(s.events().empty());
  // Names may be any UTF-8.
  EXPECT_GT(s.put_hazard({"h", "spill", "cocina_ñ", hazard::Polygon{{{0, 0}, {1, 1}, {0, 1}}}, 0.5, "cli", 1.0}),
            0);
  EXPECT_EQ(s.hazards()[0].room, "cocina_ñ");
  expect_state_error([&] { StateStore t(dir_ / "x.db", {.busy_timeout_ms = -1}); },
                     Code::InvalidArgument, dir_ / "x.db");
}

TEST_F(StateStoreTest, JsonDetailIsEscaped) {
  StateStore s(db_);
  s.set_door({"d", "open", "cli \"quoted\" \\ back", 1.0});
  EXPECT_EQ(s.events()[0].detail,
            R"({"state":"open","previous":null,"source":"cli \"quoted\" \\ back"})");
  s.put_hazard({"h", "spill \"wet\"", "kitchen", hazard::Circle{0, 0, 1}, 0.25, "cli", 1.0});
  EXPECT_NE(s.events()[1].detail.find(R"("kind":"spill \"wet\"")"), std::string::npos) << s.events()[1].detail;
  s.append_event("decision", "", "{\"why\":\"a\\tb\"}", 1.0);  // stored as given
  EXPECT_EQ(s.events()[2].detail, "{\"why\":\"a\\tb\"}");
}

TEST_F(StateStoreTest, EventsSinceAndLimit) {
  StateStore s(db_);
  for (int i = 0; i < 10; ++i)
    s.set_door({"d" + std::to_string(i % 3), i % 2 ? "open" : "closed", "cli", 100.0 + i});
  EXPECT_EQ(s.events().size(), 10u);
  auto ev = s.events(105.0);
  ASSERT_EQ(ev.size(), 5u);
  EXPECT_EQ(ev.front().time, 105.0);  // inclusive
  EXPECT_EQ(ev.front().seq, 6);
  ev = s.events(105.5, 2);  // the newest 2 of seq 7..10, still in seq order (issue #14)
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].seq, 9);
  EXPECT_EQ(ev[1].seq, 10);
  EXPECT_TRUE(s.events(1000.0).empty());
  EXPECT_TRUE(s.events(-1.0, 0).empty());
  EXPECT_EQ(s.events(std::numeric_limits<double>::lowest()).size(), 10u);
  // Ordered by seq even if the callers' times are not monotonic.
  s.set_door({"d0", "open", "cli", 50.0});
  ev = s.events();
  EXPECT_EQ(ev.back().seq, 11);
  EXPECT_EQ(ev.back().time, 50.0);
  EXPECT_EQ(s.events(100.0).size(), 10u);
}

TEST_F(StateStoreTest, ForgetPersonRemovesTheNameFromTheFileBytes) {
  const std::string name = "Zebedee_Quist";
  const std::string other = "Ottilie_Marsh";
  StateStore s(db_);
  s.set_door({"door_one", "open", "cli", 1.0});
  constexpr int kRounds = 150;  // each a commit with fsync: a few ms
  for (int i = 0; i < kRounds; ++i) {
    s.record_sighting({name, "room_" + std::to_string(i % 5), 10.0 + i, "perception"});
    s.record_sighting({other, "room_" + std::to_string(i % 3), 10.5 + i, "perception"});
    if (i % 20 == 0)
      s.put_hazard({"h" + std::to_string(i), "spill", "kitchen", hazard::Circle{0, 0, 1}, 0.5, "perception",
                    11.0 + i});
  }
  ASSERT_NE(read_bytes(db_).find(name) + read_bytes(db_.string() + "-wal").find(name),
            2 * std::string::npos);
  const auto events_before = s.events().size();

  const auto seq = s.forget_person(name, 1000.0);
  EXPECT_GT(seq, 0);

  // Gone from the current state and the log...
  const auto seen = s.sightings();
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].person, other);
  const auto ev = s.events();
  EXPECT_EQ(ev.size(), events_before - kRounds + 1);
  for (const auto& e : ev) {
    EXPECT_NE(e.subject, name);
    EXPECT_EQ(e.detail.find(name), std::string::npos);
  }
  EXPECT_EQ(ev.back().kind, "person_forgotten");
  EXPECT_EQ(ev.back().subject, "");
  EXPECT_EQ(ev.back().detail, R"({"sightings":1,"events":)" + std::to_string(kRounds) + R"(,"samples":0})");
  // ...and from the bytes of the file and its WAL, while the store is open.
  const auto db_bytes = read_bytes(db_);
  const auto wal_bytes = read_bytes(db_.string() + "-wal");
  EXPECT_EQ(db_bytes.find(name), std::string::npos);
  EXPECT_EQ(wal_bytes.find(name), std::string::npos);
  EXPECT_EQ(db_bytes.find("Zebedee"), std::string::npos);
  // Other people's data stays.
  EXPECT_NE(db_bytes.find(other), std::string::npos);
  EXPECT_EQ(s.hazards().size(), 8u);
  EXPECT_EQ(s.doors().size(), 1u);
  // Still a sound file, and still usable.
  {
    RawDb raw(db_);
    EXPECT_EQ(raw.text("PRAGMA integrity_check"), "ok");
  }
  s.record_sighting({other, "hall", 2000.0, "cli"});
  EXPECT_EQ(read_bytes(db_).find(name), std::string::npos);
}

TEST_F(StateStoreTest, ForgetMatchesWholeNamesOnly) {
  StateStore s(db_);
  s.record_sighting({"ann", "hall", 1.0, "perception"});
  s.record_sighting({"joanna", "hall", 2.0, "perception"});
  s.put_hazard(
      {"h", "spill", "kitchen", hazard::Circle{0, 0, 1}, 0.5, "ann", 3.0});  // a source that is the name
  s.forget_person("ann", 4.0);
  const auto seen = s.sightings();
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].person, "joanna");
  const auto ev = s.events();
  ASSERT_EQ(ev.size(), 2u);  // joanna's sighting and the forget event
  EXPECT_EQ(ev[0].subject, "joanna");
  EXPECT_EQ(ev[1].detail, R"({"sightings":1,"events":2,"samples":0})");
  // Current hazard rows are not changed by forgetting.
  EXPECT_EQ(s.hazards().size(), 1u);
  // Forgetting someone unknown still records the request.
  EXPECT_GT(s.forget_person("nobody", 5.0), 0);
}


TEST_F(StateStoreTest, MigratesVersion2FileKeepingEventsAndSeqs) {
  {
    RawDb raw(db_);
    raw.exec(kV2Schema);
    raw.exec(
        "INSERT INTO door_state VALUES ('door_one', 'closed', 5.0, 'cli');"
        "INSERT INTO person_seen VALUES ('ana', 'kitchen', 6.0, 'perception');"
        "INSERT INTO event(time, kind, subject, detail) VALUES "
        "(5.0, 'door', 'door_one', '{\"state\":\"closed\",\"previous\":null,\"source\":\"cli\"}'),"
        "(6.0, 'person_seen', 'ana', '{\"room\":\"kitchen\",\"source\":\"perception\"}'),"
        "(7.0, 'person_seen', 'bo', '{\"room\":\"hall\",\"source\":\"perception\"}');"
        "DELETE FROM event WHERE seq = 3;");  // as forget_person leaves it: seq 3 used, gone
    ASSERT_EQ(raw.integer("SELECT seq FROM sqlite_sequence WHERE name = 'event'"), 3);
  }
  {
    StateStore s(db_);
    EXPECT_EQ(s.schema_version(), StateStore::kSchemaVersion);
    const auto ev = s.events();
    ASSERT_EQ(ev.size(), 2u);
    EXPECT_EQ(ev[0].seq, 1);
    EXPECT_EQ(ev[1].seq, 2);
    EXPECT_EQ(ev[1].subject, "ana");
    EXPECT_EQ(s.last_seq(), 3);
    EXPECT_TRUE(s.persons().empty());
    ASSERT_EQ(s.sightings().size(), 1u);
    // The new event kind is accepted, and seq 3 is not reused.
    EXPECT_EQ(s.enroll_person({"ana", "Ana", 8.0}, {{"ana", "x", {1.0f, 0.0f}, "", 8.0}}, "cli"), 4);
  }
  RawDb raw(db_);
  EXPECT_EQ(raw.integer("PRAGMA user_version"), StateStore::kSchemaVersion);
  EXPECT_EQ(raw.text("PRAGMA integrity_check"), "ok");
  EXPECT_EQ(raw.integer("SELECT count(*) FROM sqlite_schema WHERE name = 'event_v3'"), 0);
  EXPECT_EQ(raw.integer("SELECT count(*) FROM sqlite_schema WHERE name IN ('event_by_time', 'event_by_subject')"), 2);
  // The rebuilt table takes any kind (append_event's decisions) but an empty one.
  EXPECT_THROW(raw.exec("INSERT INTO event(time, kind, subject, detail) VALUES (1, '', '', '{}')"),
               std::runtime_error);
}

TEST_F(StateStoreTest, MigrationFromVersion2RollsBackOnFailure) {
  {
    RawDb raw(db_);
    raw.exec(kV2Schema);
    raw.exec("INSERT INTO event(time, kind, subject, detail) VALUES (1.0, 'door', 'd', '{}');");
    raw.exec("CREATE TABLE person(x)");  // step 3 cannot create its table
  }
  EXPECT_THROW(StateStore{db_}, StateError);
  RawDb raw(db_);
  EXPECT_EQ(raw.integer("PRAGMA user_version"), 2);
  EXPECT_EQ(raw.integer("SELECT count(*) FROM event"), 1);
  EXPECT_EQ(raw.integer("SELECT count(*) FROM sqlite_schema WHERE name = 'person_sample'"), 0);
}

TEST_F(StateStoreTest, EnrolRoundTripAndAddMoreSamples) {
  StateStore s(db_);
  const std::vector<float> f1{0.25f, -1.5f, 3.0f}, f2{1.0f, 2.0f, 3.5f};
  const auto seq = s.enroll_person({"ana", "Ana María", 10.0},
                                   {{"ana", "lbp", f1, "", 10.0}, {"ana", "lbp", f2, "PNGBYTES", 10.5}}, "cli");
  EXPECT_EQ(seq, 1);
  s.enroll_person({"bo", "Bo", 11.0}, {{"bo", "onnx-1", {9.0f}, "", 11.0}}, "cli");
  s.enroll_person({"ana", "Ana", 12.0}, {{"ana", "lbp", f2, "", 12.0}}, "cli");  // more, renamed
  const auto ps = s.persons();
  ASSERT_EQ(ps.size(), 2u);
  EXPECT_EQ(ps[0].id, "ana");
  EXPECT_EQ(ps[0].name, "Ana");
  EXPECT_EQ(ps[0].time, 10.0);  // first enrolled
  EXPECT_EQ(ps[0].samples, 3u);
  EXPECT_EQ(ps[1].samples, 1u);
  const auto lbp = s.person_samples("lbp");
  ASSERT_EQ(lbp.size(), 3u);
  EXPECT_EQ(lbp[0].feature, f1);
  EXPECT_EQ(lbp[0].image, "");
  EXPECT_EQ(lbp[1].feature, f2);
  EXPECT_EQ(lbp[1].image, "PNGBYTES");
  EXPECT_EQ(s.person_samples().size(), 4u);
  EXPECT_TRUE(s.person_samples("other").empty());
  const auto ev = s.events();
  ASSERT_EQ(ev.size(), 3u);
  EXPECT_EQ(ev[0].kind, "person_enrolled");
  EXPECT_EQ(ev[0].subject, "ana");
  EXPECT_EQ(ev[0].detail,
            R"({"name":"Ana María","samples":2,"images":1,"extractor":"lbp","new":true,"source":"cli"})");
  EXPECT_NE(ev[2].detail.find(R"("new":false)"), std::string::npos);
  // Bad input writes nothing.
  expect_state_error([&] { s.enroll_person({"", "X", 1.0}, {}, "cli"); }, Code::InvalidArgument, db_);
  expect_state_error([&] { s.enroll_person({"x", "X", 1.0}, {{"x", "lbp", {}, "", 1.0}}, "cli"); },
                     Code::InvalidArgument, db_);
  expect_state_error(
      [&] { s.enroll_person({"x", "X", 1.0}, {{"x", "lbp", {std::nanf("")}, "", 1.0}}, "cli"); },
      Code::InvalidArgument, db_);
  EXPECT_EQ(s.persons().size(), 2u);
  EXPECT_EQ(s.events().size(), 3u);
}

TEST_F(StateStoreTest, ForgetEnrolledPersonRemovesSamplesImagesAndBothNamesFromTheBytes) {
  const std::string id = "zebedee_quist", name = "Zebedee Quist", image = "IMAGE_OF_ZEBEDEE_FACE";
  StateStore s(db_);
  std::vector<PersonSample> samples;
  for (int i = 0; i < 40; ++i) samples.push_back({id, "lbp", std::vector<float>(64, 0.5f + i), image, 1.0});
  s.enroll_person({id, name, 1.0}, samples, "cli");
  s.enroll_person({"ottilie", "Ottilie Marsh", 2.0}, {{"ottilie", "lbp", std::vector<float>(64, 0.25f), "", 2.0}},
                  "cli");
  s.record_sighting({id, "kitchen", 3.0, "perception"});
  // The name in some other event's detail: a hazard they reported, since
  // removed (a current hazard row is not changed by forgetting).
  s.put_hazard({"h1", "spill", "kitchen", hazard::Circle{0, 0, 1}, 0.5, name, 4.0});
  s.remove_hazard("h1", "cli", 4.5);
  EXPECT_EQ(mode_of(db_), 0600u);
  EXPECT_EQ(mode_of(db_.string() + "-wal"), 0600u);

  s.forget_person(id, 5.0);
  EXPECT_EQ(s.persons().size(), 1u);
  EXPECT_EQ(s.person_samples().size(), 1u);
  EXPECT_TRUE(s.sightings().empty());
  const auto ev = s.events();
  ASSERT_EQ(ev.size(), 3u);  // ottilie's enrolment, the hazard's removal, the forget event
  EXPECT_EQ(ev[1].kind, "hazard_removed");
  EXPECT_EQ(ev[2].kind, "person_forgotten");
  EXPECT_EQ(ev[2].detail, R"({"sightings":1,"events":3,"samples":40})");
  for (const auto* f : {"", "-wal"}) {
    const auto bytes = read_bytes(db_.string() + f);
    EXPECT_EQ(bytes.find(id), std::string::npos) << f;
    EXPECT_EQ(bytes.find(name), std::string::npos) << f;
    EXPECT_EQ(bytes.find("Zebedee"), std::string::npos) << f;
    EXPECT_EQ(bytes.find(image), std::string::npos) << f;
  }
  EXPECT_NE(read_bytes(db_).find("Ottilie Marsh"), std::string::npos);
  RawDb raw(db_);
  EXPECT_EQ(raw.text("PRAGMA integrity_check"), "ok");
  EXPECT_EQ(raw.integer("SELECT count(*) FROM person_sample WHERE person = 'zebedee_quist'"), 0);
}

// Enrolled people as the rules see them: person/2 for new people (not for
// people the facts declare), sightings and person_location/3, replay on
// reopening, and forgetting in the engine as well as in the file.
TEST_F(StateStoreTest, KnowledgeBaseMakesEnrolledPeopleFacts) {
  KnowledgeBase::Options o;
  o.state = db_;
  {
    KnowledgeBase kb(o);
    Engine& e = kb.engine();
    EXPECT_FALSE(e.first("house:person(bo, _)"));
    EXPECT_THROW(kb.record_sighting({"bo", "kitchen", 5.0, "perception"}), PrologError);
    kb.enroll_person({"bo", "Bo", 1.0}, {{"bo", "lbp", {1.0f, 2.0f}, "", 1.0}}, "cli");
    kb.enroll_person({"ana", "Ana", 1.0}, {{"ana", "lbp", {3.0f, 4.0f}, "", 1.0}}, "cli");  // declared in the facts
    auto bo = e.first("house:person(bo, N)");
    ASSERT_TRUE(bo);
    EXPECT_EQ((*bo)["N"].to_prolog(), "\"Bo\"");
    auto n = e.first("aggregate_all(count, house:person(ana, _), C)");
    ASSERT_TRUE(n);
    EXPECT_EQ((*n)["C"].as_int(), 1);  // not a second fact
    EXPECT_TRUE(kb.declared_in_facts("ana"));
    EXPECT_FALSE(kb.declared_in_facts("bo"));
    kb.record_sighting({"bo", "kitchen", 5.0, "perception"});
    auto loc = e.first("person_location(bo, R, H)");
    ASSERT_TRUE(loc);
    EXPECT_EQ((*loc)["R"].as_atom(), "kitchen");
  }
  {
    KnowledgeBase kb(o);  // replayed from the file
    Engine& e = kb.engine();
    ASSERT_TRUE(e.first("house:person(bo, _)"));
    ASSERT_TRUE(e.first("person_seen(bo, kitchen, _)"));
    kb.forget_person("bo", 6.0);
    EXPECT_FALSE(e.first("house:person(bo, _)"));
    EXPECT_FALSE(e.first("person_seen(bo, _, _)"));
    kb.forget_person("ana", 7.0);
    EXPECT_TRUE(e.first("house:person(ana, _)"));  // the caretaker's fact stays
    EXPECT_TRUE(kb.store()->persons().empty());
  }
  KnowledgeBase kb(o);
  EXPECT_FALSE(kb.engine().first("house:person(bo, _)"));
  EXPECT_TRUE(kb.warnings().empty());
}

// The object map through the knowledge base: checked against the facts
// before anything is written, replayed on reopening, and an object whose
// room the facts no longer have is kept in the file but skipped, with a
// warning (nothing is lost).
TEST_F(StateStoreTest, KnowledgeBaseObjectMapIsCheckedAndReplayed) {
  KnowledgeBase::Options o;
  o.state = db_;
  {
    KnowledgeBase kb(o);
    EXPECT_THROW(kb.set_objects({{"box_1", "box", "kitchn", 0, 0, 0, 1, 1, 1, 5, "", 0}}, "perception", 1.0),
                 PrologError);
    EXPECT_TRUE(kb.store()->objects().empty());
    EXPECT_TRUE(kb.store()->events().empty());
    kb.set_objects({{"microwave_1", "microwave", "kitchen", -3, 1, 0.9, -2.6, 1.4, 1.2, 400, "", 0}}, "perception",
                   2.0);
    EXPECT_TRUE(kb.engine().first("object(microwave_1, microwave, kitchen, aabb(_, _, _, _, _, _))"));
  }
  {
    KnowledgeBase kb(o);
    EXPECT_TRUE(kb.warnings().empty());
    EXPECT_TRUE(kb.engine().first("objects_in(kitchen, [microwave_1])"));
  }
  {
    StateStore s(db_);  // written by a robot whose house had a garage
    s.replace_objects({{"microwave_1", "microwave", "kitchen", -3, 1, 0.9, -2.6, 1.4, 1.2, 400, "", 0},
                       {"bike_1", "bike", "garage", 9, 9, 0, 10, 10, 1, 80, "", 0}},
                      "perception", 3.0);
  }
  KnowledgeBase kb(o);
  ASSERT_EQ(kb.warnings().size(), 1u);
  EXPECT_NE(kb.warnings()[0].message.find("bike_1"), std::string::npos) << kb.warnings()[0].message;
  EXPECT_TRUE(kb.engine().first("object(microwave_1, _, _, _)"));
  EXPECT_FALSE(kb.engine().first("object(bike_1, _, _, _)"));
  EXPECT_EQ(kb.store()->objects().size(), 2u);
}

TEST_F(StateStoreTest, ManyThreadsAndTwoStoresOnOneFile) {
  StateStore a(db_);
  StateStore b(db_);
  std::vector<std::thread> threads;
  std::vector<std::vector<std::int64_t>> seqs(4);
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      StateStore& s = t % 2 ? a : b;
      for (int i = 0; i < 25; ++i)
        seqs[t].push_back(
            s.set_door({"door_" + std::to_string(t), i % 2 ? "open" : "closed", "cli", 1.0 * i}));
    });
  for (auto& th : threads) th.join();
  std::set<std::int64_t> all;
  for (const auto& v : seqs) all.insert(v.begin(), v.end());
  EXPECT_EQ(all.size(), 100u);
  EXPECT_EQ(*all.begin(), 1);
  EXPECT_EQ(*all.rbegin(), 100);
  EXPECT_EQ(a.events().size(), 100u);
  for (const auto& d : b.doors()) EXPECT_EQ(d.state, "closed");  // i = 24 is the last
}

TEST_F(StateStoreTest, ConcurrentCreationOfOneFile) {
  const fs::path file = dir_ / "new" / "state.db";
  std::atomic<int> ok{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      StateStore s(file);
      s.set_door({"door_" + std::to_string(t), "open", "cli", 1.0});
      ++ok;
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(ok.load(), 4);
  StateStore s(file);
  EXPECT_EQ(s.doors().size(), 4u);
  for (const auto& e : fs::directory_iterator(file.parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".new-"), std::string::npos) << e.path();
}

TEST_F(StateStoreTest, MovedStoreKeepsWorking) {
  StateStore a(db_);
  a.set_door({"d", "open", "cli", 1.0});
  StateStore b(std::move(a));
  EXPECT_EQ(b.doors().size(), 1u);
  EXPECT_EQ(b.path(), db_);
}

TEST(StateStorePath, DataFolderFollowsXdg) {
  EnvGuard xdg("XDG_DATA_HOME");
  EnvGuard home("HOME");
  ::setenv("XDG_DATA_HOME", "/data/xdg", 1);
  EXPECT_EQ(StateStore::legacy_default_path(), fs::path("/data/xdg/hestia/state.db"));
  EXPECT_EQ(StateStore::default_path("/h/flat").parent_path().parent_path(), fs::path("/data/xdg/hestia/houses"));
  ::setenv("XDG_DATA_HOME", "relative/ignored", 1);
  ::setenv("HOME", "/home/robot", 1);
  EXPECT_EQ(StateStore::legacy_default_path(), fs::path("/home/robot/.local/share/hestia/state.db"));
  ::unsetenv("XDG_DATA_HOME");
  EXPECT_EQ(StateStore::data_folder(), fs::path("/home/robot/.local/share/hestia"));
  ::unsetenv("HOME");
  EXPECT_TRUE(StateStore::data_folder().is_absolute());  // from the password database
}

}  // namespace
}  // namespace hestia::kb
