#include "hestia/kb/state_store.hpp"

#include <fcntl.h>
#include <pwd.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <iterator>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <optional>
#include <random>
#include <string_view>
#include <system_error>
#include <thread>
#include <utility>

namespace hestia::kb {
namespace fs = std::filesystem;
using Code = StateError::Code;

StateError::StateError(Code code, fs::path file, const std::string& problem,
                       const std::string& advice)
    : Error("state file '" + file.string() + "': " + problem +
            (advice.empty() ? "" : "; " + advice)),
      code_(code),
      file_(std::move(file)) {}

const char* to_string(StateError::Code code) {
  switch (code) {
    case Code::InvalidArgument:
      return "invalid_argument";
    case Code::NotFound:
      return "not_found";
    case Code::NotAFile:
      return "not_a_file";
    case Code::Permission:
      return "permission";
    case Code::ReadOnly:
      return "read_only";
    case Code::Locked:
      return "locked";
    case Code::Corrupt:
      return "corrupt";
    case Code::TooNew:
      return "too_new";
    case Code::NeedsMigration:
      return "needs_migration";
    case Code::Io:
      return "io";
  }
  return "unknown";
}

namespace {

constexpr const char* kLeftAsIs =
    "it was left as it is: move it aside (keep it for inspection) to start with an empty "
    "state, or restore a backup";

// --- schema ------------------------------------------------------------------

// Migration steps in order: step i takes a file from version to-1 to `to`.
// A released step is never edited; a change is a new step.
struct Migration {
  int to;
  const char* sql;
};

constexpr Migration kMigrations[] = {
    {1, R"sql(
CREATE TABLE door_state(
  door TEXT PRIMARY KEY,
  state TEXT CHECK(state IN ('open','closed','unknown')),
  time REAL);
)sql"},
    {2, R"sql(
ALTER TABLE door_state ADD COLUMN source TEXT NOT NULL DEFAULT 'unknown';
CREATE TABLE hazard(
  id TEXT PRIMARY KEY NOT NULL,
  kind TEXT NOT NULL,
  room TEXT NOT NULL,
  shape TEXT NOT NULL,
  confidence REAL NOT NULL CHECK(confidence >= 0 AND confidence <= 1),
  source TEXT NOT NULL,
  time REAL NOT NULL);
CREATE TABLE person_seen(
  person TEXT PRIMARY KEY NOT NULL,
  room TEXT NOT NULL,
  time REAL NOT NULL,
  source TEXT NOT NULL);
CREATE TABLE event(
  seq INTEGER PRIMARY KEY AUTOINCREMENT,
  time REAL NOT NULL,
  kind TEXT NOT NULL CHECK(kind IN
    ('door','hazard_added','hazard_removed','person_seen','person_forgotten')),
  subject TEXT NOT NULL,
  detail TEXT NOT NULL);
CREATE INDEX event_by_time ON event(time);
CREATE INDEX event_by_subject ON event(subject);
)sql"},
    // 3: enrolled people and their samples (issue #8), and an event log
    // that also takes kinds the store does not write itself (append_event(),
    // e.g. the controller's decisions, issue #5): the CHECK on kind becomes
    // "not empty". SQLite cannot change a CHECK in place, so the table is
    // rebuilt, keeping every seq and the AUTOINCREMENT high mark (seqs are
    // never reused).
    {3, R"sql(
CREATE TABLE person(
  id TEXT PRIMARY KEY NOT NULL,
  name TEXT NOT NULL,
  time REAL NOT NULL);
CREATE TABLE person_sample(
  id INTEGER PRIMARY KEY,
  person TEXT NOT NULL REFERENCES person(id) ON DELETE CASCADE,
  extractor TEXT NOT NULL,
  feature BLOB NOT NULL,
  image BLOB,
  time REAL NOT NULL);
CREATE INDEX person_sample_by_person ON person_sample(person, extractor);
CREATE TABLE event_v3(
  seq INTEGER PRIMARY KEY AUTOINCREMENT,
  time REAL NOT NULL,
  kind TEXT NOT NULL CHECK(length(kind) > 0),
  subject TEXT NOT NULL,
  detail TEXT NOT NULL);
INSERT INTO event_v3(seq, time, kind, subject, detail)
  SELECT seq, time, kind, subject, detail FROM event ORDER BY seq;
DELETE FROM sqlite_sequence WHERE name = 'event_v3';
INSERT INTO sqlite_sequence(name, seq) SELECT 'event_v3', seq FROM sqlite_sequence WHERE name = 'event';
DROP TABLE event;
ALTER TABLE event_v3 RENAME TO event;
CREATE INDEX event_by_time ON event(time);
CREATE INDEX event_by_subject ON event(subject);
)sql"},
    // 4: the semantic object map (issue #7): the current objects; each
    // replacement of the map is one objects_mapped event.
    {4, R"sql(
CREATE TABLE object(
  id TEXT PRIMARY KEY NOT NULL,
  label TEXT NOT NULL,
  room TEXT NOT NULL,
  min_x REAL NOT NULL, min_y REAL NOT NULL, min_z REAL NOT NULL,
  max_x REAL NOT NULL, max_y REAL NOT NULL, max_z REAL NOT NULL,
  points INTEGER NOT NULL,
  source TEXT NOT NULL,
  time REAL NOT NULL);
)sql"},
};
static_assert(std::size(kMigrations) == StateStore::kSchemaVersion);

// Statements that compile only against a file of that version: the check
// that a file with a plausible user_version really is a Hestia state file.
const std::vector<const char*>& schema_probes(int version) {
  static const std::vector<const char*> v1 = {"SELECT door, state, time FROM door_state"};
  static const std::vector<const char*> v2 = {
      "SELECT door, state, source, time FROM door_state",
      "SELECT id, kind, room, shape, confidence, source, time FROM hazard",
      "SELECT person, room, time, source FROM person_seen",
      "SELECT seq, time, kind, subject, detail FROM event", "SELECT seq FROM sqlite_sequence"};
  static const std::vector<const char*> v3 = [] {
    std::vector<const char*> v = v2;
    v.push_back("SELECT id, name, time FROM person");
    v.push_back("SELECT id, person, extractor, feature, image, time FROM person_sample");
    return v;
  }();
  static const std::vector<const char*> v4 = [] {
    std::vector<const char*> v = v3;
    v.push_back("SELECT id, label, room, min_x, min_y, min_z, max_x, max_y, max_z, points, source, time FROM object");
    return v;
  }();
  return version == 1 ? v1 : version == 2 ? v2 : version == 3 ? v3 : v4;
}

// --- text helpers ------------------------------------------------------------

// A value quoted for a message: control characters and bad bytes escaped,
// long values shortened.
bool valid_utf8(std::string_view s);

std::string quote_value(std::string_view s) {
  const bool utf8 = valid_utf8(s);
  std::string out = "'";
  std::size_t n = 0;
  for (unsigned char c : s) {
    if (++n > 80 && (c & 0xc0) != 0x80) {
      out += "...";
      break;
    }
    if (c < 0x20 || c == 0x7f || (c >= 0x80 && !utf8)) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "'";
}

bool valid_utf8(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    auto c = static_cast<unsigned char>(s[i]);
    std::size_t len;
    std::uint32_t cp;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xe0) == 0xc0) {
      len = 2;
      cp = c & 0x1f;
    } else if ((c & 0xf0) == 0xe0) {
      len = 3;
      cp = c & 0x0f;
    } else if ((c & 0xf8) == 0xf0) {
      len = 4;
      cp = c & 0x07;
    } else {
      return false;
    }
    if (i + len > s.size()) return false;
    for (std::size_t k = 1; k < len; ++k) {
      auto d = static_cast<unsigned char>(s[i + k]);
      if ((d & 0xc0) != 0x80) return false;
      cp = (cp << 6) | (d & 0x3f);
    }
    static constexpr std::uint32_t kMin[] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < kMin[len] || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) return false;
    i += len;
  }
  return true;
}

class JsonObject {
 public:
  JsonObject& str(std::string_view key, std::string_view value) {
    this->key(key);
    append_string(out_, value);
    return *this;
  }
  JsonObject& num(std::string_view key, double value) {
    this->key(key);
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, value);
    out_.append(buf, r.ptr);
    return *this;
  }
  JsonObject& integer(std::string_view key, std::int64_t value) {
    this->key(key);
    out_ += std::to_string(value);
    return *this;
  }
  JsonObject& boolean(std::string_view key, bool value) {
    this->key(key);
    out_ += value ? "true" : "false";
    return *this;
  }
  JsonObject& strs(std::string_view key, const std::vector<std::string>& values) {
    this->key(key);
    out_ += '[';
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (i) out_ += ',';
      append_string(out_, values[i]);
    }
    out_ += ']';
    return *this;
  }
  JsonObject& null(std::string_view key) {
    this->key(key);
    out_ += "null";
    return *this;
  }
  std::string done() && { return std::move(out_) + "}"; }

  static void append_string(std::string& out, std::string_view s) {
    out += '"';
    for (char ch : s) {
      auto c = static_cast<unsigned char>(ch);
      switch (c) {
        case '"':
          out += "\\\"";
          break;
        case '\\':
          out += "\\\\";
          break;
        case '\n':
          out += "\\n";
          break;
        case '\r':
          out += "\\r";
          break;
        case '\t':
          out += "\\t";
          break;
        default:
          if (c < 0x20 || c == 0x7f) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            out += buf;
          } else {
            out += ch;
          }
      }
    }
    out += '"';
  }

 private:
  void key(std::string_view k) {
    if (out_.size() > 1) out_ += ',';
    append_string(out_, k);
    out_ += ':';
  }
  std::string out_ = "{";
};

std::string number(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return {buf, r.ptr};
}

std::string json_quoted(std::string_view s) {
  std::string out;
  JsonObject::append_string(out, s);
  return out;
}

// --- errors from the OS and SQLite ------------------------------------------

[[noreturn]] void throw_errno(const fs::path& file, int err, const std::string& doing) {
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

[[noreturn]] void throw_sqlite(const fs::path& file, int rc, const std::string& message,
                               const std::string& doing, int busy_ms) {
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

// --- small RAII wrappers over the sqlite3 C API ---------------------------

struct DbClose {
  void operator()(sqlite3* db) const noexcept { sqlite3_close_v2(db); }
};
using DbPtr = std::unique_ptr<sqlite3, DbClose>;

// SQLite's own busy timeout sleeps in growing steps (up to 100 ms), so a
// writer waiting for another that commits continuously can miss every gap
// and time out. This one polls every 0.25-1.25 ms (random, so two waiters
// do not move in step) until the timeout.
class BusyWait {
 public:
  explicit BusyWait(int timeout_ms) : timeout_(std::chrono::milliseconds(timeout_ms)) {}

  static int callback(void* self, int count) {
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

 private:
  std::chrono::steady_clock::duration timeout_;
  std::chrono::steady_clock::time_point start_{};
};

class Conn;

class Stmt {
 public:
  Stmt(const Conn& conn, const char* sql, const std::string& doing);
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  ~Stmt() { sqlite3_finalize(stmt_); }

  Stmt& bind(int i, std::string_view v) {
    return check(
        sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
  }
  Stmt& bind(int i, double v) { return check(sqlite3_bind_double(stmt_, i, v)); }
  Stmt& bind(int i, std::int64_t v) { return check(sqlite3_bind_int64(stmt_, i, v)); }
  Stmt& bind_blob(int i, const void* p, std::size_t n) {
    return check(sqlite3_bind_blob64(stmt_, i, p, n, SQLITE_TRANSIENT));
  }
  Stmt& bind_null(int i) { return check(sqlite3_bind_null(stmt_, i)); }

  // True if there is a row; false when done. Throws StateError.
  bool step();
  // Runs a statement that returns no rows; the number of rows changed.
  std::int64_t run();

  std::string text(int col) const {
    auto p = sqlite3_column_text(stmt_, col);
    if (!p) return {};
    return {reinterpret_cast<const char*>(p),
            static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col))};
  }
  double real(int col) const { return sqlite3_column_double(stmt_, col); }
  std::string blob(int col) const {
    auto p = static_cast<const char*>(sqlite3_column_blob(stmt_, col));
    if (!p) return {};
    return {p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col))};
  }
  std::int64_t integer(int col) const { return sqlite3_column_int64(stmt_, col); }

 private:
  Stmt& check(int rc);
  const Conn& conn_;
  sqlite3_stmt* stmt_ = nullptr;
  std::string doing_;
};

// One connection, with the path used in messages (a new file is built under
// a temporary name but reported under its real one).
class Conn {
 public:
  Conn(const fs::path& open_path, fs::path shown, bool read_only, int busy_ms)
      : shown_(std::move(shown)), busy_ms_(busy_ms), busy_(std::make_unique<BusyWait>(busy_ms)) {
    const int flags = (read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE) |
                      SQLITE_OPEN_NOMUTEX | SQLITE_OPEN_EXRESCODE;
    sqlite3* raw = nullptr;
    const int rc = sqlite3_open_v2(open_path.c_str(), &raw, flags, nullptr);
    db_.reset(raw);
    if (rc != SQLITE_OK) fail(rc, "opening it");
    sqlite3_extended_result_codes(db_.get(), 1);
    sqlite3_busy_handler(db_.get(), &BusyWait::callback, busy_.get());
    sqlite3_db_config(db_.get(), SQLITE_DBCONFIG_DEFENSIVE, 1, nullptr);
    sqlite3_db_config(db_.get(), SQLITE_DBCONFIG_TRUSTED_SCHEMA, 0, nullptr);
  }

  sqlite3* get() const { return db_.get(); }
  const fs::path& shown() const { return shown_; }
  int busy_ms() const { return busy_ms_; }
  void close() { db_.reset(); }

  // While set, closing does not checkpoint the WAL into the file, so a file
  // that is refused keeps its bytes.
  void set_checkpoint_on_close(bool on) {
    sqlite3_db_config(db_.get(), SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, on ? 0 : 1, nullptr);
  }

  [[noreturn]] void fail(int rc, const std::string& doing) const {
    const char* msg = db_ ? sqlite3_errmsg(db_.get()) : sqlite3_errstr(rc);
    throw_sqlite(shown_, rc, msg ? msg : "?", doing, busy_ms_);
  }

  void exec(const char* sql, const std::string& doing) {
    const int rc = sqlite3_exec(db_.get(), sql, nullptr, nullptr, nullptr);
    if (rc != SQLITE_OK) fail(rc, doing);
  }

  std::int64_t scalar_int(const char* sql, const std::string& doing) const {
    Stmt s(*this, sql, doing);
    return s.step() ? s.integer(0) : 0;
  }
  std::string scalar_text(const char* sql, const std::string& doing) const {
    Stmt s(*this, sql, doing);
    return s.step() ? s.text(0) : std::string();
  }

 private:
  fs::path shown_;
  int busy_ms_;
  std::unique_ptr<BusyWait> busy_;  // before db_: outlives the connection
  DbPtr db_;
};

Stmt::Stmt(const Conn& conn, const char* sql, const std::string& doing)
    : conn_(conn), doing_(doing) {
  const int rc = sqlite3_prepare_v2(conn.get(), sql, -1, &stmt_, nullptr);
  if (rc != SQLITE_OK) conn.fail(rc, doing_);
}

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
  ~Txn() {
    if (!done_ && conn_.get() && !sqlite3_get_autocommit(conn_.get()))
      sqlite3_exec(conn_.get(), "ROLLBACK", nullptr, nullptr, nullptr);
  }

 private:
  Conn& conn_;
  bool done_ = false;
};

// --- files and folders -------------------------------------------------------

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }

 private:
  int fd_;
};

void fsync_path(const fs::path& p, int flags) {
  Fd fd(::open(p.c_str(), flags | O_CLOEXEC));
  if (fd.get() >= 0) ::fsync(fd.get());
}

// Like fs::create_directories, but new folders get mode 0700.
void make_folders(const fs::path& shown, const fs::path& dir) {
  if (dir.empty()) return;
  fs::path cur;
  for (const auto& part : dir) {
    cur /= part;
    struct stat st {};
    if (::stat(cur.c_str(), &st) == 0) {
      if (!S_ISDIR(st.st_mode))
        throw StateError(Code::NotAFile, shown, "'" + cur.string() + "' is a file, not a folder",
                         "choose another path for the state file");
      continue;
    }
    if (errno != ENOENT) throw_errno(shown, errno, "cannot look at folder '" + cur.string() + "'");
    if (::mkdir(cur.c_str(), 0700) != 0 && errno != EEXIST)
      throw_errno(shown, errno, "cannot create folder '" + cur.string() + "'");
  }
}

void remove_quietly(const fs::path& p) {
  std::error_code ec;
  fs::remove(p, ec);
  fs::remove(p.string() + "-wal", ec);
  fs::remove(p.string() + "-shm", ec);
}

}  // namespace

struct StateStore::Impl {
  fs::path file;
  Options opt;
  mutable std::mutex mu;
  std::optional<Conn> conn;
  int version = 0;
  bool scrub_pending = false;

  // Every row of a query with no parameters, each made into a T by `row`
  // (a function of the stepped Stmt), under the store's lock.
  template <class T, class Row>
  std::vector<T> rows(const char* sql, const char* doing, Row row) const {
    std::lock_guard lock(mu);
    Stmt q(*conn, sql, doing);
    std::vector<T> out;
    while (q.step()) out.push_back(row(q));
    return out;
  }

  Impl(fs::path f, Options o) : file(std::move(f)), opt(o) {
    if (opt.busy_timeout_ms < 0)
      throw StateError(Code::InvalidArgument, file,
                       "busy_timeout_ms is " + std::to_string(opt.busy_timeout_ms),
                       "give a timeout >= 0 milliseconds");
    open();
  }

  ~Impl() {
    if (conn && scrub_pending && !opt.read_only) checkpoint_truncate();
  }

  // --- opening ---

  void open() {
    std::error_code ec;
    auto st = fs::status(file, ec);
    if (ec && ec != std::errc::no_such_file_or_directory && ec != std::errc::not_a_directory)
      throw_errno(file, ec.value(), "cannot look at it");
    if (!fs::exists(st)) {
      if (opt.read_only)
        throw StateError(Code::NotFound, file,
                         "it does not exist (opened read-only, so not created)",
                         "check the path, or open it read-write once to create it");
      create();
      st = fs::status(file, ec);
      if (ec) throw_errno(file, ec.value(), "cannot look at it after creating it");
    }
    if (fs::is_directory(st))
      throw StateError(Code::NotAFile, file, "it is a directory",
                       "give the path of a file, e.g. '" + (file / "state.db").string() + "'");
    if (!fs::is_regular_file(st))
      throw StateError(Code::NotAFile, file, "it is not a regular file",
                       "give the path of a Hestia state file");
    check_header();

    conn.emplace(file, file, opt.read_only, opt.busy_timeout_ms);
    if (!opt.read_only && sqlite3_db_readonly(conn->get(), "main") == 1)
      throw StateError(Code::ReadOnly, file, "it is write-protected",
                       "make it writable (chmod u+w), or open it read-only");
    conn->set_checkpoint_on_close(false);
    validate(*conn, /*fresh=*/false);
    if (opt.read_only) {
      conn->exec("PRAGMA query_only = ON", "setting up the connection");
      conn->exec("PRAGMA foreign_keys = ON", "setting up the connection");
    } else {
      configure(*conn);
      migrate(*conn, /*fresh=*/false);
      conn->set_checkpoint_on_close(true);
    }
    for (const char* probe : schema_probes(kSchemaVersion)) {
      Stmt check(*conn, probe, "checking its tables");
    }
  }

  // The first bytes of an existing file, checked before SQLite sees it.
  void check_header() const {
    Fd fd(::open(file.c_str(), O_RDONLY | O_CLOEXEC));
    if (fd.get() < 0) throw_errno(file, errno, "cannot read it");
    std::array<char, 16> head{};
    ssize_t n = ::read(fd.get(), head.data(), head.size());
    if (n < 0) throw_errno(file, errno, "cannot read it");
    if (n == 0)
      throw StateError(Code::Corrupt, file, "it is empty (0 bytes), so not a Hestia state file",
                       kLeftAsIs);
    static constexpr char kMagic[] = "SQLite format 3";  // and its NUL: 16 bytes
    if (n < 16 || std::memcmp(head.data(), kMagic, 16) != 0)
      throw StateError(Code::Corrupt, file,
                       "it is not an SQLite database (it does not start "
                       "with 'SQLite format 3')",
                       kLeftAsIs);
  }

  // Reads only: version, schema, integrity. Refuses what we cannot use.
  void validate(Conn& c, bool fresh) {
    const auto v = c.scalar_int("PRAGMA user_version", "reading its schema version");
    if (v > kSchemaVersion)
      throw StateError(Code::TooNew, file,
                       "it has schema version " + std::to_string(v) + ", newer than version " +
                           std::to_string(kSchemaVersion) + " that this Hestia understands",
                       "upgrade Hestia to open it (the file was not changed)");
    if (v < 0 || (v == 0 && !fresh))
      throw StateError(Code::Corrupt, file,
                       "it is an SQLite database but not a Hestia state file (schema version " +
                           std::to_string(v) + ")",
                       kLeftAsIs);
    version = static_cast<int>(v);
    if (v > 0) {
      for (const char* probe : schema_probes(version)) {
        try {
          Stmt check(c, probe, "checking its tables");
        } catch (const StateError& e) {
          if (e.code() != Code::Io) throw;
          throw StateError(Code::Corrupt, file,
                           "it has schema version " + std::to_string(v) +
                               " but not the tables of a Hestia state file (" +
                               sqlite3_errmsg(c.get()) + ")",
                           kLeftAsIs);
        }
      }
    }
    if (opt.check_integrity && !fresh) {
      Stmt s(c, "PRAGMA quick_check", "checking its integrity");
      std::string first = s.step() ? s.text(0) : "no answer";
      if (first != "ok")
        throw StateError(Code::Corrupt, file, "it failed its integrity check (" + first + ")",
                         kLeftAsIs);
    }
    if (opt.read_only && version < kSchemaVersion)
      throw StateError(Code::NeedsMigration, file,
                       "it has schema version " + std::to_string(version) +
                           ", older than version " + std::to_string(kSchemaVersion) +
                           ", and was opened read-only",
                       "open it read-write once to migrate it");
  }

  void configure(Conn& c) {
    const std::string mode = c.scalar_text("PRAGMA journal_mode = WAL", "switching to WAL mode");
    if (mode != "wal")
      throw StateError(Code::Io, file,
                       "cannot switch it to WAL journal mode (it stays in '" + mode + "')",
                       "keep the file on a local disk (WAL needs shared memory)");
    c.exec(
        "PRAGMA synchronous = FULL; PRAGMA foreign_keys = ON; PRAGMA secure_delete = ON;"
        "PRAGMA journal_size_limit = 4194304;",
        "setting up the connection");
  }

  // Always takes the write lock (BEGIN IMMEDIATE), even when there is
  // nothing to migrate: a store that cannot write fails here, at opening,
  // rather than at its first change.
  void migrate(Conn& c, bool fresh) {
    Txn t(c, "opening it for writing");
    const auto v = c.scalar_int("PRAGMA user_version", "reading its schema version");
    if (v != version) validate(c, fresh);  // changed by another process meanwhile
    for (const auto& m : kMigrations) {
      if (m.to <= v) continue;
      const std::string doing = "migrating it to schema version " + std::to_string(m.to);
      c.exec(m.sql, doing);
      const std::string set = "PRAGMA user_version = " + std::to_string(m.to);
      c.exec(set.c_str(), doing);
    }
    t.commit("opening it for writing");
    version = kSchemaVersion;
  }

  // A new file is built complete under a temporary name, then linked into
  // place: no one ever sees a half-made state file.
  void create() {
    const fs::path dir = file.parent_path();
    make_folders(file, dir);
    std::random_device rd;
    char suffix[40];
    std::snprintf(suffix, sizeof suffix, ".new-%ld-%08x", static_cast<long>(::getpid()), rd());
    const fs::path temp = dir / (file.filename().string() + suffix);
    {
      Fd fd(::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600));
      if (fd.get() < 0) throw_errno(file, errno, "cannot create it");
      ::fchmod(fd.get(), 0600);
    }
    try {
      {
        Conn c(temp, file, false, opt.busy_timeout_ms);
        configure(c);
        validate(c, /*fresh=*/true);
        migrate(c, /*fresh=*/true);
      }  // closing checkpoints the WAL into the file and removes it
      fsync_path(temp, O_RDONLY);
      if (::link(temp.c_str(), file.c_str()) != 0) {
        const int err = errno;
        if (err == EEXIST) {
          // Another process created it meanwhile: use theirs.
        } else if (err == EPERM || err == ENOTSUP || err == EOPNOTSUPP || err == EMLINK) {
          // No hard links on this file system.
          std::error_code ec;
          if (!fs::exists(file, ec) && ::rename(temp.c_str(), file.c_str()) != 0)
            throw_errno(file, errno, "cannot move the new file into place");
        } else {
          throw_errno(file, err, "cannot move the new file into place");
        }
      }
      remove_quietly(temp);
      fsync_path(dir.empty() ? fs::path(".") : dir, O_RDONLY | O_DIRECTORY);
    } catch (...) {
      remove_quietly(temp);
      throw;
    }
    version = 0;
  }

  // --- writing ---

  void ensure_writable(const std::string& doing) const {
    if (opt.read_only)
      throw StateError(Code::ReadOnly, file, doing + ": refused, the store was opened read-only",
                       "open it without Options::read_only to change it");
  }

  [[noreturn]] void invalid(const std::string& what, const std::string& why) const {
    throw StateError(Code::InvalidArgument, file, "refused " + what + ": " + why,
                     "nothing was written; fix the caller");
  }

  void check_text(const std::string& what, const char* field, const std::string& value,
                  bool shape = false) const {
    const std::size_t max = shape ? kMaxShapeBytes : kMaxNameBytes;
    if (value.empty()) invalid(what, std::string("the ") + field + " is empty");
    if (value.size() > max)
      invalid(what, std::string("the ") + field + " is " + std::to_string(value.size()) +
                        " bytes long (at most " + std::to_string(max) + ")");
    if (!valid_utf8(value))
      invalid(what, std::string("the ") + field + " " + quote_value(value) + " is not valid UTF-8");
    for (char ch : value) {
      auto c = static_cast<unsigned char>(ch);
      if ((c < 0x20 || c == 0x7f) && !(shape && (c == '\t' || c == '\n' || c == '\r')))
        invalid(what, std::string("the ") + field + " " + quote_value(value) +
                          " contains a control character");
    }
  }

  void check_time(const std::string& what, double t) const {
    if (!std::isfinite(t))
      invalid(what, "the time " + number(t) + " is not a finite number of seconds");
  }

  std::int64_t append_event(double time, const char* kind, const std::string& subject,
                            const std::string& detail, const std::string& doing) {
    Stmt s(*conn, "INSERT INTO event(time, kind, subject, detail) VALUES (?1, ?2, ?3, ?4)", doing);
    s.bind(1, time).bind(2, std::string_view(kind)).bind(3, subject).bind(4, detail).run();
    return sqlite3_last_insert_rowid(conn->get());
  }

  void checkpoint_truncate() {
    int log = 0, done = 0;
    const int rc =
        sqlite3_wal_checkpoint_v2(conn->get(), "main", SQLITE_CHECKPOINT_TRUNCATE, &log, &done);
    scrub_pending = rc != SQLITE_OK;
  }
};

StateStore::StateStore(fs::path file) : StateStore(std::move(file), Options{}) {}
StateStore::StateStore(fs::path file, Options options)
    : impl_(std::make_unique<Impl>(std::move(file), options)) {}
StateStore::StateStore(StateStore&&) noexcept = default;
StateStore& StateStore::operator=(StateStore&&) noexcept = default;
StateStore::~StateStore() = default;

fs::path StateStore::default_path() {
  const char* xdg = std::getenv("XDG_DATA_HOME");
  if (xdg && *xdg && fs::path(xdg).is_absolute()) return fs::path(xdg) / "hestia" / "state.db";
  std::string home;
  if (const char* h = std::getenv("HOME"); h && *h) {
    home = h;
  } else {
    std::array<char, 4096> buf{};
    passwd pw{};
    passwd* found = nullptr;
    if (getpwuid_r(::getuid(), &pw, buf.data(), buf.size(), &found) == 0 && found && found->pw_dir)
      home = found->pw_dir;
  }
  if (home.empty())
    throw StateError(Code::NotFound, "~/.local/share/hestia/state.db",
                     "there is no home folder (HOME is unset and the user has none)",
                     "set HOME or XDG_DATA_HOME, or give the state file's path");
  return fs::path(home) / ".local" / "share" / "hestia" / "state.db";
}

const fs::path& StateStore::path() const { return impl_->file; }
int StateStore::schema_version() const { return impl_->version; }
bool StateStore::read_only() const { return impl_->opt.read_only; }

std::int64_t StateStore::set_door(const DoorRecord& r) {
  Impl& s = *impl_;
  const std::string what = "door " + quote_value(r.door);
  s.check_text(what, "door name", r.door);
  if (r.state != "open" && r.state != "closed" && r.state != "unknown")
    s.invalid(what, "the state " + quote_value(r.state) + " is not one of open, closed, unknown");
  s.check_text(what, "source", r.source);
  s.check_time(what, r.time);
  std::lock_guard lock(s.mu);
  const std::string doing = "recording " + what;
  s.ensure_writable(doing);
  Txn t(*s.conn, doing);
  JsonObject detail;
  detail.str("state", r.state);
  {
    Stmt prev(*s.conn, "SELECT state FROM door_state WHERE door = ?1", doing);
    prev.bind(1, r.door);
    if (prev.step())
      detail.str("previous", prev.text(0));
    else
      detail.null("previous");
  }
  detail.str("source", r.source);
  Stmt up(*s.conn,
          "INSERT INTO door_state(door, state, source, time) VALUES (?1, ?2, ?3, ?4) "
          "ON CONFLICT(door) DO UPDATE SET state = excluded.state, source = excluded.source, "
          "time = excluded.time",
          doing);
  up.bind(1, r.door).bind(2, r.state).bind(3, r.source).bind(4, r.time).run();
  const auto seq = s.append_event(r.time, "door", r.door, std::move(detail).done(), doing);
  t.commit(doing);
  return seq;
}

std::int64_t StateStore::put_hazard(const HazardRecord& r) {
  Impl& s = *impl_;
  const std::string what = "hazard " + quote_value(r.id);
  s.check_text(what, "id", r.id);
  s.check_text(what, "kind", r.kind);
  s.check_text(what, "room", r.room);
  s.check_text(what, "shape", r.shape, /*shape=*/true);
  if (!(r.confidence >= 0.0 && r.confidence <= 1.0))
    s.invalid(what, "the confidence " + number(r.confidence) + " is not in [0, 1]");
  s.check_text(what, "source", r.source);
  s.check_time(what, r.time);
  std::lock_guard lock(s.mu);
  const std::string doing = "recording " + what;
  s.ensure_writable(doing);
  Txn t(*s.conn, doing);
  bool replaced;
  {
    Stmt prev(*s.conn, "SELECT 1 FROM hazard WHERE id = ?1", doing);
    prev.bind(1, r.id);
    replaced = prev.step();
  }
  Stmt up(*s.conn,
          "INSERT INTO hazard(id, kind, room, shape, confidence, source, time) "
          "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7) ON CONFLICT(id) DO UPDATE SET kind = excluded.kind, "
          "room = excluded.room, shape = excluded.shape, confidence = excluded.confidence, "
          "source = excluded.source, time = excluded.time",
          doing);
  up.bind(1, r.id).bind(2, r.kind).bind(3, r.room).bind(4, r.shape).bind(5, r.confidence);
  up.bind(6, r.source).bind(7, r.time).run();
  auto detail = JsonObject()
                    .str("kind", r.kind)
                    .str("room", r.room)
                    .str("shape", r.shape)
                    .num("confidence", r.confidence)
                    .str("source", r.source)
                    .boolean("replaced", replaced);
  const auto seq = s.append_event(r.time, "hazard_added", r.id, std::move(detail).done(), doing);
  t.commit(doing);
  return seq;
}

std::int64_t StateStore::remove_hazard(const std::string& id, const std::string& source,
                                       double time) {
  Impl& s = *impl_;
  const std::string what = "removal of hazard " + quote_value(id);
  s.check_text(what, "id", id);
  s.check_text(what, "source", source);
  s.check_time(what, time);
  std::lock_guard lock(s.mu);
  const std::string doing = "recording the " + what;
  s.ensure_writable(doing);
  Txn t(*s.conn, doing);
  JsonObject detail;
  {
    Stmt prev(*s.conn, "SELECT kind, room FROM hazard WHERE id = ?1", doing);
    prev.bind(1, id);
    if (!prev.step()) return 0;  // rolled back: nothing written
    detail.str("kind", prev.text(0)).str("room", prev.text(1));
  }
  detail.str("source", source);
  Stmt del(*s.conn, "DELETE FROM hazard WHERE id = ?1", doing);
  del.bind(1, id).run();
  const auto seq = s.append_event(time, "hazard_removed", id, std::move(detail).done(), doing);
  t.commit(doing);
  return seq;
}

std::int64_t StateStore::record_sighting(const SightingRecord& r) {
  Impl& s = *impl_;
  const std::string what = "sighting of " + quote_value(r.person);
  s.check_text(what, "person", r.person);
  s.check_text(what, "room", r.room);
  s.check_text(what, "source", r.source);
  s.check_time(what, r.time);
  std::lock_guard lock(s.mu);
  const std::string doing = "recording a sighting";  // no name: messages end up in logs
  s.ensure_writable(doing);
  Txn t(*s.conn, doing);
  Stmt up(*s.conn,
          "INSERT INTO person_seen(person, room, time, source) VALUES (?1, ?2, ?3, ?4) "
          "ON CONFLICT(person) DO UPDATE SET room = excluded.room, time = excluded.time, "
          "source = excluded.source",
          doing);
  up.bind(1, r.person).bind(2, r.room).bind(3, r.time).bind(4, r.source).run();
  auto detail = JsonObject().str("room", r.room).str("source", r.source);
  const auto seq = s.append_event(r.time, "person_seen", r.person, std::move(detail).done(), doing);
  t.commit(doing);
  return seq;
}

std::int64_t StateStore::append_event(const std::string& kind, const std::string& subject,
                                      const std::string& detail, double time) {
  Impl& s = *impl_;
  const std::string what = "event " + quote_value(kind);
  s.check_text(what, "kind", kind);
  for (const char* own : {"door", "hazard_added", "hazard_removed", "person_seen", "person_forgotten", "person_enrolled",
                           "objects_mapped"})
    if (kind == own)
      s.invalid(what, "kind " + quote_value(kind) + " is written by the store itself, with its state change");
  if (!subject.empty()) s.check_text(what, "subject", subject);
  s.check_text(what, "detail", detail, /*shape=*/true);
  if (detail.front() != '{' || detail.back() != '}')
    s.invalid(what, "the detail is not a JSON object (it must start with { and end with })");
  s.check_time(what, time);
  std::lock_guard lock(s.mu);
  const std::string doing = "recording " + what;
  s.ensure_writable(doing);
  Txn t(*s.conn, doing);
  const auto seq = s.append_event(time, kind.c_str(), subject, detail, doing);
  t.commit(doing);
  return seq;
}

std::int64_t StateStore::replace_objects(const std::vector<ObjectRecord>& objects, const std::string& source,
                                        double time) {
  Impl& s = *impl_;
  const std::string what = "object map";
  s.check_text(what, "source", source);
  s.check_time(what, time);
  std::vector<std::string> ids;
  for (const auto& o : objects) {
    const std::string w = "object " + quote_value(o.id);
    s.check_text(w, "id", o.id);
    s.check_text(w, "label", o.label);
    s.check_text(w, "room", o.room);
    for (double v : {o.min_x, o.min_y, o.min_z, o.max_x, o.max_y, o.max_z})
      if (!std::isfinite(v)) s.invalid(w, "a box coordinate is not a finite number");
    if (o.min_x > o.max_x || o.min_y > o.max_y || o.min_z > o.max_z)
      s.invalid(w, "the box's minimum is above its maximum");
    if (o.points < 0) s.invalid(w, "the number of points is negative");
    ids.push_back(o.id);
  }
  std::sort(ids.begin(), ids.end());
  if (auto d = std::adjacent_find(ids.begin(), ids.end()); d != ids.end())
    s.invalid(what, "object " + quote_value(*d) + " appears twice");
  std::lock_guard lock(s.mu);
  const std::string doing = "recording the " + what;
  s.ensure_writable(doing);
  Txn t(*s.conn, doing);
  std::vector<std::string> before;
  {
    Stmt q(*s.conn, "SELECT id FROM object ORDER BY id", doing);
    while (q.step()) before.push_back(q.text(0));
  }
  Stmt del(*s.conn, "DELETE FROM object", doing);
  del.run();
  for (const auto& o : objects) {
    Stmt ins(*s.conn,
             "INSERT INTO object(id, label, room, min_x, min_y, min_z, max_x, max_y, max_z, points, source, time) "
             "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)",
             doing);
    ins.bind(1, o.id).bind(2, o.label).bind(3, o.room).bind(4, o.min_x).bind(5, o.min_y).bind(6, o.min_z);
    ins.bind(7, o.max_x).bind(8, o.max_y).bind(9, o.max_z).bind(10, o.points).bind(11, source).bind(12, time).run();
  }
  std::vector<std::string> added, removed;
  std::set_difference(ids.begin(), ids.end(), before.begin(), before.end(), std::back_inserter(added));
  std::set_difference(before.begin(), before.end(), ids.begin(), ids.end(), std::back_inserter(removed));
  auto detail = JsonObject()
                    .integer("objects", static_cast<std::int64_t>(objects.size()))
                    .strs("added", added)
                    .strs("removed", removed)
                    .str("source", source);
  const auto seq = s.append_event(time, "objects_mapped", "", std::move(detail).done(), doing);
  t.commit(doing);
  return seq;
}

std::vector<ObjectRecord> StateStore::objects() const {
  return impl_->rows<ObjectRecord>(
      "SELECT id, label, room, min_x, min_y, min_z, max_x, max_y, max_z, points, source, time FROM object "
      "ORDER BY id",
      "reading objects", [](Stmt& q) {
        return ObjectRecord{q.text(0), q.text(1), q.text(2), q.real(3),    q.real(4),  q.real(5),
                            q.real(6), q.real(7), q.real(8), q.integer(9), q.text(10), q.real(11)};
      });
}

std::int64_t StateStore::forget_person(const std::string& person, double time) {
  Impl& s = *impl_;
  const std::string what = "forgetting a person";
  s.check_text(what, "person", person);
  s.check_time(what, time);
  std::lock_guard lock(s.mu);
  s.ensure_writable(what);
  std::int64_t seq;
  {
    Txn t(*s.conn, what);
    std::string name;
    {
      Stmt q(*s.conn, "SELECT name FROM person WHERE id = ?1", what);
      q.bind(1, person);
      if (q.step()) name = q.text(0);
    }
    Stmt del_samples(*s.conn, "DELETE FROM person_sample WHERE person = ?1", what);
    const auto samples = del_samples.bind(1, person).run();
    Stmt del_person(*s.conn, "DELETE FROM person WHERE id = ?1", what);
    del_person.bind(1, person).run();
    Stmt del_seen(*s.conn, "DELETE FROM person_seen WHERE person = ?1", what);
    const auto sightings = del_seen.bind(1, person).run();
    // Events that name the person by id, or by the name they were enrolled
    // under.
    Stmt del_events(*s.conn,
                    "DELETE FROM event WHERE subject = ?1 OR instr(detail, ?2) > 0 OR "
                    "(?3 <> '' AND (subject = ?3 OR instr(detail, ?4) > 0))",
                    what);
    del_events.bind(1, person).bind(2, json_quoted(person));
    del_events.bind(3, name).bind(4, name.empty() ? std::string() : json_quoted(name));
    const auto events = del_events.run();
    auto detail = JsonObject().integer("sightings", sightings).integer("events", events).integer("samples", samples);
    seq = s.append_event(time, "person_forgotten", "", std::move(detail).done(), what);
    t.commit(what);
  }
  // Committed. Now move the zeroed pages into the file and empty the WAL,
  // whose older frames still hold the name.
  s.checkpoint_truncate();
  return seq;
}

std::int64_t StateStore::enroll_person(const PersonRecord& person, const std::vector<PersonSample>& samples,
                                       const std::string& source) {
  Impl& s = *impl_;
  const std::string what = "enrolment of a person";  // no name: messages end up in logs
  s.check_text(what, "person id", person.id);
  s.check_text(what, "name", person.name);
  s.check_text(what, "source", source);
  s.check_time(what, person.time);
  std::string extractor;
  for (const auto& sm : samples) {
    s.check_text(what, "extractor", sm.extractor);
    if (sm.feature.empty()) s.invalid(what, "a sample has an empty feature");
    for (float v : sm.feature)
      if (!std::isfinite(v)) s.invalid(what, "a sample's feature has a value that is not finite");
    s.check_time(what, sm.time);
    if (extractor.empty()) extractor = sm.extractor;
  }
  std::lock_guard lock(s.mu);
  const std::string doing = "recording an enrolment";
  s.ensure_writable(doing);
  Txn t(*s.conn, doing);
  bool fresh;
  {
    Stmt prev(*s.conn, "SELECT 1 FROM person WHERE id = ?1", doing);
    prev.bind(1, person.id);
    fresh = !prev.step();
  }
  Stmt up(*s.conn,
          "INSERT INTO person(id, name, time) VALUES (?1, ?2, ?3) "
          "ON CONFLICT(id) DO UPDATE SET name = excluded.name",
          doing);
  up.bind(1, person.id).bind(2, person.name).bind(3, person.time).run();
  std::int64_t images = 0;
  for (const auto& sm : samples) {
    Stmt ins(*s.conn,
             "INSERT INTO person_sample(person, extractor, feature, image, time) VALUES (?1, ?2, ?3, ?4, ?5)",
             doing);
    ins.bind(1, person.id).bind(2, sm.extractor);
    ins.bind_blob(3, sm.feature.data(), sm.feature.size() * sizeof(float));
    if (sm.image.empty())
      ins.bind_null(4);
    else
      ins.bind_blob(4, sm.image.data(), sm.image.size());
    ins.bind(5, sm.time).run();
    images += !sm.image.empty();
  }
  auto detail = JsonObject()
                    .str("name", person.name)
                    .integer("samples", static_cast<std::int64_t>(samples.size()))
                    .integer("images", images)
                    .str("extractor", extractor.empty() ? std::string("none") : extractor)
                    .boolean("new", fresh)
                    .str("source", source);
  const auto seq = s.append_event(person.time, "person_enrolled", person.id, std::move(detail).done(), doing);
  t.commit(doing);
  return seq;
}

std::vector<PersonRecord> StateStore::persons() const {
  return impl_->rows<PersonRecord>(
      "SELECT p.id, p.name, p.time, (SELECT count(*) FROM person_sample m WHERE m.person = p.id) "
      "FROM person p ORDER BY p.id",
      "reading enrolled people", [](Stmt& q) {
        return PersonRecord{q.text(0), q.text(1), q.real(2), static_cast<std::size_t>(q.integer(3))};
      });
}

std::vector<PersonSample> StateStore::person_samples(const std::string& extractor) const {
  Impl& s = *impl_;
  std::lock_guard lock(s.mu);
  Stmt q(*s.conn,
         "SELECT person, extractor, feature, image, time FROM person_sample "
         "WHERE ?1 = '' OR extractor = ?1 ORDER BY person, id",
         "reading enrolled samples");
  q.bind(1, extractor);
  std::vector<PersonSample> out;
  while (q.step()) {
    PersonSample sm;
    sm.person = q.text(0);
    sm.extractor = q.text(1);
    const std::string f = q.blob(2);
    sm.feature.resize(f.size() / sizeof(float));
    std::memcpy(sm.feature.data(), f.data(), sm.feature.size() * sizeof(float));
    sm.image = q.blob(3);
    sm.time = q.real(4);
    out.push_back(std::move(sm));
  }
  return out;
}

std::vector<DoorRecord> StateStore::doors() const {
  return impl_->rows<DoorRecord>("SELECT door, state, source, time FROM door_state ORDER BY door", "reading doors",
                                 [](Stmt& q) { return DoorRecord{q.text(0), q.text(1), q.text(2), q.real(3)}; });
}

std::vector<HazardRecord> StateStore::hazards() const {
  return impl_->rows<HazardRecord>(
      "SELECT id, kind, room, shape, confidence, source, time FROM hazard ORDER BY id", "reading hazards",
      [](Stmt& q) {
        return HazardRecord{q.text(0), q.text(1), q.text(2), q.text(3), q.real(4), q.text(5), q.real(6)};
      });
}

std::vector<SightingRecord> StateStore::sightings() const {
  return impl_->rows<SightingRecord>(
      "SELECT person, room, time, source FROM person_seen ORDER BY person", "reading sightings",
      [](Stmt& q) { return SightingRecord{q.text(0), q.text(1), q.real(2), q.text(3)}; });
}

std::vector<Event> StateStore::events(double since, std::size_t limit) const {
  Impl& s = *impl_;
  if (std::isnan(since)) s.invalid("reading events", "since is NaN");
  std::lock_guard lock(s.mu);
  Stmt q(
      *s.conn,
      // The newest `limit` (seq DESC), handed back oldest first.
      "SELECT seq, time, kind, subject, detail FROM (SELECT * FROM event WHERE time >= ?1 "
      "ORDER BY seq DESC LIMIT ?2) ORDER BY seq",
      "reading events");
  const auto max = static_cast<std::size_t>(std::numeric_limits<std::int64_t>::max());
  q.bind(1, since).bind(2, static_cast<std::int64_t>(limit > max ? max : limit));
  std::vector<Event> out;
  while (q.step()) out.push_back({q.integer(0), q.real(1), q.text(2), q.text(3), q.text(4)});
  return out;
}

std::int64_t StateStore::last_seq() const {
  Impl& s = *impl_;
  std::lock_guard lock(s.mu);
  return s.conn->scalar_int("SELECT seq FROM sqlite_sequence WHERE name = 'event'",
                            "reading the last event number");
}

}  // namespace hestia::kb
