#include "state_schema.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdlib>
#include <iterator>
#include <string>

#include "hestia/kb/hazard_shape_json.hpp"

namespace hestia::kb::schema {

namespace {

// Migration steps in order: step i takes a file from version to-1 to `to`,
// running `sql` and then `then` (a step SQL alone cannot do). A released
// step is never edited; a change is a new step.
struct Migration {
  int to;
  const char* sql;
  void (*then)(sqlite::Conn&) = nullptr;
};

// Step 5: every hazard's shape from Prolog term text to the one JSON form
// (hazard_shape_json.hpp), so the store reads and checks shapes without a
// Prolog reader. A row whose text is not a shape the rules accept (the
// knowledge base never wrote one, but a direct writer could) is not lost:
// it moves to hazard_unreadable, and the knowledge base warns about it.
void hazard_shapes_to_json(sqlite::Conn& c) {
  const std::string doing = "migrating it to schema version 5 (hazard shapes)";
  sqlite::Stmt q(c, "SELECT id, kind, room, shape, confidence, source, time FROM hazard ORDER BY id", doing);
  while (q.step()) {
    const auto shape = shape_from_prolog_text(q.text(3));
    sqlite::Stmt ins(c,
                     shape ? "INSERT INTO hazard_v5(id, kind, room, shape, confidence, source, time) "
                             "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)"
                           : "INSERT INTO hazard_unreadable(id, kind, room, shape_text, confidence, source, time) "
                             "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)",
                     doing);
    ins.bind(1, q.text(0)).bind(2, q.text(1)).bind(3, q.text(2));
    ins.bind(4, shape ? shape_to_json<nlohmann::ordered_json>(*shape).dump() : q.text(3));
    ins.bind(5, q.real(4)).bind(6, q.text(5)).bind(7, q.real(6)).run();
  }
  c.exec("DROP TABLE hazard; ALTER TABLE hazard_v5 RENAME TO hazard;", doing);
}

const Migration kMigrations[] = {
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
    // 5: hazard shapes stored structurally (see hazard_shapes_to_json).
    {5, R"sql(
CREATE TABLE hazard_v5(
  id TEXT PRIMARY KEY NOT NULL,
  kind TEXT NOT NULL,
  room TEXT NOT NULL,
  shape TEXT NOT NULL CHECK(substr(shape, 1, 1) = '{'),  -- its JSON object (json_valid() is not allowed
                                                         -- in a schema with trusted_schema off)
  confidence REAL NOT NULL CHECK(confidence >= 0 AND confidence <= 1),
  source TEXT NOT NULL,
  time REAL NOT NULL);
CREATE TABLE hazard_unreadable(
  id TEXT PRIMARY KEY NOT NULL,
  kind TEXT NOT NULL,
  room TEXT NOT NULL,
  shape_text TEXT NOT NULL,
  confidence REAL NOT NULL,
  source TEXT NOT NULL,
  time REAL NOT NULL);
)sql",
     &hazard_shapes_to_json},
    // 6: facts about the file itself; "house" is the house it belongs to
    // (StateStore::house()).
    {6, R"sql(
CREATE TABLE meta(
  key TEXT PRIMARY KEY NOT NULL,
  value TEXT NOT NULL);
)sql"},
};
static_assert(std::size(kMigrations) == StateStore::kSchemaVersion);

// --- reading the Prolog text of version 4 shapes ------------------------------

// Numbers, names, ( ) [ ] and commas: all the shapes' terms contain.
class TermReader {
 public:
  explicit TermReader(std::string_view s) : s_(s) {}

  std::optional<Value> whole() {
    auto v = term(0);
    skip();
    if (!v || i_ != s_.size()) return std::nullopt;
    return v;
  }

 private:
  void skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool eat(char ch) {
    skip();
    if (i_ < s_.size() && s_[i_] == ch) {
      ++i_;
      return true;
    }
    return false;
  }
  // Items separated by commas up to `close`.
  std::optional<std::vector<Value>> items(char close, int depth) {
    std::vector<Value> out;
    if (eat(close)) return out;
    do {
      auto v = term(depth + 1);
      if (!v) return std::nullopt;
      out.push_back(std::move(*v));
    } while (eat(','));
    if (!eat(close)) return std::nullopt;
    return out;
  }
  std::optional<Value> term(int depth) {
    if (depth > 8) return std::nullopt;
    skip();
    if (i_ >= s_.size()) return std::nullopt;
    const char ch = s_[i_];
    if (eat('[')) {
      auto xs = items(']', depth);
      if (!xs) return std::nullopt;
      return Value::list(std::move(*xs));
    }
    if (std::islower(static_cast<unsigned char>(ch))) {
      const std::size_t b = i_;
      while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_')) ++i_;
      std::string name(s_.substr(b, i_ - b));
      if (i_ < s_.size() && s_[i_] == '(') {
        ++i_;
        auto args = items(')', depth);
        if (!args || args->empty()) return std::nullopt;
        return Value::compound(std::move(name), std::move(*args));
      }
      return Value::atom(std::move(name));
    }
    // A number: [+-] digits [. digits] [e [+-] digits], as Prolog writes them.
    const std::size_t b = i_;
    if (s_[i_] == '-' || s_[i_] == '+') ++i_;
    auto digits = [&] {
      const std::size_t d = i_;
      while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
      return i_ > d;
    };
    if (!digits()) return std::nullopt;
    if (i_ + 1 < s_.size() && s_[i_] == '.' && std::isdigit(static_cast<unsigned char>(s_[i_ + 1]))) {
      ++i_;
      digits();
    }
    if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
      ++i_;
      if (i_ < s_.size() && (s_[i_] == '-' || s_[i_] == '+')) ++i_;
      if (!digits()) return std::nullopt;
    }
    std::string text(s_.substr(b, i_ - b));
    if (text[0] == '+') text.erase(0, 1);
    double v = 0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
    if (r.ec != std::errc() || r.ptr != text.data() + text.size()) return std::nullopt;
    return Value::real(v);
  }

  std::string_view s_;
  std::size_t i_ = 0;
};

}  // namespace

std::optional<HazardShape> shape_from_prolog_text(std::string_view text) {
  auto term = TermReader(text).whole();
  if (!term) return std::nullopt;
  try {
    return shape_from_term(*term);
  } catch (const ShapeError&) {
    return std::nullopt;
  }
}

const std::vector<const char*>& probes(int version) {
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
  static const std::vector<const char*> v5 = [] {
    std::vector<const char*> v = v4;
    v.push_back("SELECT id, kind, room, shape_text, confidence, source, time FROM hazard_unreadable");
    return v;
  }();
  static const std::vector<const char*> v6 = [] {
    std::vector<const char*> v = v5;
    v.push_back("SELECT key, value FROM meta");
    return v;
  }();
  static const std::vector<const char*>* by_version[] = {&v1, &v2, &v3, &v4, &v5, &v6};
  static_assert(std::size(by_version) == StateStore::kSchemaVersion);
  return *by_version[std::clamp(version, 1, StateStore::kSchemaVersion) - 1];
}

void migrate(sqlite::Conn& c, int from) {
  for (const auto& m : kMigrations) {
    if (m.to <= from) continue;
    const std::string doing = "migrating it to schema version " + std::to_string(m.to);
    c.exec(m.sql, doing);
    if (m.then) m.then(c);
    const std::string set = "PRAGMA user_version = " + std::to_string(m.to);
    c.exec(set.c_str(), doing);
  }
}

}  // namespace hestia::kb::schema
