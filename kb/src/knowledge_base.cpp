#include "hestia/kb/knowledge_base.hpp"

#include <algorithm>
#include <chrono>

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
  warnings_ = engine_.load_facts(Engine::expand_facts_paths(paths));
  // Robot-set state from a previous run must not leak into this one.
  engine_.holds("retractall(doors:state(_, _)), retractall(doors:state_since(_, _, _)), "
                "retractall(hazards:observed_hazard(_, _, _, _, _)), "
                "retractall(people:person_seen(_, _, _))");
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
      engine_.holds("set_door_state(D, S, Src, T)",
                    {{"D", Value::atom(d.door)}, {"S", Value::atom(d.state)},
                     {"Src", Value::atom(d.source)}, {"T", Value::real(d.time)}});
    } catch (const PrologError& e) {
      warnings_.push_back(replay_note(file, "the state of door " + d.door, e.what()));
    }
  }
  for (const HazardRecord& h : store_->hazards()) {
    try {
      engine_.holds("term_string(Shape, ShapeText), add_observed_hazard(Id, K, R, Shape, C)",
                    {{"ShapeText", Value::string(h.shape)}, {"Id", Value::atom(h.id)},
                     {"K", Value::atom(h.kind)}, {"R", Value::atom(h.room)},
                     {"C", Value::real(h.confidence)}});
    } catch (const PrologError& e) {
      warnings_.push_back(replay_note(file, "hazard " + h.id, e.what()));
    }
  }
  // Enrolled people before sightings: a sighting needs its person.
  for (const PersonRecord& p : store_->persons()) {
    try {
      assert_enrolled(p);
    } catch (const PrologError& e) {
      warnings_.push_back(replay_note(file, "the enrolment of " + p.id, e.what()));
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
  StateStore& store = writable_store();
  const std::int64_t seq = store.enroll_person(person, samples, source);
  assert_enrolled(person);
  return seq;
}

std::int64_t KnowledgeBase::forget_person(const std::string& id, double time) {
  std::lock_guard lock(write_mutex_);
  StateStore& store = writable_store();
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
  const Bindings b{{"ShapeText", Value::string(h.shape)}, {"Id", Value::atom(h.id)},
                   {"K", Value::atom(h.kind)}, {"R", Value::atom(h.room)},
                   {"C", Value::real(h.confidence)}};
  engine_.holds("term_string(Shape, ShapeText), check_observed_hazard(Id, K, R, Shape, C)", b);
  const std::int64_t seq = store.put_hazard(h);
  engine_.holds("term_string(Shape, ShapeText), add_observed_hazard(Id, K, R, Shape, C)", b);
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
