#include "hestia/kb/knowledge_base.hpp"

#include <algorithm>
#include <chrono>
#include <optional>
#include <utility>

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
  warnings_ = engine_.load_facts(Engine::expand_facts_paths(paths));
  // Robot-set state from a previous run must not leak into this one.
  engine_.holds("retractall(doors:state(_, _)), retractall(doors:state_since(_, _, _)), "
                "retractall(hazards:observed_hazard(_, _, _, _, _)), "
                "retractall(people:person_seen(_, _, _))");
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
  auto supported = [&](const char* goal, const Bindings& b) {
    try {
      engine_.holds(goal, b);
      return true;
    } catch (const PrologError&) {
      return false;
    }
  };
  std::vector<std::string> doors, hazards, sightings;
  for (const DoorRecord& d : old.doors())
    if (supported("check_door_state(D, S)", {{"D", Value::atom(d.door)}, {"S", Value::atom(d.state)}})) {
      a.doors.push_back(d);
      doors.push_back(d.door);
    }
  for (const HazardRecord& h : old.hazards())
    if (supported("check_observed_hazard(Id, K, R, Shape, C)",
                  {{"Shape", to_term(h.shape)}, {"Id", Value::atom(h.id)}, {"K", Value::atom(h.kind)},
                   {"R", Value::atom(h.room)}, {"C", Value::real(h.confidence)}})) {
      a.hazards.push_back(h);
      hazards.push_back(h.id);
    }
  for (const SightingRecord& s : old.sightings())
    if (supported("check_sighting(P, R, T)",
                  {{"P", Value::atom(s.person)}, {"R", Value::atom(s.room)}, {"T", Value::real(s.time)}}) ||
        // A sighting of an enrolled person the facts do not declare: the
        // person is asserted at replay, so only the room decides.
        supported("check_sighting(_, R, _)", {{"R", Value::atom(s.room)}})) {
      a.sightings.push_back(s);
      sightings.push_back(s.person);
    }
  for (const ObjectRecord& o : old.objects())
    if (supported("O = object(I, L, R, B), check_object(I, L, R, B)", {{"O", object_term(o)}}))
      a.objects.push_back(o);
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
      assert_enrolled(p);
    } catch (const PrologError& e) {
      warnings_.push_back(replay_note(file, "the enrolment of " + p.id, e.what()));
    }
  }
  if (!house_records) return;
  for (const DoorRecord& d : store_->doors()) {
    try {
      engine_.holds("set_door_state(D, S, Src, T)",
                    {{"D", Value::atom(d.door)}, {"S", Value::atom(d.state)},
                     {"Src", Value::atom(d.source)}, {"T", Value::real(d.time)}});
    } catch (const PrologError& e) {
      warnings_.push_back(replay_note(file, "the state of door " + d.door, e.what()));
      unsupported_.push_back({"door", d.door, e.what()});
    }
  }
  for (const HazardRecord& h : store_->hazards()) {
    try {
      engine_.holds("add_observed_hazard(Id, K, R, Shape, C)",
                    {{"Shape", to_term(h.shape)}, {"Id", Value::atom(h.id)},
                     {"K", Value::atom(h.kind)}, {"R", Value::atom(h.room)},
                     {"C", Value::real(h.confidence)}});
    } catch (const PrologError& e) {
      warnings_.push_back(replay_note(file, "hazard " + h.id, e.what()));
      unsupported_.push_back({"hazard", h.id, e.what()});
    }
  }
  {
    // One object at a time, so that an object whose room the facts lost is
    // skipped alone; the map as a whole goes in with replace_objects/1.
    std::vector<Value> kept;
    for (const ObjectRecord& o : store_->objects()) {
      const Value term = object_term(o);
      try {
        engine_.holds("O = object(I, L, R, B), check_object(I, L, R, B)", {{"O", term}});
        kept.push_back(term);
      } catch (const PrologError& e) {
        warnings_.push_back(replay_note(file, "object " + o.id, e.what()));
        unsupported_.push_back({"object", o.id, e.what()});
      }
    }
    if (!kept.empty()) engine_.holds("replace_objects(Os)", {{"Os", Value::list(std::move(kept))}});
  }
  for (const SightingRecord& s : store_->sightings()) {
    try {
      engine_.holds("see_person(P, R, T)", {{"P", Value::atom(s.person)},
                                            {"R", Value::atom(s.room)},
                                            {"T", Value::real(s.time)}});
    } catch (const PrologError& e) {
      warnings_.push_back(replay_note(file, "the sighting of " + s.person, e.what()));
      unsupported_.push_back({"sighting", s.person, e.what()});
    }
  }
}

void KnowledgeBase::assert_enrolled(const PersonRecord& p) {
  const Bindings b{{"P", Value::atom(p.id)}, {"N", Value::string(p.name)}};
  const bool ours = std::find(enrolled_facts_.begin(), enrolled_facts_.end(), p.id) != enrolled_facts_.end();
  if (ours) {
    engine_.holds("retractall(house:person(P, _)), assertz(house:person(P, N))", b);
  } else if (!engine_.first("house:person(P, _)", {{"P", Value::atom(p.id)}})) {
    engine_.holds("assertz(house:person(P, N))", b);
    enrolled_facts_.push_back(p.id);
  }
}

bool KnowledgeBase::declared_in_facts(const std::string& id) {
  if (std::find(enrolled_facts_.begin(), enrolled_facts_.end(), id) != enrolled_facts_.end()) return false;
  return engine_.first("house:person(P, _)", {{"P", Value::atom(id)}}).has_value();
}

std::int64_t KnowledgeBase::enroll_person(const PersonRecord& person, const std::vector<PersonSample>& samples,
                                          const std::string& source) {
  std::lock_guard lock(write_mutex_);
  StateStore& store = writable_store(/*house_record=*/false);
  const std::int64_t seq = store.enroll_person(person, samples, source);
  assert_enrolled(person);
  return seq;
}

std::int64_t KnowledgeBase::forget_person(const std::string& id, double time) {
  std::lock_guard lock(write_mutex_);
  StateStore& store = writable_store(/*house_record=*/false);
  const std::int64_t seq = store.forget_person(id, time);
  const Bindings b{{"P", Value::atom(id)}};
  engine_.holds("retractall(people:person_seen(P, _, _))", b);
  auto it = std::find(enrolled_facts_.begin(), enrolled_facts_.end(), id);
  if (it != enrolled_facts_.end()) {
    engine_.holds("retractall(house:person(P, _))", b);
    enrolled_facts_.erase(it);
  }
  return seq;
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
  engine_.holds("check_door_state(D, S)",
                {{"D", Value::atom(door)}, {"S", Value::atom(state)}});
  const std::int64_t seq = store.set_door({door, state, source, time});
  engine_.holds("set_door_state(D, S, Src, T)", {{"D", Value::atom(door)}, {"S", Value::atom(state)},
                                                 {"Src", Value::atom(source)}, {"T", Value::real(time)}});
  return seq;
}

std::int64_t KnowledgeBase::add_hazard(const HazardRecord& h) {
  std::lock_guard lock(write_mutex_);
  StateStore& store = writable_store();
  const Bindings b{{"Shape", to_term(h.shape)}, {"Id", Value::atom(h.id)},
                   {"K", Value::atom(h.kind)}, {"R", Value::atom(h.room)},
                   {"C", Value::real(h.confidence)}};
  engine_.holds("check_observed_hazard(Id, K, R, Shape, C)", b);
  const std::int64_t seq = store.put_hazard(h);
  engine_.holds("add_observed_hazard(Id, K, R, Shape, C)", b);
  return seq;
}

std::int64_t KnowledgeBase::remove_hazard(const std::string& id, const std::string& source, double time) {
  std::lock_guard lock(write_mutex_);
  const std::int64_t seq = writable_store().remove_hazard(id, source, time);
  engine_.holds("ignore(remove_observed_hazard(Id))", {{"Id", Value::atom(id)}});
  return seq;
}

Value KnowledgeBase::object_term(const ObjectRecord& o) {
  return Value::compound(
      "object", {Value::atom(o.id), Value::atom(o.label), Value::atom(o.room),
                 Value::compound("aabb", {Value::real(o.min_x), Value::real(o.min_y), Value::real(o.min_z),
                                          Value::real(o.max_x), Value::real(o.max_y), Value::real(o.max_z)})});
}

std::int64_t KnowledgeBase::set_objects(const std::vector<ObjectRecord>& objects, const std::string& source,
                                        double time) {
  std::lock_guard lock(write_mutex_);
  StateStore& store = writable_store();
  std::vector<Value> terms;
  for (const auto& o : objects) terms.push_back(object_term(o));
  const Value list = Value::list(std::move(terms));
  engine_.holds("forall(member(object(I, L, R, B), Os), check_object(I, L, R, B))", {{"Os", list}});
  const std::int64_t seq = store.replace_objects(objects, source, time);
  engine_.holds("replace_objects(Os)", {{"Os", list}});
  return seq;
}

std::int64_t KnowledgeBase::record_sighting(const SightingRecord& s) {
  std::lock_guard lock(write_mutex_);
  StateStore& store = writable_store();
  const Bindings b{{"P", Value::atom(s.person)}, {"R", Value::atom(s.room)}, {"T", Value::real(s.time)}};
  engine_.holds("check_sighting(P, R, T)", b);
  const std::int64_t seq = store.record_sighting(s);
  engine_.holds("see_person(P, R, T)", b);
  return seq;
}

}  // namespace hestia::kb
