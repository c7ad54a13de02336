#include "hestia/kb/knowledge_base.hpp"

#include <algorithm>
#include <chrono>
#include <optional>
#include <set>
#include <utility>

#include "hestia/kb/api.hpp"

namespace hestia::kb {
namespace fs = std::filesystem;

namespace {

Diagnostic state_note(const fs::path& state, const char* code, std::string message) {
  Diagnostic d;
  d.file = state.string();
  d.severity = Diagnostic::Severity::Warning;
  d.code = code;
  d.message = std::move(message);
  return d;
}

Diagnostic replay_note(const fs::path& state, const std::string& what, const std::string& why) {
  return state_note(state, "not_replayed", what + " is kept in the state file but not used: " + why);
}

// The house's name as people know it: its folder's name.
std::string house_name(const std::string& house) {
  const std::string first = house.substr(0, house.find('\n'));
  return fs::path(first).filename().string();
}

}  // namespace

double KnowledgeBase::now() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

KnowledgeBase::KnowledgeBase(const Options& options) : engine_(Engine::instance()) {
  std::vector<fs::path> paths = options.facts;
  if (paths.empty()) paths.push_back(Engine::default_house());
  // Robot-set state from a previous run must not leak into this one. It
  // is cleared before the facts are replaced: an enrolled person's
  // house:person/2 belongs to the house it was enrolled in.
  api::clear_robot_state(engine_);
  warnings_ = engine_.load_facts(Engine::expand_facts_paths(paths));
  house_ = house_of(options.facts);
  open_state(options);
}

std::string KnowledgeBase::house_of(const std::vector<fs::path>& facts) {
  std::vector<fs::path> paths = facts;
  if (paths.empty()) paths.push_back(Engine::default_house());
  std::string out;
  std::vector<std::string> seen;
  for (const auto& p : paths) {
    std::error_code ec;
    fs::path c = fs::weakly_canonical(fs::absolute(p), ec);
    const std::string s = (ec ? fs::absolute(p) : c).lexically_normal().string();
    if (std::find(seen.begin(), seen.end(), s) != seen.end()) continue;
    seen.push_back(s);
    if (!out.empty()) out += '\n';
    out += s;
  }
  return out;
}

void KnowledgeBase::open_state(const Options& options) {
  fs::path file = options.state;
  if (file.empty()) {
    if (!options.default_state) return;  // facts only
    file = StateStore::default_path(house_);
    const fs::path legacy = StateStore::legacy_default_path();
    if (fs::exists(legacy)) {
      // Even a read-only command adopts (the one time it creates a file):
      // otherwise the first command after an upgrade would show none of
      // the house's state.
      StateStore own(file);
      if (own.house().empty()) own.set_house(house_);
      if (own.house() == house_ && own.meta("adopted_from").empty()) adopt_legacy(legacy, own);
    }
  }
  if (options.read_only && !fs::exists(file)) return;  // empty state, nothing created
  StateStore::Options so;
  so.read_only = options.read_only;
  store_ = std::make_unique<StateStore>(file, so);
  const std::string owner = store_->house();
  if (owner.empty() && !options.read_only) store_->set_house(house_);
  if (!owner.empty() && owner != house_) {
    other_house_ = owner;
    warnings_.push_back(state_note(
        file, "other_house",
        "this state file belongs to the house '" + house_name(owner) + "' (" + owner +
            "), not to this one (" + house_ + "): its door states, hazards, sightings and objects are not "
            "used, and changes to them are refused; use this house's own state (leave out --state) or "
            "give another file with --state"));
  }
  replay(other_house_.empty());
}

void KnowledgeBase::adopt_legacy(const fs::path& legacy, StateStore& own) {
  std::optional<StateStore> opened;
  try {
    opened.emplace(legacy);  // read-write: migrates an older file, keeping every record
  } catch (const StateError& e) {
    warnings_.push_back(state_note(legacy, "state_not_adopted",
                                   std::string("the records of this older default state file could not be "
                                               "moved to this house's own file, so they are not used: ") +
                                       e.what()));
    return;
  }
  StateStore& old = *opened;
  const bool log_taken = !old.meta("log_adopted_by").empty();
  Adoption a;
  a.from = legacy;
  // Supported: the check the knowledge base makes before a change passes.
  auto supported = [](auto check) {
    try {
      check();
      return true;
    } catch (const PrologError&) {
      return false;
    }
  };
  std::vector<std::string> doors, hazards, sightings;
  for (const DoorRecord& d : old.doors())
    if (supported([&] { api::check_door_state(engine_, d.door, d.state); })) {
      a.doors.push_back(d);
      doors.push_back(d.door);
    }
  for (const HazardRecord& h : old.hazards())
    if (supported([&] { api::check_observed_hazard(engine_, h); })) {
      a.hazards.push_back(h);
      hazards.push_back(h.id);
    }
  // A sighting needs its person: the old file's enrolled people first
  // (replay makes them again from this house's file).
  for (const PersonRecord& p : old.persons()) supported([&] { api::enroll_person(engine_, p.id, p.name); });
  for (const SightingRecord& s : old.sightings())
    if (supported([&] { api::check_sighting(engine_, s); })) {
      a.sightings.push_back(s);
      sightings.push_back(s.person);
    }
  for (const ObjectRecord& o : old.objects())
    if (supported([&] { api::check_object(engine_, o); })) a.objects.push_back(o);
  a.persons = old.persons();
  a.samples = old.person_samples();
  if (!log_taken) a.events = old.events();
  const double t = now();
  own.adopt(a, t);  // committed here first ...
  // ... and only then handed over by the old file.
  old.release(doors, hazards, sightings, !log_taken, own.path().string(), t);
  warnings_.push_back(state_note(
      legacy, "state_adopted",
      "moved the records of this house (" + std::to_string(a.doors.size()) + " door states, " +
          std::to_string(a.hazards.size()) + " hazards, " + std::to_string(a.sightings.size()) + " sightings, " +
          std::to_string(a.objects.size()) + " objects" +
          (log_taken ? std::string() : ", " + std::to_string(a.events.size()) + " log entries") + ") to '" +
          own.path().string() + "', this house's own state file; copied " + std::to_string(a.persons.size()) +
          " enrolled people. Records of other houses stay in this file until those houses are used"));
}

void KnowledgeBase::replay(bool house_records) {
  const fs::path& file = store_->path();
  for (const UnreadableHazardRecord& h : store_->unreadable_hazards())
    warnings_.push_back(replay_note(file, "hazard " + h.id,
                                    "its shape '" + h.shape_text +
                                        "' (written by an older Hestia) is not a shape Hestia knows; it is "
                                        "kept in the table hazard_unreadable"));
  // Enrolled people first: they are not house specific, and a sighting
  // needs its person.
  for (const PersonRecord& p : store_->persons()) {
    try {
      api::enroll_person(engine_, p.id, p.name);
    } catch (const PrologError& e) {
      warnings_.push_back(replay_note(file, "the enrolment of " + p.id, e.what()));
    }
  }
  if (!house_records) return;
  for (const DoorRecord& d : store_->doors()) {
    try {
      api::set_door_state(engine_, d);
    } catch (const PrologError& e) {
      warnings_.push_back(replay_note(file, "the state of door " + d.door, e.what()));
      unsupported_.push_back({"door", d.door, e.what()});
    }
  }
  for (const HazardRecord& h : store_->hazards()) {
    try {
      api::add_observed_hazard(engine_, h);
    } catch (const PrologError& e) {
      warnings_.push_back(replay_note(file, "hazard " + h.id, e.what()));
      unsupported_.push_back({"hazard", h.id, e.what()});
    }
  }
  {
    // One object at a time, so that an object whose room the facts lost is
    // skipped alone; the map as a whole goes in with replace_objects/1.
    std::vector<ObjectRecord> kept;
    for (const ObjectRecord& o : store_->objects()) {
      try {
        api::check_object(engine_, o);
        kept.push_back(o);
      } catch (const PrologError& e) {
        warnings_.push_back(replay_note(file, "object " + o.id, e.what()));
        unsupported_.push_back({"object", o.id, e.what()});
      }
    }
    if (!kept.empty()) api::replace_objects(engine_, kept);
  }
  for (const SightingRecord& s : store_->sightings()) {
    try {
      api::see_person(engine_, s);
    } catch (const PrologError& e) {
      warnings_.push_back(replay_note(file, "the sighting of " + s.person, e.what()));
      unsupported_.push_back({"sighting", s.person, e.what()});
    }
  }
}

bool KnowledgeBase::declared_in_facts(const std::string& id) { return api::declared_person(engine_, id); }

std::int64_t KnowledgeBase::enroll_person(const PersonRecord& person, const std::vector<PersonSample>& samples,
                                          const std::string& source) {
  std::lock_guard lock(write_mutex_);
  StateStore& store = writable_store(/*house_record=*/false);
  const std::int64_t seq = store.enroll_person(person, samples, source);
  api::enroll_person(engine_, person.id, person.name);
  return seq;
}

std::int64_t KnowledgeBase::forget_person(const std::string& id, double time) {
  std::lock_guard lock(write_mutex_);
  StateStore& store = writable_store(/*house_record=*/false);
  const std::int64_t seq = store.forget_person(id, time);
  api::forget_person(engine_, id);
  return seq;
}

PrunedEvents KnowledgeBase::prune_events(const Retention& r, double now) {
  return writable_store(/*house_record=*/false).prune_events(r, now);
}

StateStore& KnowledgeBase::writable_store(bool house_record) {
  if (!store_) throw Error("no state file is open, so the change cannot be made durable; pass --state FILE");
  if (house_record && !other_house_.empty())
    throw StateError(StateError::Code::OtherHouse, store_->path(),
                     "it belongs to the house '" + house_name(other_house_) + "' (" + other_house_ +
                         "), so this house's door states, hazards, sightings and objects are not written to it",
                     "use this house's own state (leave out --state) or give another file with --state");
  return *store_;
}

std::vector<KnowledgeBase::Pruned> KnowledgeBase::prune(bool dry_run, const std::string& source, double time) {
  std::lock_guard lock(write_mutex_);
  if (dry_run) return unsupported_;
  StateStore& store = writable_store();
  std::vector<std::string> gone_objects;
  for (const Pruned& p : unsupported_) {
    if (p.kind == "door")
      store.remove_door(p.id, source, time);
    else if (p.kind == "hazard")
      store.remove_hazard(p.id, source, time);
    else if (p.kind == "sighting")
      store.remove_sighting(p.id, source, time);
    else
      gone_objects.push_back(p.id);
  }
  if (!gone_objects.empty()) {
    // The object map is replaced as a whole: one objects_mapped event.
    std::vector<ObjectRecord> kept = store.objects();
    std::erase_if(kept, [&](const ObjectRecord& o) {
      return std::find(gone_objects.begin(), gone_objects.end(), o.id) != gone_objects.end();
    });
    store.replace_objects(kept, source, time);
  }
  return std::exchange(unsupported_, {});
}

std::int64_t KnowledgeBase::log_event(const std::string& kind, const std::string& subject,
                                      const std::string& detail_json, double time) {
  std::lock_guard lock(write_mutex_);
  return writable_store(/*house_record=*/false).append_event(kind, subject, detail_json, time);
}

std::int64_t KnowledgeBase::set_door_state(const std::string& door, const std::string& state,
                                           const std::string& source, double time) {
  std::lock_guard lock(write_mutex_);
  StateStore& store = writable_store();
  // Validate against the facts first: a rejected change writes nothing.
  api::check_door_state(engine_, door, state);
  const DoorRecord record{door, state, source, time};
  const std::int64_t seq = store.set_door(record);
  api::set_door_state(engine_, record);
  return seq;
}

std::int64_t KnowledgeBase::add_hazard(const HazardRecord& h) {
  std::lock_guard lock(write_mutex_);
  StateStore& store = writable_store();
  api::check_observed_hazard(engine_, h);
  const std::int64_t seq = store.put_hazard(h);
  api::add_observed_hazard(engine_, h);
  return seq;
}

std::int64_t KnowledgeBase::remove_hazard(const std::string& id, const std::string& source, double time) {
  std::lock_guard lock(write_mutex_);
  const std::int64_t seq = writable_store().remove_hazard(id, source, time);
  api::remove_observed_hazard(engine_, id);
  return seq;
}

std::int64_t KnowledgeBase::set_objects(const std::vector<ObjectRecord>& objects, const std::string& source,
                                        double time) {
  std::lock_guard lock(write_mutex_);
  StateStore& store = writable_store();
  for (const auto& o : objects) api::check_object(engine_, o);
  const std::int64_t seq = store.replace_objects(objects, source, time);
  api::replace_objects(engine_, objects);
  return seq;
}

std::int64_t KnowledgeBase::record_sighting(const SightingRecord& s) {
  std::lock_guard lock(write_mutex_);
  StateStore& store = writable_store();
  api::check_sighting(engine_, s);
  const std::int64_t seq = store.record_sighting(s);
  api::see_person(engine_, s);
  return seq;
}

KnowledgeBase::Synced KnowledgeBase::sync(std::int64_t after, std::size_t limit) {
  std::lock_guard lock(write_mutex_);
  Synced out;
  if (!store_) return out;
  out.events = store_->events_after(after, limit);
  // What the events name; each table is then read once for the batch.
  std::set<std::string> doors, hazards, seen, enrolled;
  bool forgotten = false, objects = false, all = false;
  for (const Event& ev : out.events) {
    if (ev.kind == "door") doors.insert(ev.subject);
    else if (ev.kind == "hazard_added" || ev.kind == "hazard_removed") hazards.insert(ev.subject);
    else if (ev.kind == "person_seen") seen.insert(ev.subject);
    else if (ev.kind == "person_enrolled") enrolled.insert(ev.subject);
    else if (ev.kind == "person_forgotten") forgotten = true;
    else if (ev.kind == "objects_mapped") objects = true;
    else if (ev.kind == "state_adopted") all = true;
  }
  const fs::path& file = store_->path();
  auto believe = [&](const std::string& what, auto&& apply) {
    try {
      apply();
      return true;
    } catch (const PrologError& e) {
      out.notes.push_back(replay_note(file, what, e.what()));
      return false;
    }
  };
  auto named = [all](const std::set<std::string>& names, const std::string& name) {
    return all || names.count(name) > 0;
  };

  // People first, as at replay: a sighting needs its person.
  if (all || forgotten || !enrolled.empty()) {
    const std::vector<PersonRecord> persons = store_->persons();
    for (const PersonRecord& p : persons)
      if (named(enrolled, p.id)) believe("the enrolment of " + p.id, [&] { api::enroll_person(engine_, p.id, p.name); });
    if (all || forgotten) {
      // forget_person() leaves no name in the log: whoever the engine knows
      // by an enrolment or a sighting the store no longer has is the one.
      std::set<std::string> stored, stored_seen;
      for (const PersonRecord& p : persons) stored.insert(p.id);
      for (const SightingRecord& s : store_->sightings()) stored_seen.insert(s.person);
      std::set<std::string> gone;
      for (const auto& person : api::people(engine_))
        if (!stored.count(person.first) && !api::declared_person(engine_, person.first)) gone.insert(person.first);
      if (other_house_.empty())
        for (const SightingRecord& s : api::sightings(engine_))
          if (!stored_seen.count(s.person)) gone.insert(s.person);
      for (const std::string& id : gone) {
        api::forget_person(engine_, id);
        for (const PersonRecord& p : persons)  // still enrolled: only the sighting went
          if (p.id == id) believe("the enrolment of " + p.id, [&] { api::enroll_person(engine_, p.id, p.name); });
      }
    }
  }
  if (!other_house_.empty()) return out;  // its house records are not this house's

  if (all || !doors.empty())
    for (const DoorRecord& d : store_->doors())
      if (named(doors, d.door)) believe("the state of door " + d.door, [&] { api::set_door_state(engine_, d); });
  if (all || !hazards.empty()) {
    const std::vector<HazardRecord> stored = store_->hazards();
    std::set<std::string> ids = hazards;
    if (all)
      for (const HazardRecord& h : api::observed_hazards(engine_)) ids.insert(h.id);
    for (const HazardRecord& h : stored)
      if (all) ids.insert(h.id);
    for (const std::string& id : ids) {
      const auto it = std::find_if(stored.begin(), stored.end(), [&](const HazardRecord& h) { return h.id == id; });
      if (it == stored.end())
        api::remove_observed_hazard(engine_, id);
      else
        believe("hazard " + id, [&] { api::add_observed_hazard(engine_, *it); });
    }
  }
  if (all || objects) {
    // As at replay: an object the facts do not support is left out alone.
    std::vector<ObjectRecord> kept;
    for (const ObjectRecord& o : store_->objects())
      if (believe("object " + o.id, [&] { api::check_object(engine_, o); })) kept.push_back(o);
    api::replace_objects(engine_, kept);  // even empty: the map may have been emptied
  }
  if (all || !seen.empty())
    for (const SightingRecord& s : store_->sightings())
      if (named(seen, s.person))
        believe("the sighting of " + s.person, [&] { api::see_person(engine_, s); });
  return out;
}

}  // namespace hestia::kb
