// KnowledgeBase::sync: changes another process commits to the state file
// (here: a second StateStore connection, as a `hestia` CLI command beside a
// running server writes them) reach the engine. Real SQLite files in a
// temporary folder, the real engine and the thesis house.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "hestia/kb/api.hpp"
#include "hestia/kb/knowledge_base.hpp"
#include "hestia/kb/state_store.hpp"

namespace hestia::kb {
namespace {
namespace fs = std::filesystem;

class StateSyncTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("hestia-sync-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    KnowledgeBase::Options o;
    o.state = dir_ / "state.db";
    kb_ = std::make_unique<KnowledgeBase>(o);
    // The other process: its own connection to the same file.
    other_ = std::make_unique<StateStore>(o.state);
  }
  void TearDown() override {
    other_.reset();
    kb_.reset();
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  Engine& e() { return kb_->engine(); }
  // Syncs from `after_` on and moves it past what was read.
  KnowledgeBase::Synced sync() {
    KnowledgeBase::Synced s = kb_->sync(after_);
    if (!s.events.empty()) after_ = s.events.back().seq;
    return s;
  }
  bool enrolled(const std::string& id) {
    const auto people = api::people(e());
    return std::any_of(people.begin(), people.end(), [&](const auto& p) { return p.first == id; });
  }

  fs::path dir_;
  std::unique_ptr<KnowledgeBase> kb_;
  std::unique_ptr<StateStore> other_;
  std::int64_t after_ = 0;
};

TEST_F(StateSyncTest, AnotherConnectionsDoorChangeReachesTheEngine) {
  EXPECT_EQ(api::door_state(e(), "door_one").state, "open");
  const std::int64_t seq = other_->set_door({"door_one", "closed", "cli", 10.0});
  EXPECT_EQ(api::door_state(e(), "door_one").state, "open");  // not before the sync
  const KnowledgeBase::Synced s = sync();
  ASSERT_EQ(s.events.size(), 1u);
  EXPECT_EQ(s.events[0].seq, seq);
  EXPECT_EQ(s.events[0].kind, "door");
  EXPECT_EQ(s.events[0].subject, "door_one");
  EXPECT_TRUE(s.notes.empty());
  const api::DoorStatus d = api::door_state(e(), "door_one");
  EXPECT_EQ(d.state, "closed");
  EXPECT_EQ(d.source, "cli");
  EXPECT_EQ(d.time, 10.0);
  EXPECT_TRUE(sync().events.empty());  // nothing new
}

// Several events on one door in one batch end in the store's state, and a
// change the knowledge base made itself is read back without changing it.
TEST_F(StateSyncTest, ABatchEndsInTheStoresStateAndOwnChangesStay) {
  other_->set_door({"door_one", "closed", "cli", 10.0});
  other_->set_door({"door_one", "open", "cli", 11.0});
  kb_->set_door_state("door_two", "closed", "server", 12.0);
  const KnowledgeBase::Synced s = sync();
  ASSERT_EQ(s.events.size(), 3u);
  EXPECT_LT(s.events[0].seq, s.events[1].seq);
  EXPECT_LT(s.events[1].seq, s.events[2].seq);
  EXPECT_EQ(api::door_state(e(), "door_one").state, "open");
  EXPECT_EQ(api::door_state(e(), "door_one").time, 11.0);
  EXPECT_EQ(api::door_state(e(), "door_two").state, "closed");
  EXPECT_EQ(api::door_state(e(), "door_two").source, "server");
}

TEST_F(StateSyncTest, HazardsAddedAndRemovedElsewhere) {
  other_->put_hazard({"bag1", "obstacle", "corridor", hazard::Circle{4.0, 0.2, 0.3}, 0.9, "perception", 5.0});
  sync();
  auto observed = api::observed_hazards(e());
  ASSERT_EQ(observed.size(), 1u);
  EXPECT_EQ(observed[0].id, "bag1");
  EXPECT_EQ(observed[0].confidence, 0.9);
  other_->remove_hazard("bag1", "cli", 6.0);
  const KnowledgeBase::Synced s = sync();
  ASSERT_EQ(s.events.size(), 1u);
  EXPECT_EQ(s.events[0].kind, "hazard_removed");
  EXPECT_TRUE(api::observed_hazards(e()).empty());
}

TEST_F(StateSyncTest, PeopleEnrolledSeenAndForgottenElsewhere) {
  other_->enroll_person({"zoe", "Zoe", 1.0}, {{"zoe", "lbp", {1.0f}, "", 1.0}}, "cli");
  other_->record_sighting({"zoe", "kitchen", 3.0, "perception"});
  other_->record_sighting({"ana", "bedroom", 4.0, "perception"});
  sync();
  EXPECT_TRUE(enrolled("zoe"));
  auto where = api::person_location(e(), "zoe");
  ASSERT_TRUE(where);
  EXPECT_EQ(where->room, "kitchen");
  // The log keeps no name of a forgotten person: the sync finds them by
  // what the store no longer has. Ana (declared by the facts) stays.
  other_->forget_person("zoe", 5.0);
  const KnowledgeBase::Synced s = sync();
  ASSERT_EQ(s.events.size(), 1u);
  EXPECT_EQ(s.events[0].kind, "person_forgotten");
  EXPECT_FALSE(enrolled("zoe"));
  const auto seen = api::sightings(e());
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].person, "ana");
  EXPECT_TRUE(enrolled("ana"));
}

TEST_F(StateSyncTest, TheObjectMapIsReplacedWhole) {
  other_->replace_objects({{"b", "box", "kitchen", 0, 0, 0, 1, 1, 1, 10, "perception", 1.0}}, "perception", 1.0);
  sync();
  ASSERT_EQ(api::objects(e()).size(), 1u);
  EXPECT_EQ(api::objects(e())[0].label, "box");
  other_->replace_objects({}, "perception", 2.0);
  sync();
  EXPECT_TRUE(api::objects(e()).empty());
}

// A record the facts do not support is skipped with a note, as at replay;
// a decision leaves the engine alone; the limit pages.
TEST_F(StateSyncTest, UnsupportedRecordsAreNotedAndOtherKindsAreOnlyRead) {
  other_->set_door({"door_nine", "closed", "cli", 1.0});
  other_->append_event("decision", "medication", R"({"what":"started"})", 2.0);
  other_->set_door({"door_one", "closed", "cli", 3.0});
  KnowledgeBase::Synced first = kb_->sync(0, 1);
  ASSERT_EQ(first.events.size(), 1u);
  ASSERT_EQ(first.notes.size(), 1u);
  EXPECT_EQ(first.notes[0].code, "not_replayed");
  EXPECT_NE(first.notes[0].message.find("door_nine"), std::string::npos) << first.notes[0].message;
  const KnowledgeBase::Synced rest = kb_->sync(first.events[0].seq);
  ASSERT_EQ(rest.events.size(), 2u);
  EXPECT_EQ(rest.events[0].kind, "decision");
  EXPECT_EQ(rest.events[0].detail, R"({"what":"started"})");
  EXPECT_TRUE(rest.notes.empty());
  EXPECT_EQ(api::door_state(e(), "door_one").state, "closed");
}

TEST(StateSyncNoStore, WithoutAStoreThereIsNothingToSync) {
  KnowledgeBase kb({});
  EXPECT_TRUE(kb.sync(0).events.empty());
}

}  // namespace
}  // namespace hestia::kb
