// The one C++ file that spells goals of the rules: each is a call of an
// export of kb/prolog/api.pl, qualified `api:` so that it runs the facade's
// predicate whatever module user happens to import.
#include "hestia/kb/api.hpp"

namespace hestia::kb::api {

namespace {

Value atom(const std::string& s) { return Value::atom(s); }

Bindings hazard_bindings(const HazardRecord& h) {
  return {{"Shape", to_term(h.shape)}, {"Id", atom(h.id)}, {"K", atom(h.kind)},
          {"R", atom(h.room)}, {"C", Value::real(h.confidence)}};
}

Value object_term(const ObjectRecord& o) {
  return Value::compound(
      "object", {atom(o.id), atom(o.label), atom(o.room),
                 Value::compound("aabb", {Value::real(o.min_x), Value::real(o.min_y), Value::real(o.min_z),
                                          Value::real(o.max_x), Value::real(o.max_y), Value::real(o.max_z)})});
}

DoorStatus door_status(const Solution& s) {
  return {s["D"].as_atom(), s["S"].as_atom(), s["Src"].text(), s["T"].as_double()};
}

HazardZone zone(const Solution& s, std::string origin) {
  return {s["Id"].text(), s["K"].text(), s["R"].text(), s["Shape"], std::move(origin)};
}

std::optional<Value> first_of(Engine& e, std::string_view goal, const Bindings& b, std::string_view var) {
  if (auto s = e.first(goal, b)) return (*s)[var];
  return std::nullopt;
}

}  // namespace

// --- robot-set state ---------------------------------------------------------

void clear_robot_state(Engine& e) { e.holds("api:clear_robot_state"); }

Value robot_state_snapshot(Engine& e) { return e.first("api:robot_state_snapshot(S)")->get<Value>("S"); }

void restore_robot_state(Engine& e, const Value& snapshot) {
  e.holds("api:restore_robot_state(S)", {{"S", snapshot}});
}

// --- the house facts ---------------------------------------------------------

bool is_room(Engine& e, const std::string& node) { return e.holds("api:room(N)", {{"N", atom(node)}}); }
bool is_door(Engine& e, const std::string& node) { return e.holds("api:door(N)", {{"N", atom(node)}}); }

std::vector<std::string> doors(Engine& e) {
  std::vector<std::string> out;
  for (const auto& s : e.query("api:door(D)")) out.push_back(s["D"].as_atom());
  return out;
}

std::optional<NodePose> waypoint(Engine& e, const std::string& node) {
  if (auto s = e.first("api:waypoint(N, X, Y, Yaw)", {{"N", atom(node)}}))
    return NodePose{node, (*s)["X"].as_double(), (*s)["Y"].as_double(), (*s)["Yaw"].as_double()};
  return std::nullopt;
}

std::vector<NodePose> waypoints(Engine& e) {
  std::vector<NodePose> out;
  for (const auto& s : e.query("api:waypoint(N, X, Y, Yaw)"))
    out.push_back({s["N"].as_atom(), s["X"].as_double(), s["Y"].as_double(), s["Yaw"].as_double()});
  return out;
}

std::vector<Connection> connections(Engine& e) {
  std::vector<Connection> out;
  for (const auto& s : e.query("api:connection(A, B, D, C)"))
    out.push_back({s["A"].as_atom(), s["B"].as_atom(), s["D"].text(), s["C"]});
  return out;
}

std::vector<Region> regions(Engine& e) {
  std::vector<Region> out;
  for (const auto& s : e.query("api:region(R, Ps)")) {
    Region r{s["R"].as_atom(), {}};
    for (const Value& p : s["Ps"].as_list()) r.polygon.emplace_back(p.args().at(0).as_double(), p.args().at(1).as_double());
    out.push_back(std::move(r));
  }
  return out;
}

std::optional<double> door_width(Engine& e, const std::string& door) {
  if (auto w = first_of(e, "api:door_width(D, W)", {{"D", atom(door)}}, "W")) return w->as_double();
  return std::nullopt;
}

std::optional<std::string> map_file(Engine& e) {
  if (auto f = first_of(e, "api:map(F)", {}, "F")) return f->text();
  return std::nullopt;
}

std::optional<TaskFact> task(Engine& e, const std::string& id) {
  if (auto s = e.first("api:task(T, P, A, R, S)", {{"T", atom(id)}}))
    return TaskFact{id, (*s)["P"].text(), (*s)["A"], (*s)["R"].text(), (*s)["S"]};
  return std::nullopt;
}

std::vector<TaskFact> tasks(Engine& e) {
  std::vector<TaskFact> out;
  for (const Solution& s : e.query("api:task(T, P, A, R, S)"))
    out.push_back(TaskFact{s["T"].text(), s["P"].text(), s["A"], s["R"].text(), s["S"]});
  return out;
}

void must_be_node(Engine& e, const std::string& node) { e.holds("api:must_be_node(N)", {{"N", atom(node)}}); }

std::vector<std::string> suggestions(Engine& e, const std::string& kind, const std::string& name) {
  try {
    if (auto c = first_of(e, "api:suggestions(K, N, C)", {{"K", atom(kind)}, {"N", atom(name)}}, "C"))
      return c->as_atoms();
  } catch (const Error&) {
    // An unknown kind or a name the rules cannot compare: no suggestion.
  }
  return {};
}

// --- doors -------------------------------------------------------------------

DoorStatus door_state(Engine& e, const std::string& door) {
  auto s = e.first("api:door_state(D, S, Src, T)", {{"D", atom(door)}});
  if (!s) throw Error("door_state/4 gave no state for door " + door);  // it is det for a known door
  return door_status(*s);
}

std::vector<DoorStatus> door_states(Engine& e) {
  std::vector<DoorStatus> out;
  for (const auto& s : e.query("api:door_state(D, S, Src, T)")) out.push_back(door_status(s));
  return out;
}

void check_door_state(Engine& e, const std::string& door, const std::string& state) {
  e.holds("api:check_door_state(D, S)", {{"D", atom(door)}, {"S", atom(state)}});
}

void set_door_state(Engine& e, const DoorRecord& d) {
  e.holds("api:set_door_state(D, S, Src, T)",
          {{"D", atom(d.door)}, {"S", atom(d.state)}, {"Src", atom(d.source)}, {"T", Value::real(d.time)}});
}

// --- hazards -----------------------------------------------------------------

std::vector<HazardZone> hazard_zones(Engine& e) {
  std::vector<HazardZone> out;
  for (const auto& s : e.query("api:hazard_zone(Id, K, R, Shape, O)")) out.push_back(zone(s, s["O"].text()));
  return out;
}

std::vector<HazardZone> marked_hazards(Engine& e) {
  std::vector<HazardZone> out;
  for (const auto& s : e.query("api:hazard(Id, K, R, Shape)")) out.push_back(zone(s, "marked"));
  return out;
}

std::vector<HazardRecord> observed_hazards(Engine& e) {
  std::vector<HazardRecord> out;
  for (const auto& s : e.query("api:observed_hazard(Id, K, R, Shape, C)")) {
    HazardRecord h;
    h.id = s["Id"].text();
    h.kind = s["K"].text();
    h.room = s["R"].text();
    h.shape = shape_from_term(s["Shape"]);  // the rules accepted it (hazard_shape/1)
    h.confidence = s["C"].as_double();
    out.push_back(std::move(h));
  }
  return out;
}

Value shape_term(Engine& e, const std::string& text) {
  return e.first("api:shape_term(T, S)", {{"T", Value::string(text)}})->get<Value>("S");
}

void check_observed_hazard(Engine& e, const HazardRecord& h) {
  e.holds("api:check_observed_hazard(Id, K, R, Shape, C)", hazard_bindings(h));
}

void add_observed_hazard(Engine& e, const HazardRecord& h) {
  e.holds("api:add_observed_hazard(Id, K, R, Shape, C)", hazard_bindings(h));
}

void remove_observed_hazard(Engine& e, const std::string& id) {
  e.holds("ignore(api:remove_observed_hazard(Id))", {{"Id", atom(id)}});
}

std::optional<Value> hazard_status(Engine& e, const std::string& id, double time, double now,
                                   const Value& options) {
  return first_of(e, "catch(api:hazard_status(Id, T, Now, O, S), error(existence_error(hazard, _), _), fail)",
                  {{"Id", atom(id)}, {"T", Value::real(time)}, {"Now", Value::real(now)}, {"O", options}}, "S");
}

std::optional<std::string> room_at(Engine& e, double x, double y) {
  if (auto r = first_of(e, "api:room_at(X, Y, R)", {{"X", Value::real(x)}, {"Y", Value::real(y)}}, "R"))
    return r->text();
  return std::nullopt;
}

// --- people ------------------------------------------------------------------

std::vector<std::pair<std::string, std::string>> people(Engine& e) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& s : e.query("api:person(P, N)")) out.emplace_back(s["P"].text(), s["N"].text());
  return out;
}

std::vector<SightingRecord> sightings(Engine& e) {
  std::vector<SightingRecord> out;
  for (const auto& s : e.query("api:person_seen(P, R, T)"))
    out.push_back({s["P"].text(), s["R"].text(), s["T"].as_double(), {}});
  return out;
}

void check_sighting(Engine& e, const SightingRecord& s) {
  e.holds("api:check_sighting(P, R, T)", {{"P", atom(s.person)}, {"R", atom(s.room)}, {"T", Value::real(s.time)}});
}

void see_person(Engine& e, const SightingRecord& s) {
  e.holds("api:see_person(P, R, T)", {{"P", atom(s.person)}, {"R", atom(s.room)}, {"T", Value::real(s.time)}});
}

std::optional<PersonLocation> person_location(Engine& e, const std::string& person) {
  if (auto l = e.first("api:person_location(P, R, H)", {{"P", atom(person)}}))
    return PersonLocation{(*l)["R"].text(), (*l)["H"]};
  return std::nullopt;
}

void enroll_person(Engine& e, const std::string& id, const std::string& name) {
  e.holds("api:enroll_person(P, N)", {{"P", atom(id)}, {"N", Value::string(name)}});
}

void forget_person(Engine& e, const std::string& id) { e.holds("api:forget_person(P)", {{"P", atom(id)}}); }

bool declared_person(Engine& e, const std::string& id) {
  return e.holds("api:declared_person(P)", {{"P", atom(id)}});
}

// --- objects -----------------------------------------------------------------

std::vector<ObjectRecord> objects(Engine& e) {
  std::vector<ObjectRecord> out;
  for (const auto& s : e.query("api:object(Id, L, R, aabb(X0, Y0, Z0, X1, Y1, Z1))")) {
    ObjectRecord o;
    o.id = s["Id"].text();
    o.label = s["L"].text();
    o.room = s["R"].text();
    o.min_x = s["X0"].as_double();
    o.min_y = s["Y0"].as_double();
    o.min_z = s["Z0"].as_double();
    o.max_x = s["X1"].as_double();
    o.max_y = s["Y1"].as_double();
    o.max_z = s["Z1"].as_double();
    out.push_back(std::move(o));
  }
  return out;
}

void check_object(Engine& e, const ObjectRecord& o) {
  e.holds("O = object(I, L, R, B), api:check_object(I, L, R, B)", {{"O", object_term(o)}});
}

void replace_objects(Engine& e, const std::vector<ObjectRecord>& objects) {
  std::vector<Value> terms;
  terms.reserve(objects.size());
  for (const auto& o : objects) terms.push_back(object_term(o));
  e.holds("api:replace_objects(Os)", {{"Os", Value::list(std::move(terms))}});
}

// --- state listing -----------------------------------------------------------

StateListing state_listing(Engine& e) { return {door_states(e), observed_hazards(e), sightings(e), objects(e)}; }

// --- routes ------------------------------------------------------------------

namespace {

RoutePenalty penalty_of(const Value& t) {
  if (t.kind() == Value::Kind::Compound) {
    const auto& a = t.args();
    if (t.functor() == "unknown_door" && a.size() == 2 && a[1].is_number())
      return {RoutePenalty::Kind::UnknownDoor, a[0].text(), a[1], "", ""};
    if (t.functor() == "hazard" && a.size() == 4 && a[3].is_number())
      return {RoutePenalty::Kind::Hazard, a[2].text(), a[3], a[0].text(), a[1].text()};
  }
  throw Error("route/4 gave a penalty of an unknown shape: " + t.to_prolog());
}

Route route_of(const Value& path, const Value& actions, const Value& directions, const Value& cost,
               const Value& penalties) {
  Route r{path.as_atoms(), actions.as_atoms(), directions.as_atoms(), cost, {}};
  for (const Value& p : penalties.as_list()) r.penalties.push_back(penalty_of(p));
  return r;
}

}  // namespace

Value Route::distance() const {
  bool integral = cost.kind() == Value::Kind::Integer;
  double d = cost.as_double();
  std::int64_t i = integral ? cost.as_int() : 0;
  for (const auto& p : penalties) {
    integral = integral && p.cost.kind() == Value::Kind::Integer;
    d -= p.cost.as_double();
    if (integral) i -= p.cost.as_int();
  }
  return integral ? Value::integer(i) : Value::real(d);
}

Route Route::from_leg(const Value& leg) {
  if (leg.kind() != Value::Kind::Compound || leg.functor() != "route" || leg.args().size() != 5)
    throw Error("not a route leg of leg_route/4: " + leg.to_prolog());
  const auto& a = leg.args();
  return route_of(a[0], a[1], a[2], a[3], a[4]);
}

std::optional<Route> route(Engine& e, const std::string& from, const std::string& to, const Value& options) {
  auto s = e.first("api:route(F, T, route(P, A, D, C), [penalties(Ps)|O])",
                   {{"F", atom(from)}, {"T", atom(to)}, {"O", options}});
  if (!s) return std::nullopt;
  return route_of((*s)["P"], (*s)["A"], (*s)["D"], (*s)["C"], (*s)["Ps"]);
}

std::optional<std::vector<std::string>> route_hazard_blockers(Engine& e, const std::string& from,
                                                              const std::string& to, const Value& options) {
  if (auto h = first_of(e, "api:route_hazard_blockers(F, T, Hs, O)",
                        {{"F", atom(from)}, {"T", atom(to)}, {"O", options}}, "Hs"))
    return h->as_atoms();
  return std::nullopt;
}

std::optional<std::vector<std::string>> route_blockers(Engine& e, const std::string& from, const std::string& to,
                                                       const Value& options) {
  if (auto b = first_of(e, "api:route_blockers(F, T, B, O)", {{"F", atom(from)}, {"T", atom(to)}, {"O", options}},
                        "B"))
    return b->as_atoms();
  return std::nullopt;
}

std::vector<std::vector<std::string>> all_route_blockers(Engine& e, const std::string& from, const std::string& to,
                                                         const Value& options, std::size_t max) {
  std::vector<std::vector<std::string>> out;
  if (max == 0) return out;
  for (const auto& s : e.query("api:route_blockers(F, T, B, O)", {{"F", atom(from)}, {"T", atom(to)}, {"O", options}})) {
    out.push_back(s["B"].as_atoms());
    if (out.size() >= max) break;
  }
  return out;
}

std::vector<std::string> reachable(Engine& e, const std::string& from, const Value& options) {
  return e.first("api:reachable(F, Ns, O)", {{"F", atom(from)}, {"O", options}})->get<std::vector<std::string>>("Ns");
}

std::optional<Value> route_poses(Engine& e, const std::string& from, const std::string& to) {
  return first_of(e, "api:route_poses(F, T, Poses)", {{"F", atom(from)}, {"T", atom(to)}}, "Poses");
}

// --- tasks and task scripts --------------------------------------------------

std::string house_zone(Engine& e) {
  if (auto z = first_of(e, "api:house_zone(Z)", {}, "Z")) return z->text();
  throw Error("api:house_zone/1 gave no zone");  // it is det
}

std::vector<std::string> due_tasks(Engine& e, double now) {
  if (auto ts = first_of(e, "api:due_tasks(Now, Ts)", {{"Now", Value::real(now)}}, "Ts")) return ts->as_atoms();
  return {};
}

std::optional<std::pair<double, double>> task_window(Engine& e, const std::string& task, double now) {
  auto s = e.first("api:task_window(T, Now, S, E)", {{"T", atom(task)}, {"Now", Value::real(now)}});
  if (!s) return std::nullopt;
  return std::pair{(*s)["S"].as_double(), (*s)["E"].as_double()};
}

std::optional<Value> task_preference(Engine& e, double now, const std::string& first, const std::string& second) {
  return first_of(e, "api:task_preference(Now, A, B, Why)",
                  {{"Now", Value::real(now)}, {"A", atom(first)}, {"B", atom(second)}}, "Why");
}

ScriptRead read_script(Engine& e, const std::string& file) {
  auto s = e.first("api:read_script(F, S, D)", {{"F", atom(file)}});
  if (!s) throw Error("read_script/3 failed for " + file);  // it is det
  ScriptRead out{(*s)["S"], {}};
  for (const Value& d : (*s)["D"].as_list()) out.diagnostics.push_back(Diagnostic::from_term(d));
  return out;
}

void install_script_tasks(Engine& e, const Value& task_facts) {
  e.holds("api:install_script_tasks(Fs)", {{"Fs", task_facts}});
}

std::optional<Value> hazard_response(Engine& e, const std::string& kind, const Value& policies) {
  return first_of(e, "api:hazard_response(K, Ps, R)", {{"K", atom(kind)}, {"Ps", policies}}, "R");
}

std::optional<Value> leg_route(Engine& e, const std::string& from, const std::string& to, const Value& policies) {
  return first_of(e, "api:leg_route(F, T, Ps, L)", {{"F", atom(from)}, {"T", atom(to)}, {"Ps", policies}}, "L");
}

std::optional<Value> path_poses(Engine& e, const std::vector<std::string>& path) {
  std::vector<Value> nodes;
  nodes.reserve(path.size());
  for (const auto& n : path) nodes.push_back(atom(n));
  return first_of(e, "api:path_poses(P, Poses)", {{"P", Value::list(std::move(nodes))}}, "Poses");
}

// --- house tests -------------------------------------------------------------

Query house_test_results(Engine& e, const std::string& file, const Value& limits, const Value& only) {
  return e.query("api:house_test_results(F, L, O, R)", {{"F", atom(file)}, {"L", limits}, {"O", only}});
}

// --- names and predicates the CLI application shows (controller/app) -------

namespace {
std::vector<std::string> atoms_of(Engine& e, std::string_view goal) {
  std::vector<std::string> out;
  for (const auto& s : e.query(goal)) out.push_back(s["X"].as_atom());
  return out;
}
}  // namespace

std::vector<std::string> rooms(Engine& e) { return atoms_of(e, "api:room(X)"); }
std::vector<std::string> nodes(Engine& e) { return atoms_of(e, "api:node(X)"); }

std::string unknown_predicate_text(Engine& e, const Value& pi) {
  auto t = first_of(e, "api:unknown_predicate_text(PI, T)", {{"PI", pi}}, "T");
  if (!t) throw Error("unknown_predicate_text/2 gave no text for " + pi.to_prolog());  // it is det
  return t->text();
}

std::vector<PredicateName> visible_predicates(Engine& e) {
  std::vector<PredicateName> out;
  for (const auto& s : e.query("api:visible_predicate(N/A)"))
    out.push_back({s["N"].as_atom(), static_cast<int>(s["A"].as_int())});
  return out;
}

}  // namespace hestia::kb::api
