#include "hestia/kb/state_store.hpp"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <pwd.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <iterator>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <random>
#include <mutex>
#include <optional>
#include <string_view>
#include <system_error>
#include <utility>

#include "hestia/kb/hazard_shape_json.hpp"
#include "sqlite.hpp"
#include "state_schema.hpp"
#include "utf8.hpp"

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
    case Code::OtherHouse:
      return "other_house";
  }
  return "unknown";
}

namespace {

using sqlite::Conn;
using sqlite::kLeftAsIs;
using sqlite::Stmt;
using sqlite::throw_errno;
using sqlite::Txn;
// Insertion-ordered, so an event's detail reads in the order it is written.
using Json = nlohmann::ordered_json;

// --- text helpers ------------------------------------------------------------

// A value quoted for a message: control characters and bad bytes escaped,
// long values shortened.
bool valid_utf8(std::string_view s) { return utf8::valid(s); }

std::string quote_value(std::string_view s) {
  const bool is_utf8 = valid_utf8(s);
  std::string out = "'";
  std::size_t n = 0;
  for (unsigned char c : s) {
    if (++n > 80 && (c & 0xc0) != 0x80) {
      out += "...";
      break;
    }
    if (c < 0x20 || c == 0x7f || (c >= 0x80 && !is_utf8)) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "'";
}

std::string number(double v) { return Json(v).dump(); }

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

  // Every row of a query, each made into a T by `row` (a function of the
  // stepped Stmt), under the store's lock; `bind` binds the parameters.
  template <class T, class Row, class Bind = void (*)(Stmt&)>
  std::vector<T> rows(const char* sql, const char* doing, Row row, Bind bind = [](Stmt&) {}) const {
    std::lock_guard lock(mu);
    Stmt q(*conn, sql, doing);
    bind(q);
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
    conn.emplace(file, file, opt.read_only, opt.busy_timeout_ms);
    check_header(*conn);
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
    for (const char* probe : schema::probes(kSchemaVersion)) {
      Stmt check(*conn, probe, "checking its tables");
    }
  }

  // The first bytes of an existing file, checked before SQLite reads or
  // writes it (a read-write connection would make an empty file a new
  // database). Read through the connection's own file handle
  // (SQLITE_FCNTL_FILE_POINTER: sqlite3_open_v2 has opened the file but
  // read nothing), never a descriptor of our own: POSIX record locks
  // belong to the process, and closing any descriptor of the file drops
  // them all, including the shared lock another StateStore's connection in
  // this process holds on it in WAL mode. Without that lock a second
  // process closing the file would take itself for the last user,
  // checkpoint and delete the WAL under the first store. SQLite's own
  // descriptors are safe: its unix VFS defers closing them while another
  // connection of the process holds locks on the file.
  void check_header(Conn& c) const {
    sqlite3_file* f = nullptr;
    if (sqlite3_file_control(c.get(), "main", SQLITE_FCNTL_FILE_POINTER, &f) != SQLITE_OK || !f ||
        !f->pMethods)
      throw StateError(Code::Io, file, "cannot read it (SQLite opened no file for it)",
                       "check that it is a local file you may read");
    sqlite3_int64 size = 0;
    if (f->pMethods->xFileSize(f, &size) != SQLITE_OK) throw_errno(file, EIO, "cannot read its size");
    if (size == 0)
      throw StateError(Code::Corrupt, file, "it is empty (0 bytes), so not a Hestia state file",
                       kLeftAsIs);
    std::array<char, 16> head{};
    const int rc = f->pMethods->xRead(f, head.data(), static_cast<int>(head.size()), 0);
    if (rc != SQLITE_OK && rc != SQLITE_IOERR_SHORT_READ) throw_errno(file, EIO, "cannot read it");
    static constexpr char kMagic[] = "SQLite format 3";  // and its NUL: 16 bytes
    if (rc == SQLITE_IOERR_SHORT_READ || std::memcmp(head.data(), kMagic, 16) != 0)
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
      for (const char* probe : schema::probes(version)) {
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
    schema::migrate(c, static_cast<int>(v));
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

  // The event a change appends to the log.
  struct Logged {
    std::string kind;
    std::string subject;
    std::string detail;  // JSON object text
    double time;
  };

  // The one write path of every mutator: under the lock, refuse a
  // read-only store, BEGIN IMMEDIATE, let `change` write the current rows
  // and say what to log (nullopt: nothing to change, rolled back, returns
  // 0; an empty kind: a change of the file's own meta data, which is not
  // an event of the robot's, committed without one), append that event,
  // COMMIT. Returns the event's seq once committed
  // (WAL, synchronous=FULL: durable before it is acknowledged).
  template <class Change>
  std::int64_t write(const std::string& doing, Change change) {
    std::lock_guard lock(mu);
    ensure_writable(doing);
    Txn t(*conn, doing);
    const std::optional<Logged> ev = change(*conn);
    if (!ev) return 0;
    std::int64_t seq = 0;
    if (!ev->kind.empty()) {
      Stmt s(*conn, "INSERT INTO event(time, kind, subject, detail) VALUES (?1, ?2, ?3, ?4)", doing);
      s.bind(1, ev->time).bind(2, ev->kind).bind(3, ev->subject).bind(4, ev->detail).run();
      seq = conn->last_insert_rowid();
    }
    t.commit(doing);
    return seq;
  }

  // Deletes the current row of `key` (a door, a hazard) through write(),
  // logging `kind` with the detail `from_row` makes of the old row (the
  // stepped `select`) plus the source; 0 and nothing written if there is
  // no row.
  template <class FromRow>
  std::int64_t remove_row(const char* noun, const char* field, const std::string& key, const std::string& source,
                          double time, const char* select, const char* del, const char* kind, FromRow from_row) {
    const std::string what = std::string("removal of ") + noun + " " + quote_value(key);
    check_text(what, field, key);
    check_text(what, "source", source);
    check_time(what, time);
    const std::string doing = "recording the " + what;
    return write(doing, [&](Conn& c) -> std::optional<Logged> {
      Stmt prev(c, select, doing);
      if (!prev.bind(1, key).step()) return std::nullopt;  // rolled back: nothing written
      Json detail = from_row(prev);
      detail["source"] = source;
      Stmt d(c, del, doing);
      d.bind(1, key).run();
      return Logged{kind, key, detail.dump(), time};
    });
  }

  void checkpoint_truncate() {
    int log = 0, done = 0;
    const int rc = sqlite3_wal_checkpoint_v2(conn->get(), "main", SQLITE_CHECKPOINT_TRUNCATE, &log, &done);
    scrub_pending = rc != SQLITE_OK;
  }
};

StateStore::StateStore(fs::path file) : StateStore(std::move(file), Options{}) {}
StateStore::StateStore(fs::path file, Options options)
    : impl_(std::make_unique<Impl>(std::move(file), options)) {}
StateStore::StateStore(StateStore&&) noexcept = default;
StateStore& StateStore::operator=(StateStore&&) noexcept = default;
StateStore::~StateStore() = default;

fs::path StateStore::data_folder() {
  const char* xdg = std::getenv("XDG_DATA_HOME");
  if (xdg && *xdg && fs::path(xdg).is_absolute()) return fs::path(xdg) / "hestia";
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
    throw StateError(Code::NotFound, "~/.local/share/hestia",
                     "there is no home folder (HOME is unset and the user has none)",
                     "set HOME or XDG_DATA_HOME, or give the state file's path");
  return fs::path(home) / ".local" / "share" / "hestia";
}

fs::path StateStore::legacy_default_path() { return data_folder() / "state.db"; }

std::string StateStore::house_folder_name(const std::string& house) {
  // FNV-1a, 64 bits: stable across builds and platforms (std::hash is not),
  // so a house keeps its folder. 48 bits shown: collisions between one
  // user's houses are not a concern.
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : house) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char hex[13];
  std::snprintf(hex, sizeof hex, "%012llx", static_cast<unsigned long long>(h >> 16));
  // Named after the first facts path (a folder, or a file without its .pl).
  const fs::path first = house.substr(0, house.find('\n'));
  std::string name = (first.extension() == ".pl" ? first.stem() : first.filename()).string();
  if (name.empty()) name = "house";
  // Only characters that are safe in any file system and shell.
  for (char& ch : name)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' || ch == '.')) ch = '_';
  if (name.size() > 64) name.resize(64);
  return name + "-" + hex;
}

fs::path StateStore::default_path(const std::string& house) {
  return data_folder() / "houses" / house_folder_name(house) / "state.db";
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
  const std::string doing = "recording " + what;
  return s.write(doing, [&](Conn& c) {
    Json detail{{"state", r.state}, {"previous", nullptr}, {"source", r.source}};
    Stmt prev(c, "SELECT state FROM door_state WHERE door = ?1", doing);
    if (prev.bind(1, r.door).step()) detail["previous"] = prev.text(0);
    Stmt up(c,
            "INSERT INTO door_state(door, state, source, time) VALUES (?1, ?2, ?3, ?4) "
            "ON CONFLICT(door) DO UPDATE SET state = excluded.state, source = excluded.source, "
            "time = excluded.time",
            doing);
    up.bind(1, r.door).bind(2, r.state).bind(3, r.source).bind(4, r.time).run();
    return Impl::Logged{"door", r.door, detail.dump(), r.time};
  });
}

std::int64_t StateStore::remove_door(const std::string& door, const std::string& source, double time) {
  return impl_->remove_row("door", "door name", door, source, time, "SELECT state FROM door_state WHERE door = ?1",
                           "DELETE FROM door_state WHERE door = ?1", "door_removed",
                           [](Stmt& prev) { return Json{{"state", prev.text(0)}}; });
}

std::int64_t StateStore::put_hazard(const HazardRecord& r) {
  Impl& s = *impl_;
  const std::string what = "hazard " + quote_value(r.id);
  s.check_text(what, "id", r.id);
  s.check_text(what, "kind", r.kind);
  s.check_text(what, "room", r.room);
  if (auto problem = shape_problem(r.shape)) s.invalid(what, "its " + std::string(shape_name(r.shape)) + ": " + *problem);
  if (!(r.confidence >= 0.0 && r.confidence <= 1.0))
    s.invalid(what, "the confidence " + number(r.confidence) + " is not in [0, 1]");
  s.check_text(what, "source", r.source);
  s.check_time(what, r.time);
  const Json shape = shape_to_json<Json>(r.shape);
  const std::string doing = "recording " + what;
  return s.write(doing, [&](Conn& c) {
    Stmt prev(c, "SELECT 1 FROM hazard WHERE id = ?1", doing);
    const bool replaced = prev.bind(1, r.id).step();
    Stmt up(c,
            "INSERT INTO hazard(id, kind, room, shape, confidence, source, time) "
            "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7) ON CONFLICT(id) DO UPDATE SET kind = excluded.kind, "
            "room = excluded.room, shape = excluded.shape, confidence = excluded.confidence, "
            "source = excluded.source, time = excluded.time",
            doing);
    up.bind(1, r.id).bind(2, r.kind).bind(3, r.room).bind(4, shape.dump()).bind(5, r.confidence);
    up.bind(6, r.source).bind(7, r.time).run();
    // The hazard object every command prints (the shape's fields beside
    // kind and room, not nested), less what the event itself says (id, time).
    Json detail{{"kind", r.kind}, {"room", r.room}};
    detail.update(shape);
    detail["confidence"] = r.confidence;
    detail["source"] = r.source;
    detail["replaced"] = replaced;
    return Impl::Logged{"hazard_added", r.id, detail.dump(), r.time};
  });
}

std::int64_t StateStore::remove_hazard(const std::string& id, const std::string& source, double time) {
  return impl_->remove_row("hazard", "id", id, source, time, "SELECT kind, room FROM hazard WHERE id = ?1",
                           "DELETE FROM hazard WHERE id = ?1", "hazard_removed",
                           [](Stmt& prev) { return Json{{"kind", prev.text(0)}, {"room", prev.text(1)}}; });
}

std::int64_t StateStore::remove_sighting(const std::string& person, const std::string& source, double time) {
  return impl_->remove_row("a sighting", "person", person, source, time,
                           "SELECT room FROM person_seen WHERE person = ?1", "DELETE FROM person_seen WHERE person = ?1",
                           "sighting_removed", [](Stmt& prev) { return Json{{"room", prev.text(0)}}; });
}

std::int64_t StateStore::record_sighting(const SightingRecord& r) {
  Impl& s = *impl_;
  const std::string what = "sighting of " + quote_value(r.person);
  s.check_text(what, "person", r.person);
  s.check_text(what, "room", r.room);
  s.check_text(what, "source", r.source);
  s.check_time(what, r.time);
  const std::string doing = "recording a sighting";  // no name: messages end up in logs
  return s.write(doing, [&](Conn& c) {
    Stmt up(c,
            "INSERT INTO person_seen(person, room, time, source) VALUES (?1, ?2, ?3, ?4) "
            "ON CONFLICT(person) DO UPDATE SET room = excluded.room, time = excluded.time, "
            "source = excluded.source",
            doing);
    up.bind(1, r.person).bind(2, r.room).bind(3, r.time).bind(4, r.source).run();
    const Json detail{{"room", r.room}, {"source", r.source}};
    return Impl::Logged{"person_seen", r.person, detail.dump(), r.time};
  });
}

namespace {
// The kinds the store writes with their own state change: append_event()
// refuses them.
constexpr const char* kOwnKinds[] = {"door",           "door_removed",   "hazard_added", "hazard_removed",
                                     "person_seen",    "sighting_removed", "person_forgotten", "person_enrolled",
                                     "objects_mapped", "state_adopted",  "state_released", "log_pruned"};
}  // namespace

std::int64_t StateStore::append_event(const std::string& kind, const std::string& subject,
                                      const std::string& detail, double time) {
  Impl& s = *impl_;
  const std::string what = "event " + quote_value(kind);
  s.check_text(what, "kind", kind);
  for (const char* own : kOwnKinds)
    if (kind == own)
      s.invalid(what, "kind " + quote_value(kind) + " is written by the store itself, with its state change");
  if (!subject.empty()) s.check_text(what, "subject", subject);
  s.check_text(what, "detail", detail, /*shape=*/true);
  if (detail.front() != '{' || detail.back() != '}')
    s.invalid(what, "the detail is not a JSON object (it must start with { and end with })");
  s.check_time(what, time);
  return s.write("recording " + what, [&](Conn&) { return Impl::Logged{kind, subject, detail, time}; });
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
  const std::string doing = "recording the " + what;
  return s.write(doing, [&](Conn& c) {
    std::vector<std::string> before;
    {
      Stmt q(c, "SELECT id FROM object ORDER BY id", doing);
      while (q.step()) before.push_back(q.text(0));
    }
    Stmt del(c, "DELETE FROM object", doing);
    del.run();
    for (const auto& o : objects) {
      Stmt ins(c,
               "INSERT INTO object(id, label, room, min_x, min_y, min_z, max_x, max_y, max_z, points, source, time) "
               "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)",
               doing);
      ins.bind(1, o.id).bind(2, o.label).bind(3, o.room).bind(4, o.min_x).bind(5, o.min_y).bind(6, o.min_z);
      ins.bind(7, o.max_x).bind(8, o.max_y).bind(9, o.max_z).bind(10, o.points).bind(11, source).bind(12, time).run();
    }
    std::vector<std::string> added, removed;
    std::set_difference(ids.begin(), ids.end(), before.begin(), before.end(), std::back_inserter(added));
    std::set_difference(before.begin(), before.end(), ids.begin(), ids.end(), std::back_inserter(removed));
    const Json detail{{"objects", objects.size()}, {"added", added}, {"removed", removed}, {"source", source}};
    return Impl::Logged{"objects_mapped", "", detail.dump(), time};
  });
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
  const std::int64_t seq = s.write(what, [&](Conn& c) {
    std::string name;
    {
      Stmt q(c, "SELECT name FROM person WHERE id = ?1", what);
      if (q.bind(1, person).step()) name = q.text(0);
    }
    // Counted as persons() counts them: an image cut a second way is one sample.
    static const std::string count_sql = "SELECT count(*) FROM person_sample WHERE person = ?1 AND extractor NOT LIKE '%" +
                                         std::string(kSecondFramingSuffix) + "'";
    std::int64_t samples = 0;
    {
      Stmt q(c, count_sql.c_str(), what);
      if (q.bind(1, person).step()) samples = q.integer(0);
    }
    Stmt del_samples(c, "DELETE FROM person_sample WHERE person = ?1", what);
    del_samples.bind(1, person).run();
    Stmt del_person(c, "DELETE FROM person WHERE id = ?1", what);
    del_person.bind(1, person).run();
    Stmt del_seen(c, "DELETE FROM person_seen WHERE person = ?1", what);
    const auto sightings = del_seen.bind(1, person).run();
    // Events that name the person by id, or by the name they were enrolled
    // under, as a JSON string anywhere in the detail.
    Stmt del_events(c,
                    "DELETE FROM event WHERE subject = ?1 OR instr(detail, ?2) > 0 OR "
                    "(?3 <> '' AND (subject = ?3 OR instr(detail, ?4) > 0))",
                    what);
    del_events.bind(1, person).bind(2, Json(person).dump());
    del_events.bind(3, name).bind(4, name.empty() ? std::string() : Json(name).dump());
    const auto events = del_events.run();
    const Json detail{{"sightings", sightings}, {"events", events}, {"samples", samples}};
    return Impl::Logged{"person_forgotten", "", detail.dump(), time};
  });
  // Committed. Now move the zeroed pages into the file and empty the WAL,
  // whose older frames still hold the name.
  std::lock_guard lock(s.mu);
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
  const std::string doing = "recording an enrolment";
  return s.write(doing, [&](Conn& c) {
    Stmt prev(c, "SELECT 1 FROM person WHERE id = ?1", doing);
    const bool fresh = !prev.bind(1, person.id).step();
    Stmt up(c,
            "INSERT INTO person(id, name, time) VALUES (?1, ?2, ?3) "
            "ON CONFLICT(id) DO UPDATE SET name = excluded.name",
            doing);
    up.bind(1, person.id).bind(2, person.name).bind(3, person.time).run();
    std::int64_t images = 0;
    for (const auto& sm : samples) {
      Stmt ins(c, "INSERT INTO person_sample(person, extractor, feature, image, time) VALUES (?1, ?2, ?3, ?4, ?5)",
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
    const Json detail{{"name", person.name},
                      {"samples", samples.size()},
                      {"images", images},
                      {"extractor", extractor.empty() ? std::string("none") : extractor},
                      {"new", fresh},
                      {"source", source}};
    return Impl::Logged{"person_enrolled", person.id, detail.dump(), person.time};
  });
}

std::string StateStore::house() const { return meta("house"); }

std::string StateStore::meta(const std::string& key) const {
  const auto v = impl_->rows<std::string>(
      "SELECT value FROM meta WHERE key = ?1", "reading its meta table", [](Stmt& q) { return q.text(0); },
      [&](Stmt& q) { q.bind(1, key); });
  return v.empty() ? std::string() : v.front();
}

std::int64_t StateStore::adopt(const Adoption& a, double time) {
  Impl& s = *impl_;
  const std::string from = a.from.string();
  s.check_text("adoption", "file", from);
  s.check_time("adoption", time);
  for (const auto& h : a.hazards)
    if (auto problem = shape_problem(h.shape)) s.invalid("adoption of hazard " + quote_value(h.id), *problem);
  const std::string doing = "taking over the records of '" + from + "'";
  return s.write(doing, [&](Conn& c) {
    for (const auto& d : a.doors) {
      Stmt q(c,
             "INSERT INTO door_state(door, state, source, time) VALUES (?1, ?2, ?3, ?4) ON CONFLICT(door) "
             "DO UPDATE SET state = excluded.state, source = excluded.source, time = excluded.time",
             doing);
      q.bind(1, d.door).bind(2, d.state).bind(3, d.source).bind(4, d.time).run();
    }
    for (const auto& h : a.hazards) {
      Stmt q(c,
             "INSERT OR REPLACE INTO hazard(id, kind, room, shape, confidence, source, time) "
             "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)",
             doing);
      q.bind(1, h.id).bind(2, h.kind).bind(3, h.room).bind(4, shape_to_json<Json>(h.shape).dump());
      q.bind(5, h.confidence).bind(6, h.source).bind(7, h.time).run();
    }
    for (const auto& r : a.sightings) {
      Stmt q(c, "INSERT OR REPLACE INTO person_seen(person, room, time, source) VALUES (?1, ?2, ?3, ?4)", doing);
      q.bind(1, r.person).bind(2, r.room).bind(3, r.time).bind(4, r.source).run();
    }
    std::int64_t persons = 0, samples = 0;
    for (const auto& p : a.persons) {
      Stmt q(c, "INSERT INTO person(id, name, time) VALUES (?1, ?2, ?3) ON CONFLICT(id) DO NOTHING", doing);
      if (q.bind(1, p.id).bind(2, p.name).bind(3, p.time).run() == 0) continue;  // enrolled here already
      ++persons;
      for (const auto& sm : a.samples) {
        if (sm.person != p.id) continue;
        Stmt ins(c, "INSERT INTO person_sample(person, extractor, feature, image, time) VALUES (?1, ?2, ?3, ?4, ?5)",
                 doing);
        ins.bind(1, p.id).bind(2, sm.extractor).bind_blob(3, sm.feature.data(), sm.feature.size() * sizeof(float));
        if (sm.image.empty())
          ins.bind_null(4);
        else
          ins.bind_blob(4, sm.image.data(), sm.image.size());
        ins.bind(5, sm.time).run();
        ++samples;
      }
    }
    for (const auto& o : a.objects) {
      Stmt ins(c,
               "INSERT OR REPLACE INTO object(id, label, room, min_x, min_y, min_z, max_x, max_y, max_z, points, "
               "source, time) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)",
               doing);
      ins.bind(1, o.id).bind(2, o.label).bind(3, o.room).bind(4, o.min_x).bind(5, o.min_y).bind(6, o.min_z);
      ins.bind(7, o.max_x).bind(8, o.max_y).bind(9, o.max_z).bind(10, o.points).bind(11, o.source).bind(12, o.time);
      ins.run();
    }
    for (const auto& e : a.events) {
      Stmt ins(c, "INSERT INTO event(time, kind, subject, detail) VALUES (?1, ?2, ?3, ?4)", doing);
      ins.bind(1, e.time).bind(2, e.kind).bind(3, e.subject).bind(4, e.detail).run();
    }
    Stmt m(c, "INSERT OR REPLACE INTO meta(key, value) VALUES ('adopted_from', ?1)", doing);
    m.bind(1, from).run();
    const Json detail{{"from", from},       {"doors", a.doors.size()},     {"hazards", a.hazards.size()},
                      {"sightings", a.sightings.size()}, {"persons", persons}, {"samples", samples},
                      {"objects", a.objects.size()}, {"events", a.events.size()}};
    return Impl::Logged{"state_adopted", "", detail.dump(), time};
  });
}

std::int64_t StateStore::release(const std::vector<std::string>& doors, const std::vector<std::string>& hazards,
                                 const std::vector<std::string>& sightings, bool events, const std::string& to,
                                 double time) {
  Impl& s = *impl_;
  s.check_text("release", "file", to);
  s.check_time("release", time);
  const std::string doing = "handing records over to '" + to + "'";
  return s.write(doing, [&](Conn& c) {
    auto del = [&](const char* sql, const std::vector<std::string>& keys) {
      std::int64_t n = 0;
      for (const auto& k : keys) {
        Stmt q(c, sql, doing);
        n += q.bind(1, k).run();
      }
      return n;
    };
    const auto d = del("DELETE FROM door_state WHERE door = ?1", doors);
    const auto h = del("DELETE FROM hazard WHERE id = ?1", hazards);
    const auto p = del("DELETE FROM person_seen WHERE person = ?1", sightings);
    std::int64_t e = 0;
    if (events) {
      Stmt q(c, "DELETE FROM event", doing);
      e = q.run();
      Stmt m(c, "INSERT OR REPLACE INTO meta(key, value) VALUES ('log_adopted_by', ?1)", doing);
      m.bind(1, to).run();
    }
    const Json detail{{"to", to}, {"doors", d}, {"hazards", h}, {"sightings", p}, {"events", e}};
    return Impl::Logged{"state_released", "", detail.dump(), time};
  });
}

void StateStore::set_house(const std::string& house) {
  Impl& s = *impl_;
  const std::string what = "the house it belongs to";
  s.check_text(what, "house", house);
  s.write("recording " + what, [&](Conn& c) {
    Stmt up(c, "INSERT INTO meta(key, value) VALUES ('house', ?1) ON CONFLICT(key) DO UPDATE SET value = ?1", what);
    up.bind(1, house).run();
    return Impl::Logged{"", "", "", 0.0};  // the file's own meta data: no event
  });
}

std::vector<PersonRecord> StateStore::persons() const {
  static const std::string sql =
      "SELECT p.id, p.name, p.time, (SELECT count(*) FROM person_sample m WHERE m.person = p.id "
      "AND m.extractor NOT LIKE '%" + std::string(kSecondFramingSuffix) + "') FROM person p ORDER BY p.id";
  return impl_->rows<PersonRecord>(
      sql.c_str(),
      "reading enrolled people", [](Stmt& q) {
        return PersonRecord{q.text(0), q.text(1), q.real(2), static_cast<std::size_t>(q.integer(3))};
      });
}

std::vector<PersonSample> StateStore::person_samples(const std::string& extractor) const {
  return impl_->rows<PersonSample>(
      "SELECT person, extractor, feature, image, time FROM person_sample "
      "WHERE ?1 = '' OR extractor = ?1 ORDER BY person, id",
      "reading enrolled samples",
      [](Stmt& q) {
        PersonSample sm;
        sm.person = q.text(0);
        sm.extractor = q.text(1);
        const std::string f = q.blob(2);
        sm.feature.resize(f.size() / sizeof(float));
        std::memcpy(sm.feature.data(), f.data(), sm.feature.size() * sizeof(float));
        sm.image = q.blob(3);
        sm.time = q.real(4);
        return sm;
      },
      [&](Stmt& q) { q.bind(1, extractor); });
}

std::vector<DoorRecord> StateStore::doors() const {
  return impl_->rows<DoorRecord>("SELECT door, state, source, time FROM door_state ORDER BY door", "reading doors",
                                 [](Stmt& q) { return DoorRecord{q.text(0), q.text(1), q.text(2), q.real(3)}; });
}

std::vector<HazardRecord> StateStore::hazards() const {
  const fs::path& file = impl_->file;
  return impl_->rows<HazardRecord>(
      "SELECT id, kind, room, shape, confidence, source, time FROM hazard ORDER BY id", "reading hazards",
      [&](Stmt& q) {
        HazardShape shape;
        try {
          shape = shape_from_json(Json::parse(q.text(3)));
        } catch (const std::exception& e) {  // only another writer than StateStore could have stored it
          throw StateError(Code::Corrupt, file, "hazard " + quote_value(q.text(0)) + ": " + e.what(), kLeftAsIs);
        }
        return HazardRecord{q.text(0), q.text(1), q.text(2), std::move(shape), q.real(4), q.text(5), q.real(6)};
      });
}

std::vector<UnreadableHazardRecord> StateStore::unreadable_hazards() const {
  return impl_->rows<UnreadableHazardRecord>(
      "SELECT id, kind, room, shape_text, confidence, source, time FROM hazard_unreadable ORDER BY id",
      "reading hazards kept from an older file", [](Stmt& q) {
        return UnreadableHazardRecord{q.text(0), q.text(1), q.text(2), q.text(3), q.real(4), q.text(5), q.real(6)};
      });
}

std::vector<SightingRecord> StateStore::sightings() const {
  return impl_->rows<SightingRecord>(
      "SELECT person, room, time, source FROM person_seen ORDER BY person", "reading sightings",
      [](Stmt& q) { return SightingRecord{q.text(0), q.text(1), q.real(2), q.text(3)}; });
}

namespace {
// A row of "SELECT seq, time, kind, subject, detail FROM event".
Event event_row(Stmt& q) { return Event{q.integer(0), q.real(1), q.text(2), q.text(3), q.text(4)}; }
}  // namespace

std::vector<Event> StateStore::events(double since, std::size_t limit) const {
  if (std::isnan(since)) impl_->invalid("reading events", "since is NaN");
  const auto max = static_cast<std::size_t>(std::numeric_limits<std::int64_t>::max());
  return impl_->rows<Event>(
      // The newest `limit` (seq DESC), handed back oldest first.
      "SELECT seq, time, kind, subject, detail FROM (SELECT * FROM event WHERE time >= ?1 "
      "ORDER BY seq DESC LIMIT ?2) ORDER BY seq",
      "reading events", event_row,
      [&](Stmt& q) { q.bind(1, since).bind(2, static_cast<std::int64_t>(limit > max ? max : limit)); });
}

std::vector<Event> StateStore::events_after(std::int64_t after, std::size_t limit) const {
  const auto max = static_cast<std::size_t>(std::numeric_limits<std::int64_t>::max());
  return impl_->rows<Event>(
      "SELECT seq, time, kind, subject, detail FROM event WHERE seq > ?1 ORDER BY seq LIMIT ?2",
      "reading events", event_row,
      [&](Stmt& q) { q.bind(1, after).bind(2, static_cast<std::int64_t>(limit > max ? max : limit)); });
}

std::int64_t StateStore::last_seq() const {
  Impl& s = *impl_;
  std::lock_guard lock(s.mu);
  return s.conn->scalar_int("SELECT seq FROM sqlite_sequence WHERE name = 'event'", "reading the last event number");
}

std::int64_t StateStore::first_seq() const {
  Impl& s = *impl_;
  std::lock_guard lock(s.mu);
  return s.conn->scalar_int("SELECT coalesce(min(seq), 0) FROM event", "reading the oldest event number");
}

std::int64_t StateStore::pruned_through() const {
  const std::string v = meta("pruned_through");
  std::int64_t n = 0;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), n);
  return ec == std::errc() && end == v.data() + v.size() ? n : 0;
}

namespace {
// The bytes one event counts for in event_log_bytes().
constexpr const char* kEventBytes =
    "length(CAST(kind AS BLOB)) + length(CAST(subject AS BLOB)) + length(CAST(detail AS BLOB)) + 16";
constexpr std::int64_t kScanPage = 10000;  // events summed under the lock at once
}  // namespace

std::uint64_t StateStore::event_log_bytes() const {
  Impl& s = *impl_;
  const std::string sql = std::string("SELECT coalesce(max(seq), 0), coalesce(sum(b), 0), count(*) FROM (SELECT seq, ") +
                          kEventBytes + " AS b FROM event WHERE seq > ?1 ORDER BY seq LIMIT ?2)";
  std::uint64_t total = 0;
  for (std::int64_t after = 0;;) {
    std::lock_guard lock(s.mu);
    Stmt q(*s.conn, sql.c_str(), "measuring the event log");
    q.bind(1, after).bind(2, kScanPage).step();
    total += static_cast<std::uint64_t>(q.integer(1));
    if (q.integer(2) < kScanPage) return total;
    after = q.integer(0);
  }
}

PrunedEvents StateStore::prune_events(const Retention& r, double now) {
  Impl& s = *impl_;
  const std::string what = "the retention policy of the event log";
  s.check_time(what, now);
  if (std::isnan(r.max_age_s) || r.max_age_s <= 0)
    s.invalid(what, "the age limit " + number(r.max_age_s) + " is not a positive number of seconds");
  if (r.batch == 0) s.invalid(what, "the batch size is 0");
  s.ensure_writable("applying " + what);
  const std::string doing = "applying " + what;
  const auto batch = static_cast<std::int64_t>(std::min<std::size_t>(r.batch, 1000000));
  PrunedEvents out;
  out.bytes_before = event_log_bytes();
  std::int64_t through = pruned_through();

  // Deletes, in one transaction, the events of `select` (seqs, oldest first,
  // at most ?2, with ?1 bound by `bind`); the number deleted.
  auto cancelled = [&] { return r.cancel && r.cancel->load(); };
  auto delete_batch = [&](const char* select, auto bind) {
    std::int64_t n = 0;
    if (cancelled()) return n;
    s.write(doing, [&](Conn& c) -> std::optional<Impl::Logged> {
      std::int64_t high = 0;
      {
        Stmt q(c, (std::string("SELECT coalesce(max(seq), 0), count(*) FROM (") + select + ")").c_str(), doing);
        bind(q);
        q.bind(2, batch).step();
        high = q.integer(0);
        n = q.integer(1);
      }
      if (n == 0) return std::nullopt;
      Stmt d(c, (std::string("DELETE FROM event WHERE seq IN (") + select + ")").c_str(), doing);
      bind(d);
      d.bind(2, batch).run();
      through = std::max(through, high);
      Stmt m(c, "INSERT INTO meta(key, value) VALUES ('pruned_through', ?1) "
                "ON CONFLICT(key) DO UPDATE SET value = ?1", doing);
      m.bind(1, std::to_string(through)).run();
      return Impl::Logged{"", "", "", 0.0};  // no event per batch; one log_pruned at the end
    });
    return n;
  };

  if (std::isfinite(r.max_age_s)) {
    const double cutoff = now - r.max_age_s;
    for (;;) {
      const std::int64_t n = delete_batch("SELECT seq FROM event WHERE time < ?1 ORDER BY seq LIMIT ?2",
                                          [&](Stmt& q) { q.bind(1, cutoff); });
      out.by_age += n;
      if (n < batch || cancelled()) break;
    }
  }

  std::uint64_t bytes = out.by_age > 0 ? event_log_bytes() : out.bytes_before;
  if (r.max_bytes > 0 && bytes > r.max_bytes && !cancelled()) {
    // Find the newest seq whose deletion (with every older one) brings the
    // log within the limit, a page at a time, then delete up to it.
    std::uint64_t excess = bytes - r.max_bytes, freed = 0;
    std::int64_t cut = 0;
    const std::string sql =
        std::string("SELECT seq, ") + kEventBytes + " FROM event WHERE seq > ?1 ORDER BY seq LIMIT ?2";
    for (bool more = true; more && freed < excess;) {
      std::lock_guard lock(s.mu);
      Stmt q(*s.conn, sql.c_str(), doing);
      q.bind(1, cut).bind(2, kScanPage);
      std::int64_t rows = 0;
      while (freed < excess && q.step()) {
        ++rows;
        cut = q.integer(0);
        freed += static_cast<std::uint64_t>(q.integer(1));
      }
      more = rows == kScanPage;
    }
    for (;;) {
      const std::int64_t n = delete_batch("SELECT seq FROM event WHERE seq <= ?1 ORDER BY seq LIMIT ?2",
                                          [&](Stmt& q) { q.bind(1, cut); });
      out.by_size += n;
      if (n < batch || cancelled()) break;
    }
    bytes = event_log_bytes();
  }
  out.bytes_after = bytes;
  out.through = through;
  if (out.by_age + out.by_size > 0) {
    const std::int64_t oldest = first_seq();
    Json detail{{"by_age", out.by_age},     {"by_size", out.by_size},
                {"through", through},       {"oldest_kept", oldest},
                {"bytes", bytes},           {"max_age_s", nullptr},
                {"max_bytes", nullptr}};
    if (std::isfinite(r.max_age_s)) detail["max_age_s"] = r.max_age_s;
    if (r.max_bytes > 0) detail["max_bytes"] = r.max_bytes;
    out.seq = s.write(doing, [&](Conn&) { return std::optional<Impl::Logged>(Impl::Logged{"log_pruned", "", detail.dump(), now}); });
    std::lock_guard lock(s.mu);
    s.checkpoint_truncate();
  }
  out.oldest_kept = first_seq();
  return out;
}

}  // namespace hestia::kb
