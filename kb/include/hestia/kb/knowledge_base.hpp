// The knowledge base as the rest of Hestia sees it: house facts plus the
// robot's durable dynamic state, behind the one API that changes them.
//
// Contract
// - Every change is written to the state store (and committed) first and
//   asserted in the Prolog engine second, so what the engine believes after
//   a crash is what was acknowledged before it. A change is validated
//   against the facts (the door exists, the state is known) before anything
//   is written: a rejected change writes nothing.
// - On construction the engine holds the facts files plus the replayed
//   state, and nothing of the robot-set state (robot_state.pl) an
//   earlier KnowledgeBase in this process left behind. A stored record the facts no longer support (a door that was
//   removed from the house) is kept in the store, skipped in the engine and
//   reported in warnings(): nothing is lost. prune() removes such records.
// - A state file belongs to one house (StateStore::house(), set to
//   house_of(facts) the first time a house opens the file read-write). A
//   file of another house is opened, but its door states, hazards,
//   sightings and objects are not replayed (a warning names the file, the
//   house it belongs to and what to do) and changing them is refused
//   (StateError, Code::OtherHouse). Enrolled people are not house
//   specific: they are replayed from any file.
// - Default state (Options::default_state): each house has its own file,
//   StateStore::default_path(house_of(facts)). On the first use of a
//   house's default file, the records of the one default file of older
//   Hestia versions (StateStore::legacy_default_path()) that this house's
//   facts support (doors it has, hazards, sightings and objects in its
//   rooms) move into it, with a warning (code state_adopted) saying so:
//   they are committed in the house's file first, and only then deleted
//   from the old one (a crash in between leaves them in both, never in
//   neither). Enrolled people and their samples are copied, not moved,
//   so every house that adopts the old file knows them (forget a person
//   in each house's state). The log moves to the first house that adopts
//   the old file. Records no house has taken stay in the old file. A
//   read-only open adopts too: the one time it creates a file. An old file
//   that cannot be opened is reported in warnings() and left as it is.
// - Times are seconds since the Unix epoch; sources are short names of who
//   said so ("cli", "perception", "console").
// - Thread safety: as Engine and StateStore: calls may come from any
//   thread; mutators are serialised.
// - Errors: FactsError (bad facts), StateError (state file unusable),
//   PrologError (e.g. existence_error(door, D) for an unknown door, with
//   suggestions in its message).
#pragma once

#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "hestia/kb/engine.hpp"
#include "hestia/kb/state_store.hpp"

namespace hestia::kb {

class KnowledgeBase {
 public:
  struct Options {
    std::vector<std::filesystem::path> facts;  // files or folders; empty: the default house
    std::filesystem::path state;               // empty: no state store (facts only)
    // Open the state for reading only: an absent file is then an empty
    // state (nothing is created) and mutators throw StateError.
    bool read_only = false;
    // With `state` empty: use the house's default state file (see above)
    // instead of none.
    bool default_state = false;
  };

  // A record prune() removed (or would remove, in a dry run).
  struct Pruned {
    std::string kind;  // door | hazard | sighting | object
    std::string id;    // the door, hazard, person or object
    std::string why;   // what the facts say, e.g. the door does not exist
  };

  // The identity of the house that `facts` (files or folders, empty: the
  // default house) describe: their canonical paths, one a line.
  static std::string house_of(const std::vector<std::filesystem::path>& facts);

  explicit KnowledgeBase(const Options& options);

  Engine& engine() { return engine_; }
  // Null when opened without a state file, or read-only with none there.
  const StateStore* store() const { return store_.get(); }
  // Facts warnings, then notes on the state file: records adopted from the
  // legacy default file, a file of another house, stored records that could
  // not be replayed.
  const std::vector<Diagnostic>& warnings() const { return warnings_; }
  // house_of(Options::facts).
  const std::string& house() const { return house_; }

  // Removes the door states, hazards, sightings and objects the facts no
  // longer support (the ones skipped at replay: a door or room that no
  // longer exists), each door, hazard and sighting with its own logged
  // event (door_removed, hazard_removed, sighting_removed; source
  // `source`), the objects with one objects_mapped event, and returns
  // them in the order replay met them; with dry_run, returns them and changes nothing.
  // Nothing is pruned from a file of another house (it is not replayed).
  std::vector<Pruned> prune(bool dry_run, const std::string& source, double time);

  // Applies the event log's retention policy (StateStore::prune_events).
  // The engine is not told: the log is history, not what it believes.
  // Not serialised with the other mutators: the prune's batches take the
  // store's lock one at a time, so changes go on meanwhile. Throws what
  // prune_events() throws, and Error without a state file.
  PrunedEvents prune_events(const Retention& r, double now);

  // Commit, then assert. Return the state store's event seq.
  std::int64_t set_door_state(const std::string& door, const std::string& state,
                              const std::string& source, double time);
  std::int64_t add_hazard(const HazardRecord& hazard);
  std::int64_t remove_hazard(const std::string& id, const std::string& source, double time);
  std::int64_t record_sighting(const SightingRecord& sighting);
  // Replaces the semantic object map (issue #7): every object checked
  // (objects:check_object/4: a known room or "unknown", a valid box), then
  // StateStore::replace_objects, then objects:object/4 in the engine.
  std::int64_t set_objects(const std::vector<ObjectRecord>& objects, const std::string& source, double time);
  // Enrolled people (issue #8): the store keeps their samples; the engine
  // gets person(Id, Name) for each one the facts files do not already
  // declare, so the rules (person_location/3, see_person/3) and the
  // console see them. `person.id` must be a Prolog atom name as the facts
  // use (e.g. ana); the caller checks its form.
  std::int64_t enroll_person(const PersonRecord& person, const std::vector<PersonSample>& samples,
                             const std::string& source);
  // Forgets the person in the store (StateStore::forget_person: samples,
  // sightings, log entries, scrubbed file), then in the engine: the
  // person/2 fact their enrolment made and their sighting. A person/2 fact
  // from a facts file stays (the file is the caretaker's): declared_in_facts()
  // tells the caller to say so.
  std::int64_t forget_person(const std::string& id, double time);
  // True if the facts files (not an enrolment) declare person(Id, _).
  bool declared_in_facts(const std::string& id);
  // A durable record of a decision (no fact changes): StateStore::append_event.
  std::int64_t log_event(const std::string& kind, const std::string& subject,
                         const std::string& detail_json, double time);

  // What sync() read and what the engine could not take.
  struct Synced {
    std::vector<Event> events;      // every event read, in seq order, whatever its kind
    std::vector<Diagnostic> notes;  // not_replayed warnings, as replay makes them
  };
  // Brings the engine up to date with what any connection committed to the
  // state file after event `after` (another process: a `hestia door close`
  // beside a running `hestia serve`; or this one). Reads the events after
  // `after` (at most `limit`, the oldest first) and, for what each names,
  // makes the engine believe the store's current record as replay does at
  // construction:
  //   door              the door's state
  //   hazard_added/_removed  the hazard, or its absence
  //   person_seen       the sighting
  //   person_enrolled   the person
  //   person_forgotten  drops every enrolment and sighting the engine has
  //                     and the store no longer has
  //   objects_mapped    the whole object map
  //   state_adopted     all of the above
  // The current record, not the event's detail: several events on one
  // subject end in the store's state, and a change this KnowledgeBase made
  // itself is applied again, which changes nothing. door_removed and
  // sighting_removed (prune()) change nothing: they remove records the
  // engine never took. Other kinds ("decision", ...) do not touch the
  // engine. A record the facts do not support is skipped with a note, as
  // at replay. Of a file of another house only people are applied.
  // Serialised with the mutators, so a sync never undoes a change this
  // process committed after the sync read the store. Without a store:
  // nothing. Throws StateError if the store cannot be read.
  Synced sync(std::int64_t after, std::size_t limit = 256);

  static double now();  // seconds since the Unix epoch

 private:
  StateStore& writable_store(bool house_record = true);
  void open_state(const Options& options);
  void adopt_legacy(const std::filesystem::path& legacy, StateStore& own);
  void replay(bool house_records);

  Engine& engine_;
  std::unique_ptr<StateStore> store_;
  std::vector<Diagnostic> warnings_;
  std::string house_;
  std::string other_house_;      // the house the open file belongs to, if not this one
  std::vector<Pruned> unsupported_;  // records replay skipped
  std::mutex write_mutex_;
};

}  // namespace hestia::kb
