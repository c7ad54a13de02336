// Crash test of the state store: a child process (state_crash_child) sets
// doors and acknowledges each committed change on a pipe; we SIGKILL it at
// a pseudo-random point, then check that the file is sound and that every
// acknowledged change, and nothing but the changes the child made, is in
// it. tests/kb/state_stress.sh runs this many more times.
//
// Knobs (environment): HESTIA_CRASH_ROUNDS (kill points per test, default
// 3), HESTIA_CRASH_N (changes the child is asked for, default 1000, >= 400),
// HESTIA_CRASH_SEED (default: random; printed, so a failure can be rerun),
// HESTIA_CRASH_KEEP=1 (keep the files of a failed round, path printed).
#include <gtest/gtest.h>

#ifdef HESTIA_CRASH_CHILD

#include <signal.h>
#include <spawn.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hestia/kb/state_store.hpp"

extern char** environ;

namespace hestia::kb {
namespace {
namespace fs = std::filesystem;

long env_long(const char* name, long fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtol(v, nullptr, 10) : fallback;
}

struct Ack {
  std::int64_t seq;
  std::string door;
  std::string state;
};

// One running child writing to `db`, its stdout on a pipe.
class Child {
 public:
  Child(const fs::path& db, long n, const std::string& prefix) {
    int fds[2];
    if (::pipe(fds) != 0) throw std::runtime_error("pipe failed");
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, fds[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&fa, fds[0]);
    posix_spawn_file_actions_addclose(&fa, fds[1]);
    std::string exe = HESTIA_CRASH_CHILD, path = db.string(), count = std::to_string(n);
    char* argv[] = {exe.data(), path.data(), count.data(), const_cast<char*>(prefix.c_str()),
                    nullptr};
    const int rc = posix_spawn(&pid_, exe.c_str(), &fa, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    ::close(fds[1]);
    fd_ = fds[0];
    if (rc != 0) {
      ::close(fd_);
      throw std::runtime_error("cannot start " + exe + ": " + std::strerror(rc));
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      wait();
    }
    if (fd_ >= 0) ::close(fd_);
  }

  // Reads until at least `count` acks have arrived or the pipe closes.
  // Returns false at end of file.
  bool read_acks(std::size_t count) {
    while (acks.size() < count) {
      char buf[4096];
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return false;
      pending_.append(buf, static_cast<std::size_t>(n));
      std::size_t nl;
      while ((nl = pending_.find('\n')) != std::string::npos) {
        std::istringstream line(pending_.substr(0, nl));
        pending_.erase(0, nl + 1);
        std::string word;
        Ack a;
        if (line >> word >> a.seq >> a.door >> a.state && word == "ack")
          acks.push_back(a);
        else
          ADD_FAILURE() << "bad line from the child";
      }
    }
    return true;
  }
  void kill() { ::kill(pid_, SIGKILL); }
  // Waits for the child; its status.
  int wait() {
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    return status;
  }

  std::vector<Ack> acks;

 private:
  pid_t pid_ = -1;
  int fd_ = -1;
  std::string pending_;  // an incomplete line: not acknowledged
};

std::string raw_integrity_check(const fs::path& db) {
  sqlite3* raw = nullptr;
  std::string out = "cannot open";
  if (sqlite3_open_v2(db.c_str(), &raw, SQLITE_OPEN_READWRITE, nullptr) == SQLITE_OK) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(raw, "PRAGMA integrity_check", -1, &s, nullptr) == SQLITE_OK &&
        sqlite3_step(s) == SQLITE_ROW)
      out = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
    sqlite3_finalize(s);
  }
  sqlite3_close_v2(raw);
  return out;
}

std::string state_in(const std::string& detail) {
  const std::string key = "\"state\":\"";
  const auto p = detail.find(key);
  if (p == std::string::npos) return "?";
  const auto q = detail.find('"', p + key.size());
  return detail.substr(p + key.size(), q - p - key.size());
}

// Checks the file after the children died; `acks` from all children,
// `max_unacked` the number of changes that may have been committed but not
// acknowledged (one per child).
void check_after_crash(const fs::path& db, const std::vector<Ack>& acks, std::size_t max_unacked) {
  ASSERT_EQ(raw_integrity_check(db), "ok");
  StateStore store(db);  // opens, quick_check included
  const auto events = store.events();
  std::map<std::int64_t, const Event*> by_seq;
  for (const auto& e : events) by_seq[e.seq] = &e;

  // Every acknowledged change is there, as acknowledged.
  std::map<std::string, std::int64_t> last_acked;
  for (const auto& a : acks) {
    auto it = by_seq.find(a.seq);
    ASSERT_NE(it, by_seq.end()) << "acknowledged seq " << a.seq << " is missing";
    EXPECT_EQ(it->second->kind, "door");
    EXPECT_EQ(it->second->subject, a.door) << "seq " << a.seq;
    EXPECT_EQ(state_in(it->second->detail), a.state) << "seq " << a.seq;
    auto& l = last_acked[a.door];
    EXPECT_GT(a.seq, l) << "acks out of order";
    l = a.seq;
  }
  // Nothing else but at most one in-flight change per child; seqs have no gaps.
  EXPECT_GE(events.size(), acks.size());
  EXPECT_LE(events.size(), acks.size() + max_unacked);
  for (std::size_t i = 0; i < events.size(); ++i)
    EXPECT_EQ(events[i].seq, static_cast<std::int64_t>(i + 1));

  // The current state of each door is its newest event's, which is the
  // last acknowledged one or a later (committed, unacknowledged) one.
  std::map<std::string, const Event*> newest;
  for (const auto& e : events) newest[e.subject] = &e;
  const auto doors = store.doors();
  EXPECT_EQ(doors.size(), newest.size());
  for (const auto& d : doors) {
    ASSERT_TRUE(newest.count(d.door)) << d.door;
    EXPECT_EQ(d.state, state_in(newest[d.door]->detail)) << d.door;
    EXPECT_GE(newest[d.door]->seq, last_acked[d.door]) << d.door;
    EXPECT_EQ(d.source, "crash_test");
  }
  for (const auto& [door, seq] : last_acked) EXPECT_TRUE(newest.count(door)) << door;
}

class StateCrash : public ::testing::Test {
 protected:
  void SetUp() override {
    seed_ = static_cast<std::uint32_t>(env_long("HESTIA_CRASH_SEED", std::random_device{}()));
    rounds_ = env_long("HESTIA_CRASH_ROUNDS", 3);
    n_ = std::max(400L, env_long("HESTIA_CRASH_N", 1000));
    std::cout << "[ seed     ] HESTIA_CRASH_SEED=" << seed_ << "\n";
    RecordProperty("seed", std::to_string(seed_));
    rng_.seed(seed_);
  }

  // A fresh folder for one round; removed unless the round failed and
  // HESTIA_CRASH_KEEP is set.
  fs::path fresh_dir(long round) {
    auto dir = fs::temp_directory_path() / ("hestia-crash-" + std::to_string(::getpid()) + "-" +
                                            std::to_string(seed_) + "-" + std::to_string(round));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
  }
  void done_with(const fs::path& dir) {
    if (HasFailure() && env_long("HESTIA_CRASH_KEEP", 0)) {
      std::cout << "[ kept     ] " << dir << "\n";
      return;
    }
    fs::remove_all(dir);
  }
  // A kill point: after this many acks (>= 200, leaving room to run on).
  std::size_t kill_point() {
    return std::uniform_int_distribution<std::size_t>(200,
                                                      static_cast<std::size_t>(n_) - 200)(rng_);
  }
  void jitter() {
    std::this_thread::sleep_for(
        std::chrono::microseconds(std::uniform_int_distribution<int>(0, 3000)(rng_)));
  }

  std::uint32_t seed_ = 0;
  long rounds_ = 3;
  long n_ = 1000;
  std::mt19937 rng_;
};

TEST_F(StateCrash, KilledWriterLosesNoAcknowledgedChange) {
  for (long round = 0; round < rounds_ && !HasFailure(); ++round) {
    const auto dir = fresh_dir(round);
    const auto db = dir / "state.db";
    const auto k = kill_point();
    SCOPED_TRACE("seed " + std::to_string(seed_) + ", round " + std::to_string(round) +
                 ", kill after " + std::to_string(k) + " acks");
    {
      Child child(db, n_, "door");
      ASSERT_TRUE(child.read_acks(k)) << "the child ended before " << k << " acks";
      jitter();
      child.kill();
      child.read_acks(static_cast<std::size_t>(n_));  // acks already in the pipe count too
      const int status = child.wait();
      EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "status " << status;
      check_after_crash(db, child.acks, 1);
      // One writer: the log is exactly the child's schedule, nothing garbled.
      StateStore store(db);
      const auto events = store.events();
      for (std::size_t i = 0; i < events.size(); ++i) {
        EXPECT_EQ(events[i].subject, std::string("door_") + "abc"[i % 3])
            << "seq " << events[i].seq;
        EXPECT_EQ(state_in(events[i].detail), (i / 3) % 2 == 0 ? "closed" : "open")
            << "seq " << events[i].seq;
      }
    }
    done_with(dir);
  }
}

TEST_F(StateCrash, TwoKilledWritersOnOneFile) {
  const auto dir = fresh_dir(-1);
  const auto db = dir / "state.db";
  { StateStore create(db); }  // so that the children do not race to create it
  const auto k1 = kill_point() / 2, k2 = kill_point() / 2;
  SCOPED_TRACE("seed " + std::to_string(seed_) + ", kill after " + std::to_string(k1) + " and " +
               std::to_string(k2) + " acks");
  {
    Child left(db, n_, "left");
    Child right(db, n_, "right");
    std::thread reader([&] { right.read_acks(k2); });
    const bool left_ok = left.read_acks(k1);
    reader.join();
    ASSERT_TRUE(left_ok) << "the left child ended before " << k1 << " acks";
    jitter();
    left.kill();
    right.kill();
    left.read_acks(static_cast<std::size_t>(n_));
    right.read_acks(static_cast<std::size_t>(n_));
    left.wait();
    right.wait();
    ASSERT_GE(right.acks.size(), k2);
    auto acks = left.acks;
    acks.insert(acks.end(), right.acks.begin(), right.acks.end());
    std::sort(acks.begin(), acks.end(), [](const Ack& a, const Ack& b) { return a.seq < b.seq; });
    check_after_crash(db, acks, 2);
  }
  done_with(dir);
}

// POSIX record locks belong to the process and go with any close() of the
// file. SQLite in WAL mode holds a shared lock on the database file for as
// long as a connection is open; that lock is what tells another process,
// closing its own connection, that it is not the last one, so it must not
// checkpoint and delete the WAL. A second StateStore opened and destroyed
// in this process must leave the first one's lock in place: else the
// child's close deletes the WAL under store `a`, whose next change then
// goes into an unlinked file that no other process ever reads (a fresh
// process reuses its seq).
TEST(StateStoreLocks, ASecondStoreInTheProcessKeepsTheFirstOnesLock) {
  const fs::path dir = fs::temp_directory_path() / ("hestia-locks-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path db = dir / "state.db";
  {
    StateStore a(db);
    a.set_door({"door_a", "closed", "test", 1.0});
    { StateStore b(db); }  // opened and destroyed: a's locks must survive
    {
      Child other(db, 1, "first");
      ASSERT_TRUE(other.read_acks(1));
      EXPECT_EQ(other.wait(), 0);
    }
    EXPECT_TRUE(fs::exists(db.string() + "-wal"))
        << "the other process's close took the WAL away: it did not see this process's lock";
    const std::int64_t mine = a.set_door({"door_a", "open", "test", 2.0});
    Child later(db, 1, "later");
    ASSERT_TRUE(later.read_acks(1));
    EXPECT_EQ(later.wait(), 0);
    EXPECT_GT(later.acks.at(0).seq, mine) << "another process did not see this store's change " << mine;
  }
  StateStore check(db);
  EXPECT_EQ(check.events().size(), 4u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hestia::kb

#else

TEST(StateCrash, KilledWriterLosesNoAcknowledgedChange) {
  GTEST_SKIP() << "state_crash_child is not built: include tests/kb/crash.cmake from "
                  "tests/kb/CMakeLists.txt";
}

#endif
