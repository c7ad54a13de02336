// The typed C++ face of the rules: one function per question or change
// that Hestia's C++ code puts to the knowledge base.
//
// Contract
// - Every function calls one exported predicate of the Prolog facade
//   kb/prolog/api.pl (module api), named in its comment; this header and
//   kb/src/api.cpp are the only C++ that spells a goal of the rules, in
//   kb/ and in controller/ (the controller library and the CLI
//   application) alike. Goals a person types (the console, `hestia
//   query`) still go through Engine::query as text. kb/prolog/api.plt
//   (unit api_goal_text) fails on goal text or an Engine goal call
//   anywhere else, but for its short allow-list.
// - Names (nodes, doors, people, hazard ids) are Prolog atoms as the facts
//   write them; they are passed as bindings, never pasted into goal text.
// - Units: metres and radians in the map frame (REP-103), times in seconds
//   since the Unix epoch, route costs in the facts' cost units.
// - Functions that change the engine (set_door_state, add_observed_hazard,
//   ...) change only the engine: KnowledgeBase is what writes the state
//   store first and then calls these.
// - Errors: PrologError with the rules' library(error) term, e.g.
//   existence_error(door, D) (with a "did you mean" in its message) for an
//   unknown name, domain_error(door_state, S) for a bad value; Error when
//   the engine cannot run the goal. A question with no answer returns an
//   empty optional or an empty list, not an error.
// - Thread safety: as Engine (any thread; each thread has its own Prolog
//   engine).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hestia/kb/engine.hpp"
#include "hestia/kb/state_store.hpp"
#include "hestia/kb/value.hpp"

namespace hestia::kb::api {

// --- robot-set state (robot_state.pl lists it) -------------------------------

// Forget all robot-set state (door states, observed hazards, sightings and
// enrolled people, the object map): api:clear_robot_state/0.
void clear_robot_state(Engine& e);
// All robot-set state as one term, for restore_robot_state():
// api:robot_state_snapshot/1.
Value robot_state_snapshot(Engine& e);
// Make the robot-set state that of `snapshot`: api:restore_robot_state/1.
// Throws PrologError type_error(robot_state_snapshot, _) for another term.
void restore_robot_state(Engine& e, const Value& snapshot);

// --- the house facts ---------------------------------------------------------

struct NodePose {
  std::string node;
  double x = 0, y = 0, yaw = 0;  // metres, radians
};
struct Connection {
  std::string from, to, direction;
  Value cost;  // as written: an integer or a float
};
struct Region {
  std::string room;
  std::vector<std::pair<double, double>> polygon;  // point(X, Y), metres
};
struct TaskFact {
  std::string id, person;
  Value activity;  // as written, usually an atom
  std::string room;
  Value schedule;
};

bool is_room(Engine& e, const std::string& node);  // api:room/1
bool is_door(Engine& e, const std::string& node);  // api:door/1
std::vector<std::string> doors(Engine& e);          // api:door/1, in fact order
// The waypoint of `node` (api:waypoint/4), or none.
std::optional<NodePose> waypoint(Engine& e, const std::string& node);
std::vector<NodePose> waypoints(Engine& e);       // api:waypoint/4, in fact order
std::vector<Connection> connections(Engine& e);   // api:connection/4
std::vector<Region> regions(Engine& e);           // api:region/2
std::optional<double> door_width(Engine& e, const std::string& door);  // api:door_width/2, metres
std::optional<std::string> map_file(Engine& e);   // api:map/1, as written
std::optional<TaskFact> task(Engine& e, const std::string& id);       // api:task/5
std::vector<TaskFact> tasks(Engine& e);                               // api:task/5, in fact order
// Throws PrologError existence_error(node, N) unless `node` is declared:
// api:must_be_node/1.
void must_be_node(Engine& e, const std::string& node);
// At most three declared names of `kind` ("door", "node" or "person")
// closest to `name`, closest first (api:suggestions/3); empty for another
// kind or on any error, since a suggestion is never worth failing for.
std::vector<std::string> suggestions(Engine& e, const std::string& kind, const std::string& name);

// --- doors -------------------------------------------------------------------

struct DoorStatus {
  std::string door, state;  // open, closed or unknown
  std::string source;       // who set it; `facts` or `default` if nobody did
  double time = 0;          // when; 0 if nobody set it
};
// The state of `door` (api:door_state/4). Throws PrologError
// existence_error(door, D) for an unknown door.
DoorStatus door_state(Engine& e, const std::string& door);
std::vector<DoorStatus> door_states(Engine& e);  // every door, in standard order
// Throws what set_door_state would, changing nothing: api:check_door_state/2.
void check_door_state(Engine& e, const std::string& door, const std::string& state);
void set_door_state(Engine& e, const DoorRecord& d);  // api:set_door_state/4

// --- hazards -----------------------------------------------------------------

struct HazardZone {
  std::string id, kind, room;
  Value shape;         // the term; shape_from_term() (hazard_shape.hpp) makes it a HazardShape
  std::string origin;  // marked (facts) or observed (robot)
};
std::vector<HazardZone> hazard_zones(Engine& e);     // api:hazard_zone/5
std::vector<HazardZone> marked_hazards(Engine& e);   // api:hazard/4 (origin "marked")
std::vector<HazardRecord> observed_hazards(Engine& e);  // api:observed_hazard/5 (source and time empty)
// The shape term written in `text` (api:shape_term/2). Throws PrologError
// syntax_error or instantiation_error.
Value shape_term(Engine& e, const std::string& text);
// Throws what add_observed_hazard would, changing nothing:
// api:check_observed_hazard/5 (the shape as to_term(), hazard_shape.hpp).
void check_observed_hazard(Engine& e, const HazardRecord& h);
void add_observed_hazard(Engine& e, const HazardRecord& h);  // api:add_observed_hazard/5
// Removes the observed hazard `id`; nothing if there is none:
// api:remove_observed_hazard/1.
void remove_observed_hazard(Engine& e, const std::string& id);
// The status term of hazard `id` observed at `time`, as of `now`, under
// `options` (api:hazard_status/5); none if there is no such hazard.
std::optional<Value> hazard_status(Engine& e, const std::string& id, double time, double now,
                                   const Value& options);
// The room whose region holds (x, y), metres (api:room_at/3); none if none.
std::optional<std::string> room_at(Engine& e, double x, double y);

// --- people ------------------------------------------------------------------

struct PersonLocation {
  std::string room;
  Value how;  // seen(Time) or default
};
std::vector<std::pair<std::string, std::string>> people(Engine& e);  // api:person/2: id, name
std::vector<SightingRecord> sightings(Engine& e);                    // api:person_seen/3
// Throws what see_person would, changing nothing: api:check_sighting/3.
void check_sighting(Engine& e, const SightingRecord& s);
void see_person(Engine& e, const SightingRecord& s);  // api:see_person/3
// Where `person` is thought to be (api:person_location/3); none if
// unknown. Throws PrologError existence_error(person, P).
std::optional<PersonLocation> person_location(Engine& e, const std::string& person);
// Make `id` known with `name` unless the facts declare it: api:enroll_person/2.
void enroll_person(Engine& e, const std::string& id, const std::string& name);
// Forget the sightings of `id` and the person an enrolment made: api:forget_person/1.
void forget_person(Engine& e, const std::string& id);
// True if the facts (not an enrolment) declare `id`: api:declared_person/1.
bool declared_person(Engine& e, const std::string& id);

// --- objects -----------------------------------------------------------------

std::vector<ObjectRecord> objects(Engine& e);  // api:object/4 (source and time empty)
// Throws what replace_objects would for the first bad object, changing
// nothing: api:check_object/4.
void check_object(Engine& e, const ObjectRecord& o);
void replace_objects(Engine& e, const std::vector<ObjectRecord>& objects);  // api:replace_objects/1

// --- state listing -----------------------------------------------------------

// What the engine holds of the robot-set state, as `hestia state` lists it:
// every door's state (door_states(), robot-set or not), the observed
// hazards, sightings and mapped objects replayed or set since (their
// source and time empty: the state store keeps those). A composition of
// the typed questions above, so the listing asks the rules nothing they
// are not asked elsewhere.
struct StateListing {
  std::vector<DoorStatus> doors;            // standard order of the doors
  std::vector<HazardRecord> hazards;        // in the order they were added
  std::vector<SightingRecord> sightings;    // one per person seen
  std::vector<ObjectRecord> objects;        // the object map
};
StateListing state_listing(Engine& e);

// --- routes ------------------------------------------------------------------

// One part of a route's cost that is not distance (route/4's penalties/1).
struct RoutePenalty {
  enum class Kind { UnknownDoor, Hazard };
  Kind kind;
  std::string node;         // the door, or the node the hazard is at
  Value cost;               // a number, as the rules gave it
  std::string hazard;       // Kind::Hazard: its id
  std::string hazard_kind;  // Kind::Hazard: e.g. obstacle
};
struct Route {
  std::vector<std::string> path;        // nodes, From to To
  std::vector<std::string> actions;     // one per step (Table 4.1)
  std::vector<std::string> directions;  // one per step
  Value cost;                           // edge costs plus penalties
  std::vector<RoutePenalty> penalties;  // in path order; [] when none
  // The cost less the penalties: an integer when every part is one.
  Value distance() const;
  // From route(Path, Actions, Directions, Cost, Penalties), the route leg
  // of api:leg_route/4. Throws Error for a term of another shape.
  static Route from_leg(const Value& leg);
};
// The cheapest route (api:route/4, with its penalties) under `options`, a
// Prolog list such as [closed([door_one]), unknown_doors(forbid)]; none if
// there is none. Observed hazards count as the rules say (route/4's
// hazards/1 option). Throws PrologError for an unknown node or a bad option.
std::optional<Route> route(Engine& e, const std::string& from, const std::string& to,
                           const Value& options = Value::list({}));
// Ids of the hazards to avoid that alone stop a route
// (api:route_hazard_blockers/4); none if they are not why there is none.
std::optional<std::vector<std::string>> route_hazard_blockers(Engine& e, const std::string& from,
                                                              const std::string& to,
                                                              const Value& options = Value::list({}));
// The smallest set of doors whose opening would give a route
// (api:route_blockers/4): [] if a route exists, none if From and To are
// not connected even with every door open. `all`: every alternative set,
// in the rules' order, instead of the first.
std::optional<std::vector<std::string>> route_blockers(Engine& e, const std::string& from, const std::string& to,
                                                       const Value& options = Value::list({}));
// At most `max` of them (the rules find them one by one, so a small max
// saves the search for the rest).
std::vector<std::vector<std::string>> all_route_blockers(Engine& e, const std::string& from,
                                                         const std::string& to,
                                                         const Value& options = Value::list({}),
                                                         std::size_t max = SIZE_MAX);
// The nodes with a route from `from`, sorted, `from` included: api:reachable/3.
std::vector<std::string> reachable(Engine& e, const std::string& from, const Value& options = Value::list({}));
// The poses of the route from `from` to `to` (api:route_poses/3), as the
// rules give them; none if there is no route.
std::optional<Value> route_poses(Engine& e, const std::string& from, const std::string& to);

// --- tasks and task scripts --------------------------------------------------

// The house's time zone, an IANA name: its timezone/1 fact, else the
// machine's (api:house_zone/1). Tasks' times and the timelines people read
// are in it; kb/time_zone.hpp turns it into offsets.
std::string house_zone(Engine& e);
std::vector<std::string> due_tasks(Engine& e, double now);  // api:due_tasks/2
// Start and end of the occurrence of `task` not ended at `now`
// (api:task_window/4); none if it has none.
std::optional<std::pair<double, double>> task_window(Engine& e, const std::string& task, double now);
// Why `first` goes before `second` at `now` (api:task_preference/4); none
// if the rules prefer neither.
std::optional<Value> task_preference(Engine& e, double now, const std::string& first, const std::string& second);
struct ScriptRead {
  Value script;  // the script term; meaningful only if no diagnostic is an error
  std::vector<Diagnostic> diagnostics;
};
ScriptRead read_script(Engine& e, const std::string& file);  // api:read_script/3
void install_script_tasks(Engine& e, const Value& task_facts);  // api:install_script_tasks/1
// What to do about a hazard of `kind` under the script's `policies`
// (api:hazard_response/3); none if no policy applies.
std::optional<Value> hazard_response(Engine& e, const std::string& kind, const Value& policies);
// One leg of a plan (api:leg_route/4); none if there is no route.
std::optional<Value> leg_route(Engine& e, const std::string& from, const std::string& to, const Value& policies);
// The poses along a path of nodes (api:path_poses/2); none if it has none.
std::optional<Value> path_poses(Engine& e, const std::vector<std::string>& path);

// --- house tests -------------------------------------------------------------

// The open query of api:house_test_results/4: each solution's "R" is a
// diagnostic/6 term, then one result/7 per test run, as it runs. `limits`
// is limits(Seconds, Inferences); `only` a list of "Unit" or
// "Unit:Test" strings ([]: every test).
Query house_test_results(Engine& e, const std::string& file, const Value& limits, const Value& only);

// --- names and predicates the CLI application shows (controller/app) -------

std::vector<std::string> rooms(Engine& e);  // api:room/1, in fact order
std::vector<std::string> nodes(Engine& e);  // api:node/1, in standard order
// "unknown predicate rout/3; did you mean route/3?" for `pi`, a term
// Name/Arity (possibly module-qualified) or a goal, as the house tests word
// it: api:unknown_predicate_text/2. Throws PrologError if the rules cannot
// word it.
std::string unknown_predicate_text(Engine& e, const Value& pi);
struct PredicateName {
  std::string name;
  int arity = 0;
};
// The predicates a typed goal can call by name, in no set order (the
// console completes them): api:visible_predicate/1.
std::vector<PredicateName> visible_predicates(Engine& e);

}  // namespace hestia::kb::api
