#include "hestia/kb/knowledge_base.hpp"

#include <chrono>

#include "hestia/kb/api.hpp"

namespace hestia::kb {
namespace fs = std::filesystem;

namespace {

Diagnostic replay_note(const fs::path& state, const std::string& what, const std::string& why) {
  Diagnostic d;
  d.file = state.string();
  d.severity = Diagnostic::Severity::Warning;
  d.code = "not_replayed";
  d.message = what + " is kept in the state file but not used: " + why;
  return d;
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
  if (!options.state.empty()) {
    if (options.read_only && !fs::exists(options.state)) return;  // empty state, nothing created
    StateStore::Options so;
    so.read_only = options.read_only;
    store_ = std::make_unique<StateStore>(options.state, so);
    replay();
  }
}

void KnowledgeBase::replay() {
  const fs::path& file = store_->path();
  for (const DoorRecord& d : store_->doors()) {
    try {
      api::set_door_state(engine_, d);
    } catch (const PrologError& e) {
      warnings_.push_back(replay_note(file, "the state of door " + d.door, e.what()));
    }
  }
  for (const HazardRecord& h : store_->hazards()) {
    try {
      api::add_observed_hazard(engine_, h);
    } catch (const PrologError& e) {
      warnings_.push_back(replay_note(file, "hazard " + h.id, e.what()));
    }
  }
  // Enrolled people before sightings: a sighting needs its person.
  for (const PersonRecord& p : store_->persons()) {
    try {
      api::enroll_person(engine_, p.id, p.name);
    } catch (const PrologError& e) {
      warnings_.push_back(replay_note(file, "the enrolment of " + p.id, e.what()));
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
      }
    }
    if (!kept.empty()) api::replace_objects(engine_, kept);
  }
  for (const SightingRecord& s : store_->sightings()) {
    try {
      api::see_person(engine_, s);
    } catch (const PrologError& e) {
      warnings_.push_back(replay_note(file, "the sighting of " + s.person, e.what()));
    }
  }
}

bool KnowledgeBase::declared_in_facts(const std::string& id) { return api::declared_person(engine_, id); }

std::int64_t KnowledgeBase::enroll_person(const PersonRecord& person, const std::vector<PersonSample>& samples,
                                          const std::string& source) {
  std::lock_guard lock(write_mutex_);
  StateStore& store = writable_store();
  const std::int64_t seq = store.enroll_person(person, samples, source);
  api::enroll_person(engine_, person.id, person.name);
  return seq;
}

std::int64_t KnowledgeBase::forget_person(const std::string& id, double time) {
  std::lock_guard lock(write_mutex_);
  StateStore& store = writable_store();
  const std::int64_t seq = store.forget_person(id, time);
  api::forget_person(engine_, id);
  return seq;
}

StateStore& KnowledgeBase::writable_store() {
  if (!store_) throw Error("no state file is open, so the change cannot be made durable; pass --state FILE");
  return *store_;
}

std::int64_t KnowledgeBase::log_event(const std::string& kind, const std::string& subject,
                                      const std::string& detail_json, double time) {
  std::lock_guard lock(write_mutex_);
  return writable_store().append_event(kind, subject, detail_json, time);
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

}  // namespace hestia::kb
