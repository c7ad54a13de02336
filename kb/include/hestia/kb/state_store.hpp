// The state store: Hestia's durable log and current dynamic state (door
// states, hazards, where people were last seen, the people the robot has
// learned to recognise, the object map) in one SQLite file, which belongs
// to one house (house()).
//
// The data flow is "commit first, assert second": the layer above writes a
// change here, and only after the mutator has returned tells the Prolog
// engine. This class never talks to Prolog.
//
// Contract
// - Units: every time is seconds since the Unix epoch (UTC), as given by
//   the caller (the observation's time, not the commit's); it must be
//   finite. Confidence is in [0, 1]. A hazard's shape is a HazardShape
//   (hazard_shape.hpp: metres and radians, map frame), stored
//   structurally in its one JSON form (hazard_shape_json.hpp) and checked
//   (shape_problem()) before it is written.
// - Text fields must be non-empty, valid UTF-8 without control characters,
//   at most kMaxNameBytes bytes (an append_event() detail may contain tab
//   and newline and have kMaxShapeBytes). A door state is one of open,
//   closed, unknown.
// - Durability: the file is in WAL mode with synchronous=FULL. Every
//   mutator is one transaction that changes the current state and appends
//   one Event; it returns only after COMMIT, so once it has returned the
//   change survives a crash of the process (and, as far as the disk honours
//   fsync, of the machine). If it throws, nothing was written -- except
//   after an I/O error during COMMIT itself (disk failing), when the change
//   may or may not have reached the disk: reopen and read to find out.
// - Event seqs are assigned in commit order, are unique and never reused
//   (not even after forget_person() deleted the newest events).
// - Privacy: secure_delete is on for every connection, so deleted rows are
//   overwritten with zeros. forget_person() deletes the person's sighting
//   and every event that names them, then checkpoints the WAL with TRUNCATE:
//   afterwards the name is in neither the database file nor its -wal file.
//   (If another connection's read keeps the checkpoint from finishing
//   within the busy timeout, the -wal file still holds the old pages until
//   the next checkpoint; the destructor tries again.)
// - Opening never resets, recreates or repairs an existing file. A new file
//   is built under a temporary name and moved into place only when complete,
//   so a crash while creating leaves no half-made file. An existing file is
//   used only if it is a Hestia state file of version <= kSchemaVersion;
//   an older one is migrated (all steps in one transaction). Anything else
//   (a newer version, a damaged file, a foreign or empty file, a directory)
//   is refused with a StateError and the file is left as it was.
// - Several StateStore objects, in one process or several, may use the same
//   file: SQLite serialises writers, and a writer waits up to
//   Options::busy_timeout_ms (polling about every millisecond) for
//   another's transaction before failing with StateError::Code::Locked.
//   Opening read-write takes the write lock once (to migrate, or to check
//   that it can), so a file locked for longer than the timeout is refused
//   at opening. Readers are never blocked by a writer (WAL). Opening or
//   destroying a second StateStore in a process leaves the first one's
//   SQLite locks in place (the file is only ever opened and closed through
//   SQLite, whose unix VFS keeps a process's POSIX locks across its own
//   closes), so another process still sees the first store as a user of
//   the WAL.
// - Thread safety: every member function may be called from any thread;
//   calls on one StateStore are serialised by an internal mutex (one SQLite
//   connection per StateStore). Use one StateStore per thread for parallel
//   reads.
// - Errors: everything fails with StateError (derived from Error), whose
//   what() names the file, says what went wrong and what to do next, and
//   whose code() tells the kind of failure. Invalid arguments are
//   StateError with Code::InvalidArgument, naming the bad value; nothing is
//   written. std::bad_alloc may escape.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "hestia/kb/engine.hpp"
#include "hestia/kb/hazard_shape.hpp"

namespace hestia::kb {

class StateError : public Error {
 public:
  enum class Code {
    InvalidArgument,  // a bad record or option; nothing was written
    NotFound,         // the file does not exist (read-only open)
    NotAFile,         // the path is a directory or another non-regular file
    Permission,       // the OS refused to create or open the file or folder
    ReadOnly,         // a write on a read-only store or a write-protected file
    Locked,           // another connection held the lock past the busy timeout
    Corrupt,          // damaged, empty, or not a Hestia state file
    TooNew,           // written by a newer Hestia (schema version too high)
    NeedsMigration,   // older schema, but opened read-only so not migrated
    Io,               // disk full, I/O error, or another SQLite failure
    OtherHouse,       // the file belongs to another house (KnowledgeBase)
  };

  // what() is "state file 'FILE': PROBLEM; ADVICE".
  StateError(Code code, std::filesystem::path file, const std::string& problem,
             const std::string& advice);

  Code code() const { return code_; }
  const std::filesystem::path& file() const { return file_; }

 private:
  Code code_;
  std::filesystem::path file_;
};

// The short name of a code, e.g. "locked" (for logs and the CLI).
const char* to_string(StateError::Code code);

struct DoorRecord {
  std::string door;
  std::string state;   // open | closed | unknown
  std::string source;  // who said so, e.g. "cli", "perception"
  double time = 0.0;   // seconds since the Unix epoch
};

struct HazardRecord {
  std::string id;
  std::string kind;
  std::string room;
  HazardShape shape;        // metres and radians, map frame
  double confidence = 1.0;  // [0, 1]
  std::string source;
  double time = 0.0;  // seconds since the Unix epoch
};

// A hazard of a file older than schema version 5 whose shape text is not a
// shape hazard_shape.hpp knows: kept by the migration, never replayed.
struct UnreadableHazardRecord {
  std::string id;
  std::string kind;
  std::string room;
  std::string shape_text;  // as the old file stored it (Prolog term text)
  double confidence = 1.0;
  std::string source;
  double time = 0.0;
};

struct SightingRecord {
  std::string person;
  std::string room;
  double time = 0.0;  // seconds since the Unix epoch
  std::string source;
};

// An enrolled person (issue #8): the id the facts use (person/2), the name
// given, when first enrolled, and how many samples are stored.
struct PersonRecord {
  std::string id;
  std::string name;
  double time = 0.0;         // seconds since the Unix epoch
  std::size_t samples = 0;   // filled in by persons() (second framings not counted); ignored by enroll_person()
};

// A sample whose extractor id ends with this is an enrolled image cut a
// second way: as the face detector cuts a face in a whole frame
// (docs/people.md, "Enrolment through the detector"). It is the same image
// as the sample stored beside it, so persons() does not count it.
inline constexpr const char* kSecondFramingSuffix = "+detected";

// One stored sample of a person: a feature vector made by `extractor` (an
// id naming the extractor and its parameters; features of different
// extractors are never compared), and the aligned crop as an encoded image
// (PNG bytes) only when the user asked to keep images.
struct PersonSample {
  std::string person;
  std::string extractor;
  std::vector<float> feature;  // stored as float32 in host byte order
  std::string image;           // empty: not kept
  double time = 0.0;
};

// One object of the semantic object map (issue #7, thesis 4.2.4): an
// instance of a label with the room it is in ("unknown" when its centre is
// in no room's region) and its axis-aligned box, map frame, metres.
struct ObjectRecord {
  std::string id;     // e.g. microwave_1
  std::string label;  // e.g. microwave
  std::string room;
  double min_x = 0, min_y = 0, min_z = 0, max_x = 0, max_y = 0, max_z = 0;
  std::int64_t points = 0;  // points accumulated for it
  std::string source;
  double time = 0.0;  // seconds since the Unix epoch
};

// One entry of the durable log.
//   kind              subject    detail (a JSON object)
//   door              door       {"state","previous" (null if none),"source"}
//   door_removed      door       {"state","source"}  (source: who removed it)
//   hazard_added      hazard id  {"kind","room","shape","confidence","source","replaced"}
//                                (shape: the JSON object of hazard_shape_json.hpp;
//                                Prolog text in events written before schema 5)
//   hazard_removed    hazard id  {"kind","room","source"}  (source: who removed it)
//   person_seen       person     {"room","source"}
//   sighting_removed  person     {"room","source"}  (source: who removed it)
//   person_enrolled   person id  {"name","samples","images","extractor","new","source"}
//   person_forgotten  ""         {"sightings","events","samples"}  (counts deleted; no name)
//   objects_mapped    ""         {"objects","added","removed","source"}  (ids added and gone)
//   state_adopted     ""         see adopt()
//   state_released    ""         see release()
//   log_pruned        ""         see prune_events()
//   (any other kind)  as given   as given, through append_event() (e.g. the
//                                controller's "decision" events)
struct Event {
  std::int64_t seq = 0;  // commit order, from 1
  double time = 0.0;     // the record's time, seconds since the Unix epoch
  std::string kind;
  std::string subject;
  std::string detail;  // JSON text
};

// Records one state file takes over from another (KnowledgeBase's adoption
// of the legacy default file, see knowledge_base.hpp).
struct Adoption {
  std::filesystem::path from;  // the file they come from
  std::vector<DoorRecord> doors;
  std::vector<HazardRecord> hazards;
  std::vector<SightingRecord> sightings;
  std::vector<PersonRecord> persons;
  std::vector<PersonSample> samples;
  std::vector<ObjectRecord> objects;
  std::vector<Event> events;  // appended in seq order, with this file's new seqs
};

// The event log's retention policy (prune_events()). Issue #15: a robot
// runs for months, so the log must not grow without end.
//
// Why 256 MiB: at the rates a home robot logs (a door, a sighting or a
// decision every few seconds, ~250 bytes each: ~2-3 MB a day) 90 days stay
// below it, so the age limit is the one that normally applies; the size
// limit catches a runaway writer. It also bounds what opening costs: the
// integrity check at opening reads the whole file (~0.8 s per 100 MB here),
// about 2 s at 256 MiB.
struct Retention {
  static constexpr double kDefaultMaxAgeS = 90.0 * 86400.0;
  static constexpr std::uint64_t kDefaultMaxBytes = 256ULL * 1024 * 1024;
  // Events whose time is more than this many seconds before `now` go.
  // +infinity: no age limit. Must be > 0 (NaN refused).
  double max_age_s = kDefaultMaxAgeS;
  // Then, oldest first, events go until the log's size (event_log_bytes())
  // is at most this. 0: no size limit.
  std::uint64_t max_bytes = kDefaultMaxBytes;
  // Events deleted per transaction (>= 1). The store's lock is released
  // between batches, so writers and readers of the same StateStore wait at
  // most one batch (a few milliseconds at 1000).
  std::size_t batch = 1000;
  // If set, checked before each batch: once true, prune_events() stops
  // (what is deleted stays deleted, and is recorded as usual), so a
  // server's stop never waits for a long prune.
  const std::atomic<bool>* cancel = nullptr;
};

// What prune_events() did.
struct PrunedEvents {
  std::int64_t by_age = 0;        // events deleted for their age
  std::int64_t by_size = 0;       // events deleted for the size limit
  std::int64_t through = 0;       // the highest seq the policy ever deleted (pruned_through())
  std::int64_t oldest_kept = 0;   // the oldest seq left (0: the log is empty)
  std::uint64_t bytes_before = 0; // event_log_bytes() before and after
  std::uint64_t bytes_after = 0;
  std::int64_t seq = 0;           // the log_pruned event appended (0: nothing deleted, nothing appended)
};

class StateStore {
 public:
  static constexpr int kSchemaVersion = 6;
  static constexpr std::size_t kMaxNameBytes = 1024;
  static constexpr std::size_t kMaxShapeBytes = 64 * 1024;

  struct Options {
    // Open an existing file for reading only: mutators throw
    // Code::ReadOnly; an absent file is Code::NotFound (nothing is created);
    // an older schema is Code::NeedsMigration (not migrated). As for any
    // WAL file, reading needs the -shm file to exist or its folder to be
    // writable.
    bool read_only = false;
    // How long to wait for another connection's lock, in milliseconds (>= 0).
    int busy_timeout_ms = 2000;
    // Run PRAGMA quick_check when opening (reads the whole file: about
    // 0.8 s per 100 MB here); a failure is Code::Corrupt.
    bool check_integrity = true;
  };

  // Opens `file`, creating it (mode 0600) and missing parent folders (mode
  // 0700) if it does not exist, and migrating an older schema.
  explicit StateStore(std::filesystem::path file);
  StateStore(std::filesystem::path file, Options options);
  StateStore(StateStore&&) noexcept;
  StateStore& operator=(StateStore&&) noexcept;
  StateStore(const StateStore&) = delete;
  StateStore& operator=(const StateStore&) = delete;
  ~StateStore();  // a moved-from StateStore may only be destroyed or assigned

  // Hestia's data folder: $XDG_DATA_HOME/hestia if XDG_DATA_HOME is an
  // absolute path, else $HOME/.local/share/hestia (HOME from the password
  // database if unset). Throws StateError if there is no home folder.
  static std::filesystem::path data_folder();
  // The default state file of a house, named by its identity (the text
  // KnowledgeBase::house_of() makes, in practice the canonical path of its
  // facts folder): data_folder()/houses/<house_folder_name(house)>/state.db.
  static std::filesystem::path default_path(const std::string& house);
  // "<name>-<12 hex digits of the FNV-1a hash of `house`>", e.g.
  // "flat-3f2a9c01b7e4", where name is the last part of the first path in
  // `house` (without .pl for a file): readable, and distinct for two houses
  // whose folders have the same name. Characters other than letters, digits,
  // '-', '_' and '.' become '_'.
  static std::string house_folder_name(const std::string& house);
  // The one default state file of Hestia before state files were per house
  // (data_folder()/state.db); KnowledgeBase adopts its records.
  static std::filesystem::path legacy_default_path();

  const std::filesystem::path& path() const;
  int schema_version() const;  // kSchemaVersion once opened
  bool read_only() const;

  // Mutators: one transaction each, durable when they return. They return
  // the seq of the event appended.

  // Upsert: one current row per door.
  std::int64_t set_door(const DoorRecord& record);
  // Deletes the door's state; returns 0 (and writes nothing) if there is none.
  std::int64_t remove_door(const std::string& door, const std::string& source, double time);
  // Upsert by id. The shape must be valid (shape_problem()).
  std::int64_t put_hazard(const HazardRecord& record);
  // Deletes the hazard; returns 0 (and writes nothing) if there is none.
  std::int64_t remove_hazard(const std::string& id, const std::string& source, double time);
  // The current row per person is where they were last recorded.
  std::int64_t record_sighting(const SightingRecord& record);
  // Deletes the person's sighting (not their enrolment); returns 0 (and
  // writes nothing) if there is none.
  std::int64_t remove_sighting(const std::string& person, const std::string& source, double time);
  // Deletes the person's enrolment (person row, every sample and image),
  // sighting, and every event whose subject is the person (id or enrolled
  // name) or whose detail has a JSON string equal to either, appends a
  // person_forgotten event that does not name them, and scrubs the file
  // (see Privacy above). Door and hazard rows are not changed. Appends the
  // event even if nothing was known about the person.
  std::int64_t forget_person(const std::string& person, double time);
  // Adds samples of a person (creating the person, or renaming an enrolled
  // one to person.name), in one transaction with one person_enrolled event.
  // Features must be non-empty and finite. Earlier samples are kept.
  std::int64_t enroll_person(const PersonRecord& person, const std::vector<PersonSample>& samples,
                             const std::string& source);

  // Replaces the whole object map with `objects` (ids unique, min <= max,
  // finite), in one transaction with one objects_mapped event.
  std::int64_t replace_objects(const std::vector<ObjectRecord>& objects, const std::string& source, double time);

  // Appends one event that changes no current state: a record of what the
  // robot decided (the controller logs kind "decision"). `kind` is a name
  // (text as above) other than the kinds the store writes itself (door,
  // door_removed, hazard_added, hazard_removed, person_seen,
  // sighting_removed, person_forgotten, person_enrolled, objects_mapped, state_adopted,
  // state_released); `subject`
  // may be empty; `detail` is JSON object text of at most kMaxShapeBytes
  // bytes, stored as given (the caller makes it, e.g. with nlohmann-json).
  std::int64_t append_event(const std::string& kind, const std::string& subject,
                            const std::string& detail, double time);

  // Records the house this file belongs to (the "house" row of its meta
  // table; no event: it is not something the robot observed). `house` is
  // the house's identity text (KnowledgeBase::house_of()).
  void set_house(const std::string& house);
  // The house this file belongs to, or "" if none was recorded (a file made
  // before schema version 6, or by a caller that never set it).
  std::string house() const;

  // Writes every record of `a` (upserting current rows; samples of a
  // person already enrolled here are not added twice), appends its events,
  // sets the meta row "adopted_from" to a.from and appends one
  // state_adopted event {"from","doors","hazards","sightings","persons",
  // "samples","objects","events"} (counts): one transaction.
  std::int64_t adopt(const Adoption& a, double time);
  // Deletes the named doors, hazards and sightings (records another file
  // took over), and every event if `events` is true (then setting the
  // meta row "log_adopted_by" to `to`), with one
  // state_released event {"to","doors","hazards","sightings","events"}:
  // one transaction.
  std::int64_t release(const std::vector<std::string>& doors, const std::vector<std::string>& hazards,
                       const std::vector<std::string>& sightings, bool events, const std::string& to,
                       double time);
  // A row of the meta table ("" if absent): "house", "adopted_from",
  // "log_adopted_by".
  std::string meta(const std::string& key) const;

  // Current state.
  std::vector<DoorRecord> doors() const;          // sorted by door (bytewise)
  std::vector<HazardRecord> hazards() const;      // sorted by id
  std::vector<SightingRecord> sightings() const;  // sorted by person
  std::vector<PersonRecord> persons() const;      // sorted by id, with sample counts
  std::vector<ObjectRecord> objects() const;      // sorted by id
  // Hazards an older file stored with a shape that could not be read.
  std::vector<UnreadableHazardRecord> unreadable_hazards() const;  // sorted by id
  // Samples made by `extractor` (every sample if empty), by person then in
  // the order they were stored.
  std::vector<PersonSample> person_samples(const std::string& extractor = "") const;

  // Events with time >= since, in seq order; if more than `limit` match,
  // only the newest `limit` of them (still in seq order).
  std::vector<Event> events(double since = -std::numeric_limits<double>::infinity(),
                            std::size_t limit = std::numeric_limits<std::size_t>::max()) const;
  // Events with seq > after, in seq order; at most `limit`, the oldest of
  // them (a reader following the log pages through it with the last seq
  // it got).
  std::vector<Event> events_after(std::int64_t after,
                                  std::size_t limit = std::numeric_limits<std::size_t>::max()) const;
  // The highest seq ever assigned (0 for a new file), even if that event
  // has since been deleted by forget_person() or prune_events().
  std::int64_t last_seq() const;
  // The oldest seq still in the log (0 if it is empty).
  std::int64_t first_seq() const;

  // Applies the retention policy: deletes the events older than
  // r.max_age_s before `now` (seconds since the Unix epoch, finite), then
  // the oldest events while the log is over r.max_bytes, in batches of
  // r.batch, each its own transaction (the lock is released between them:
  // a long prune never blocks other calls for long). If anything was
  // deleted it appends one log_pruned event {"by_age","by_size","through",
  // "oldest_kept","bytes","max_age_s" (null: none),"max_bytes" (null:
  // none)} -- counts and seqs, never a deleted record's content -- records
  // the meta row "pruned_through" (pruned_through()), and checkpoints the
  // WAL with TRUNCATE, so deleted records are zeroed (secure_delete) and
  // leave the -wal file too, as after forget_person(). Seqs are not
  // reused: the next event still gets last_seq() + 1. The file does not
  // shrink (SQLite reuses the freed pages; no VACUUM, which would rewrite
  // the whole file under the write lock). Safe while other connections
  // write: a batch waits for the write lock like any mutator. Throws
  // StateError (InvalidArgument for a bad policy, ReadOnly, Locked, Io);
  // batches committed before a failure stay deleted.
  PrunedEvents prune_events(const Retention& r, double now);
  // The log's size in bytes: the sum over its events of the bytes of
  // kind, subject and detail plus 16 (seq and time). The file is larger
  // (indexes, page overhead, the other tables). Reads every event, in
  // pages, releasing the lock between them.
  std::uint64_t event_log_bytes() const;
  // The highest seq prune_events() ever deleted (0: never), from the meta
  // row "pruned_through". A reader resuming after a seq below it has
  // missed records that are gone (the event stream says so).
  std::int64_t pruned_through() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hestia::kb
