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
//   state. A stored record the facts no longer support (a door that was
//   removed from the house) is kept in the store, skipped in the engine and
//   reported in warnings(): nothing is lost.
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
  };

  explicit KnowledgeBase(const Options& options);

  Engine& engine() { return engine_; }
  // Null when opened without a state file, or read-only with none there.
  const StateStore* store() const { return store_.get(); }
  // Facts warnings, then notes on stored records that could not be replayed.
  const std::vector<Diagnostic>& warnings() const { return warnings_; }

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

  static double now();  // seconds since the Unix epoch

 private:
  StateStore& writable_store();
  void replay();

  Engine& engine_;
  std::unique_ptr<StateStore> store_;
  std::vector<Diagnostic> warnings_;
  std::mutex write_mutex_;
};

}  // namespace hestia::kb
