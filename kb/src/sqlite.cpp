#include "sqlite.hpp"

#include <cerrno>
#include <cstring>
#include <random>
#include <thread>

namespace hestia::kb::sqlite {
namespace fs = std::filesystem;
using Code = StateError::Code;

const char* const kLeftAsIs =
    "it was left as it is: move it aside (keep it for inspection) to start with an empty "
    "state, or restore a backup";

void throw_errno(const fs::path& file, int err, const std::string& doing) {
  const std::string problem = doing + ": " + std::strerror(err);
  switch (err) {
    case EACCES:
    case EPERM:
    case EROFS:
      throw StateError(Code::Permission, file, problem,
                       "check the permissions of the file and its folder, or choose another "
                       "state file");
    case ENOSPC:
    case EDQUOT:
      throw StateError(Code::Io, file, problem, "free some disk space and try again");
    case ENOTDIR:
      throw StateError(Code::NotAFile, file, problem,
                       "a part of the path that should be a folder is a file: choose another path");
    default:
      throw StateError(Code::Io, file, problem, "check the path and the disk");
  }
}

void throw_sqlite(const fs::path& file, int rc, const std::string& message, const std::string& doing,
                  int busy_ms) {
  const std::string what = doing + " failed (sqlite: " + message + ")";
  switch (rc & 0xff) {
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      throw StateError(Code::Locked, file,
                       doing + ": another connection held the file locked for longer than " +
                           std::to_string(busy_ms) + " ms",
                       "another Hestia process (or an sqlite3 shell) may be using it: stop it, "
                       "or try again");
    case SQLITE_READONLY:
      throw StateError(Code::ReadOnly, file, what,
                       "make the file, its -wal and -shm files and its folder writable, or "
                       "open it read-only");
    case SQLITE_CORRUPT:
    case SQLITE_NOTADB:
      throw StateError(
          Code::Corrupt, file,
          doing + ": the file is damaged or not a Hestia state file (sqlite: " + message + ")",
          kLeftAsIs);
    case SQLITE_FULL:
      throw StateError(Code::Io, file, what + ": the disk is full",
                       "free some disk space and try again");
    case SQLITE_CANTOPEN:
    case SQLITE_PERM:
    case SQLITE_AUTH:
      throw StateError(Code::Permission, file, what,
                       "check that the file and its folder exist and that this user may read "
                       "and write them");
    case SQLITE_IOERR:
      throw StateError(Code::Io, file, what, "check the disk (dmesg) and the free space");
    default:
      throw StateError(Code::Io, file, what, "report this to the Hestia developers");
  }
}

int BusyWait::callback(void* self, int count) {
  auto& w = *static_cast<BusyWait*>(self);
  const auto now = std::chrono::steady_clock::now();
  if (count == 0) w.start_ = now;
  if (now - w.start_ >= w.timeout_) return 0;  // give up: SQLITE_BUSY
  thread_local std::minstd_rand rng(std::random_device{}());
  const auto pause = std::chrono::microseconds(250 + rng() % 1000);
  std::this_thread::sleep_for(
      std::min<std::chrono::steady_clock::duration>(pause, w.timeout_ - (now - w.start_)));
  return 1;  // try again
}

Stmt::Stmt(const Conn& conn, const char* sql, const std::string& doing) : conn_(conn), doing_(doing) {
  const int rc = sqlite3_prepare_v2(conn.get(), sql, -1, &stmt_, nullptr);
  if (rc != SQLITE_OK) conn.fail(rc, doing_);
}

Stmt& Stmt::bind(int i, std::string_view v) {
  return check(sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
}
Stmt& Stmt::bind(int i, double v) { return check(sqlite3_bind_double(stmt_, i, v)); }
Stmt& Stmt::bind(int i, std::int64_t v) { return check(sqlite3_bind_int64(stmt_, i, v)); }
Stmt& Stmt::bind_blob(int i, const void* p, std::size_t n) {
  return check(sqlite3_bind_blob64(stmt_, i, p, n, SQLITE_TRANSIENT));
}
Stmt& Stmt::bind_null(int i) { return check(sqlite3_bind_null(stmt_, i)); }

Stmt& Stmt::check(int rc) {
  if (rc != SQLITE_OK) conn_.fail(rc, doing_);
  return *this;
}

bool Stmt::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  conn_.fail(rc, doing_);
}

std::int64_t Stmt::run() {
  while (step()) {
  }
  return sqlite3_changes64(conn_.get());
}

std::string Stmt::text(int col) const {
  auto p = sqlite3_column_text(stmt_, col);
  if (!p) return {};
  return {reinterpret_cast<const char*>(p), static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col))};
}

std::string Stmt::blob(int col) const {
  auto p = static_cast<const char*>(sqlite3_column_blob(stmt_, col));
  if (!p) return {};
  return {p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col))};
}

Conn::Conn(const fs::path& open_path, fs::path shown, bool read_only, int busy_ms)
    : shown_(std::move(shown)), busy_ms_(busy_ms), busy_(std::make_unique<BusyWait>(busy_ms)) {
  const int flags =
      (read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE) | SQLITE_OPEN_NOMUTEX | SQLITE_OPEN_EXRESCODE;
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(open_path.c_str(), &raw, flags, nullptr);
  db_.reset(raw);
  if (rc != SQLITE_OK) fail(rc, "opening it");
  sqlite3_extended_result_codes(db_.get(), 1);
  sqlite3_busy_handler(db_.get(), &BusyWait::callback, busy_.get());
  sqlite3_db_config(db_.get(), SQLITE_DBCONFIG_DEFENSIVE, 1, nullptr);
  sqlite3_db_config(db_.get(), SQLITE_DBCONFIG_TRUSTED_SCHEMA, 0, nullptr);
}

void Conn::set_checkpoint_on_close(bool on) {
  sqlite3_db_config(db_.get(), SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, on ? 0 : 1, nullptr);
}

void Conn::fail(int rc, const std::string& doing) const {
  const char* msg = db_ ? sqlite3_errmsg(db_.get()) : sqlite3_errstr(rc);
  throw_sqlite(shown_, rc, msg ? msg : "?", doing, busy_ms_);
}

void Conn::exec(const char* sql, const std::string& doing) {
  const int rc = sqlite3_exec(db_.get(), sql, nullptr, nullptr, nullptr);
  if (rc != SQLITE_OK) fail(rc, doing);
}

std::int64_t Conn::scalar_int(const char* sql, const std::string& doing) const {
  Stmt s(*this, sql, doing);
  return s.step() ? s.integer(0) : 0;
}

std::string Conn::scalar_text(const char* sql, const std::string& doing) const {
  Stmt s(*this, sql, doing);
  return s.step() ? s.text(0) : std::string();
}

Txn::~Txn() {
  if (!done_ && conn_.get() && !sqlite3_get_autocommit(conn_.get()))
    sqlite3_exec(conn_.get(), "ROLLBACK", nullptr, nullptr, nullptr);
}

}  // namespace hestia::kb::sqlite
