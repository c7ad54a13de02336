// The event log's retention policy (StateStore::prune_events, issue #15
// "running for months") on real SQLite files in temporary folders: by age,
// by size, in batches while another connection writes, seqs that never go
// back, the log_pruned record, and pruned records gone from the bytes of
// the file and its -wal (the promise `people forget` makes holds for what
// retention deletes too).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "hestia/kb/state_store.hpp"

namespace hestia::kb {
namespace {
namespace fs = std::filesystem;
using Code = StateError::Code;

constexpr double kDay = 86400.0;

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class StateRetentionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("hestia-retention-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    db_ = dir_ / "state.db";
  }
  void TearDown() override { fs::remove_all(dir_); }

  // `n` decision events, one a day from day `first`, each detail `pad` bytes of x.
  static void decisions(StateStore& s, int n, double first = 0, std::size_t pad = 10) {
    for (int i = 0; i < n; ++i)
      s.append_event("decision", "d" + std::to_string(i),
                     nlohmann::json{{"pad", std::string(pad, 'x')}}.dump(), (first + i) * kDay);
  }

  fs::path dir_, db_;
};

TEST_F(StateRetentionTest, DefaultsAre90DaysAnd256MiB) {
  const Retention r;
  EXPECT_DOUBLE_EQ(r.max_age_s, 90 * kDay);
  EXPECT_EQ(r.max_bytes, 256ULL << 20);
}

TEST_F(StateRetentionTest, ByAgeDeletesOlderEventsKeepsNewerAndSeqsGoOn) {
  StateStore s(db_);
  decisions(s, 100);  // days 0..99, seqs 1..100
  Retention r;
  r.max_age_s = 30 * kDay;
  r.batch = 7;  // many batches
  const PrunedEvents p = s.prune_events(r, 100 * kDay);
  // Older than day 70 goes: days 0..69, seqs 1..70.
  EXPECT_EQ(p.by_age, 70);
  EXPECT_EQ(p.by_size, 0);
  EXPECT_EQ(p.through, 70);
  EXPECT_EQ(p.oldest_kept, 71);
  EXPECT_GT(p.bytes_before, p.bytes_after);
  EXPECT_EQ(p.seq, 101);
  EXPECT_EQ(s.pruned_through(), 70);
  EXPECT_EQ(s.first_seq(), 71);
  const auto ev = s.events();
  ASSERT_EQ(ev.size(), 31u);
  EXPECT_EQ(ev.front().seq, 71);
  EXPECT_EQ(ev.back().kind, "log_pruned");
  EXPECT_DOUBLE_EQ(ev.back().time, 100 * kDay);
  const auto detail = nlohmann::json::parse(ev.back().detail);
  EXPECT_EQ(detail["by_age"], 70);
  EXPECT_EQ(detail["through"], 70);
  EXPECT_EQ(detail["oldest_kept"], 71);
  EXPECT_EQ(detail["max_age_s"], 30 * kDay);
  EXPECT_EQ(detail["max_bytes"], 256ULL << 20);
  // Seqs never go back, also after reopening.
  EXPECT_EQ(s.append_event("decision", "", "{}", 101 * kDay), 102);
  s = StateStore(db_);
  EXPECT_EQ(s.last_seq(), 102);
  EXPECT_EQ(s.pruned_through(), 70);
  EXPECT_EQ(s.append_event("decision", "", "{}", 101 * kDay), 103);
}

TEST_F(StateRetentionTest, EverythingPrunedStillNeverReusesASeq) {
  StateStore s(db_);
  decisions(s, 20);
  Retention r;
  r.max_age_s = 1;
  const PrunedEvents p = s.prune_events(r, 1000 * kDay);
  EXPECT_EQ(p.by_age, 20);
  EXPECT_EQ(p.oldest_kept, 21);  // only the log_pruned record is left
  EXPECT_EQ(s.events().size(), 1u);
  EXPECT_EQ(s.set_door({"d", "open", "cli", 1000 * kDay}), 22);
}

TEST_F(StateRetentionTest, BySizeDeletesOldestFirstUntilWithinTheLimit) {
  StateStore s(db_);
  decisions(s, 200, 0, 100);
  const std::uint64_t before = s.event_log_bytes();
  // kind "decision" (8) + subject d0..d199 + {"pad":"x..."} (110) + 16.
  std::uint64_t expected = 0;
  for (int i = 0; i < 200; ++i) expected += 8 + ("d" + std::to_string(i)).size() + 110 + 16;
  EXPECT_EQ(before, expected);
  Retention r;
  r.max_age_s = std::numeric_limits<double>::infinity();  // size only
  r.max_bytes = before / 4;
  r.batch = 13;
  const PrunedEvents p = s.prune_events(r, 200 * kDay);
  EXPECT_EQ(p.by_age, 0);
  EXPECT_GT(p.by_size, 140);
  EXPECT_LE(p.bytes_after, r.max_bytes);
  EXPECT_EQ(p.bytes_before, before);
  // The fewest deleted: keeping one more would be over the limit.
  const auto ev = s.events();
  ASSERT_FALSE(ev.empty());
  EXPECT_EQ(ev.front().seq, p.by_size + 1);
  EXPECT_GT(p.bytes_after + 8 + 4 + 110 + 16, r.max_bytes);
  for (std::size_t i = 1; i + 1 < ev.size(); ++i) EXPECT_EQ(ev[i].seq, ev[i - 1].seq + 1);  // the newest, in one run
  const auto detail = nlohmann::json::parse(ev.back().detail);
  EXPECT_TRUE(detail["max_age_s"].is_null());
  EXPECT_EQ(detail["by_size"], p.by_size);
}

TEST_F(StateRetentionTest, NothingToPruneWritesNothing) {
  StateStore s(db_);
  decisions(s, 5, 99);
  const PrunedEvents p = s.prune_events(Retention{}, 100 * kDay);
  EXPECT_EQ(p.by_age + p.by_size, 0);
  EXPECT_EQ(p.seq, 0);
  EXPECT_EQ(p.oldest_kept, 1);
  EXPECT_EQ(s.last_seq(), 5);
  EXPECT_EQ(s.pruned_through(), 0);
  EXPECT_EQ(s.meta("pruned_through"), "");
}

TEST_F(StateRetentionTest, PrunesInBatchesWhileAnotherConnectionWrites) {
  StateStore s(db_);
  decisions(s, 600);
  StateStore w(db_);  // another connection, opened before the prune starts
  std::atomic<bool> done{false};
  std::atomic<int> written{0};
  std::vector<std::int64_t> seqs;
  std::thread writer([&] {
    while (!done) {
      seqs.push_back(w.set_door({"d", seqs.size() % 2 ? "open" : "closed", "cli", 1e9}));
      ++written;
    }
  });
  while (written == 0) std::this_thread::yield();
  Retention r;
  r.max_age_s = 200 * kDay;
  r.batch = 10;  // 40 batches, the writer's commits between them
  const PrunedEvents p = s.prune_events(r, 600 * kDay);
  done = true;
  writer.join();
  EXPECT_EQ(p.by_age, 400);  // days 0..399
  ASSERT_FALSE(seqs.empty());
  for (std::size_t i = 1; i < seqs.size(); ++i) EXPECT_GT(seqs[i], seqs[i - 1]);
  // Every door change the writer committed is still there.
  std::size_t doors = 0;
  for (const auto& e : s.events())
    if (e.kind == "door") ++doors;
  EXPECT_EQ(doors, seqs.size());
  EXPECT_EQ(s.first_seq(), 401);
}

TEST_F(StateRetentionTest, ACancelledPruneStopsBeforeItsNextBatch) {
  StateStore s(db_);
  decisions(s, 50);
  const std::atomic<bool> cancel{true};
  Retention r;
  r.max_age_s = 1;
  r.batch = 10;
  r.cancel = &cancel;
  const PrunedEvents none = s.prune_events(r, 100 * kDay);  // cancelled before the first batch
  EXPECT_EQ(none.by_age, 0);
  EXPECT_EQ(none.seq, 0);
  EXPECT_EQ(s.first_seq(), 1);
}

TEST_F(StateRetentionTest, PrunedRecordsAreGoneFromTheFileAndItsWal) {
  const std::string name = "quintessa_retention";
  StateStore s(db_);
  s.record_sighting({name, "kitchen", 1 * kDay, "perception"});
  s.remove_sighting(name, "cli", 2 * kDay);  // no current row names her: only the log does
  decisions(s, 10, 50);
  ASSERT_TRUE(bytes_of(db_).find(name) != std::string::npos ||
              bytes_of(db_.string() + "-wal").find(name) != std::string::npos);  // the log has her
  Retention r;
  r.max_age_s = 30 * kDay;
  const PrunedEvents p = s.prune_events(r, 40 * kDay);
  EXPECT_EQ(p.by_age, 2);
  for (const auto& e : s.events()) EXPECT_EQ(e.detail.find(name), std::string::npos) << e.detail;
  EXPECT_EQ(bytes_of(db_).find(name), std::string::npos);
  EXPECT_EQ(bytes_of(db_.string() + "-wal").find(name), std::string::npos);
}

TEST_F(StateRetentionTest, AForgottenPersonStaysForgottenAndTheForgetRecordIsKeptWhileYoung) {
  const std::string name = "ottoline";
  StateStore s(db_);
  s.record_sighting({name, "kitchen", 1 * kDay, "perception"});
  decisions(s, 3, 10);
  const std::int64_t forgot = s.forget_person(name, 20 * kDay);
  Retention r;
  r.max_age_s = 15 * kDay;
  const PrunedEvents p = s.prune_events(r, 28 * kDay);  // days 10..12 go; the forget record (day 20) stays
  EXPECT_EQ(p.by_age, 3);
  const auto ev = s.events();
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].seq, forgot);
  EXPECT_EQ(ev[0].kind, "person_forgotten");
  EXPECT_EQ(ev[1].kind, "log_pruned");
  EXPECT_TRUE(s.sightings().empty());
  EXPECT_EQ(bytes_of(db_).find(name), std::string::npos);
  EXPECT_EQ(bytes_of(db_.string() + "-wal").find(name), std::string::npos);
}

TEST_F(StateRetentionTest, BadPoliciesAndReadOnlyStoresAreRefused) {
  { StateStore s(db_); }
  StateStore s(db_);
  auto refused = [&](Retention r, double now, const char* says) {
    try {
      s.prune_events(r, now);
      ADD_FAILURE() << "accepted a bad policy";
    } catch (const StateError& e) {
      EXPECT_EQ(e.code(), Code::InvalidArgument) << e.what();
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  refused({.max_age_s = 0}, 1.0, "age limit 0");
  refused({.max_age_s = std::nan("")}, 1.0, "age limit");
  refused({.batch = 0}, 1.0, "batch size is 0");
  refused({}, std::nan(""), "not a finite number");
  StateStore ro(db_, StateStore::Options{.read_only = true});
  try {
    ro.prune_events({}, 1.0);
    ADD_FAILURE() << "a read-only store pruned";
  } catch (const StateError& e) {
    EXPECT_EQ(e.code(), Code::ReadOnly);
  }
  EXPECT_EQ(s.last_seq(), 0);
}

}  // namespace
}  // namespace hestia::kb
