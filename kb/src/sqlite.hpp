// A small RAII layer over the sqlite3 C API for the state store (internal
// to hestia_kb): one connection, prepared statements, BEGIN IMMEDIATE
// transactions. Every failure is a StateError naming the file as the user
// knows it (a new file is built under a temporary name but reported under
// its real one), saying what was being done and what to do next.
//
// Thread safety: none; the store serialises calls on one connection.
#pragma once

#include <sqlite3.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "hestia/kb/state_store.hpp"

namespace hestia::kb::sqlite {

// Throws the StateError for errno `err` while `doing` something to `file`.
[[noreturn]] void throw_errno(const std::filesystem::path& file, int err, const std::string& doing);

// Throws the StateError for SQLite result code `rc` (extended codes too).
[[noreturn]] void throw_sqlite(const std::filesystem::path& file, int rc, const std::string& message,
                               const std::string& doing, int busy_ms);

// The advice for a file that is refused as damaged or foreign.
extern const char* const kLeftAsIs;

// SQLite's own busy timeout sleeps in growing steps (up to 100 ms), so a
// writer waiting for another that commits continuously can miss every gap
// and time out. This one polls every 0.25-1.25 ms (random, so two waiters
// do not move in step) until the timeout.
class BusyWait {
 public:
  explicit BusyWait(int timeout_ms) : timeout_(std::chrono::milliseconds(timeout_ms)) {}
  static int callback(void* self, int count);

 private:
  std::chrono::steady_clock::duration timeout_;
  std::chrono::steady_clock::time_point start_{};
};

class Conn;

// A prepared statement; bind() and the column readers use SQLite's
// 1-based parameters and 0-based columns.
class Stmt {
 public:
  Stmt(const Conn& conn, const char* sql, const std::string& doing);
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  ~Stmt() { sqlite3_finalize(stmt_); }

  Stmt& bind(int i, std::string_view v);
  Stmt& bind(int i, double v);
  Stmt& bind(int i, std::int64_t v);
  Stmt& bind_blob(int i, const void* p, std::size_t n);
  Stmt& bind_null(int i);

  // True if there is a row; false when done. Throws StateError.
  bool step();
  // Runs a statement that returns no rows; the number of rows changed.
  std::int64_t run();

  std::string text(int col) const;
  double real(int col) const { return sqlite3_column_double(stmt_, col); }
  std::string blob(int col) const;
  std::int64_t integer(int col) const { return sqlite3_column_int64(stmt_, col); }
  bool is_null(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }

 private:
  Stmt& check(int rc);
  const Conn& conn_;
  sqlite3_stmt* stmt_ = nullptr;
  std::string doing_;
};

// One connection, with the path used in messages.
class Conn {
 public:
  Conn(const std::filesystem::path& open_path, std::filesystem::path shown, bool read_only, int busy_ms);

  sqlite3* get() const { return db_.get(); }
  const std::filesystem::path& shown() const { return shown_; }
  int busy_ms() const { return busy_ms_; }
  void close() { db_.reset(); }

  // While off, closing does not checkpoint the WAL into the file, so a file
  // that is refused keeps its bytes.
  void set_checkpoint_on_close(bool on);

  [[noreturn]] void fail(int rc, const std::string& doing) const;
  void exec(const char* sql, const std::string& doing);
  std::int64_t scalar_int(const char* sql, const std::string& doing) const;
  std::string scalar_text(const char* sql, const std::string& doing) const;
  std::int64_t last_insert_rowid() const { return sqlite3_last_insert_rowid(db_.get()); }

 private:
  struct Close {
    void operator()(sqlite3* db) const noexcept { sqlite3_close_v2(db); }
  };
  std::filesystem::path shown_;
  int busy_ms_;
  std::unique_ptr<BusyWait> busy_;  // before db_: outlives the connection
  std::unique_ptr<sqlite3, Close> db_;
};

// BEGIN IMMEDIATE ... COMMIT; rolled back unless committed.
class Txn {
 public:
  Txn(Conn& conn, const std::string& doing) : conn_(conn) { conn_.exec("BEGIN IMMEDIATE", doing); }
  Txn(const Txn&) = delete;
  Txn& operator=(const Txn&) = delete;
  void commit(const std::string& doing) {
    conn_.exec("COMMIT", doing);
    done_ = true;
  }
  ~Txn();

 private:
  Conn& conn_;
  bool done_ = false;
};

}  // namespace hestia::kb::sqlite
