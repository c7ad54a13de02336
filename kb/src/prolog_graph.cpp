// Foreign predicates of module hestia_graph: the C++ side of routing.pl.
//
// routing.pl owns the policy (options, validation, when to reload); this
// file owns the data: the current RouteGraph and door table, swapped
// under a mutex and shared by every Prolog thread through shared_ptr
// snapshots, so a search never holds a lock.
#include <SWI-Prolog.h>

#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "foreign.hpp"
#include "hestia/kb/route_graph.hpp"

namespace hestia::kb {
namespace {

// A RouteGraph whose labels are Prolog atoms. The atoms are registered so
// that atom garbage collection cannot free them while the graph lives.
struct AtomGraph {
  std::unique_ptr<RouteGraph> graph;
  std::unordered_map<atom_t, std::uint32_t> index;
  std::vector<atom_t> held;

  AtomGraph() = default;
  AtomGraph(const AtomGraph&) = delete;
  AtomGraph& operator=(const AtomGraph&) = delete;
  ~AtomGraph() {
    for (atom_t a : held) PL_unregister_atom(a);
  }
  void hold(atom_t a) {
    PL_register_atom(a);
    held.push_back(a);
  }
};

struct State {
  std::mutex mu;
  std::shared_ptr<const AtomGraph> graph;
  std::shared_ptr<const std::vector<DoorState>> doors;
  bool have_topology = false;
  bool have_doors = false;
  std::int64_t topology_gen = 0;
  std::int64_t door_gen = 0;
};

State& state() {
  static State s;
  return s;
}

struct Snapshot {
  std::shared_ptr<const AtomGraph> graph;
  std::shared_ptr<const std::vector<DoorState>> doors;
};

Snapshot snapshot() {
  State& s = state();
  std::lock_guard lock(s.mu);
  return {s.graph, s.doors};
}

// Reads argument n of t as an atom, through the caller's scratch term
// reference: a fresh PL_new_term_ref() per call would pile up six refs per
// edge until the foreign call returns.
bool get_atom_arg(term_t t, int n, term_t scratch, atom_t* a) {
  return PL_get_arg(n, t, scratch) && PL_get_atom(scratch, a);
}

std::optional<NodeType> node_type_of(atom_t a) {
  static const atom_t room = PL_new_atom("room"), door = PL_new_atom("door"),
                      interior = PL_new_atom("interior"), cross = PL_new_atom("cross");
  if (a == room) return NodeType::Room;
  if (a == door) return NodeType::Door;
  if (a == interior) return NodeType::Interior;
  if (a == cross) return NodeType::Cross;
  return std::nullopt;
}

// '$generations'(-TopologyGen, -DoorGen): `none` until first loaded.
foreign_t pl_generations(term_t tg, term_t dg) {
  State& s = state();
  std::int64_t t = 0, d = 0;
  bool ht = false, hd = false;
  {
    std::lock_guard lock(s.mu);
    t = s.topology_gen;
    d = s.door_gen;
    ht = s.have_topology;
    hd = s.have_doors;
  }
  return (ht ? PL_unify_int64(tg, t) : PL_unify_atom_chars(tg, "none")) &&
         (hd ? PL_unify_int64(dg, d) : PL_unify_atom_chars(dg, "none"));
}

// The door table of graph g from Pairs = [Door-State, ...] of non-open
// doors. Null with a Prolog exception pending on a malformed list.
std::shared_ptr<const std::vector<DoorState>> door_table(const AtomGraph& g, term_t pairs) {
  static const atom_t closed = PL_new_atom("closed"), unknown = PL_new_atom("unknown");
  auto doors = std::make_shared<std::vector<DoorState>>(g.graph->node_count(), DoorState::Open);
  term_t head = PL_new_term_ref(), list = PL_copy_term_ref(pairs);
  term_t key = PL_new_term_ref(), val = PL_new_term_ref();
  while (PL_get_list(list, head, list)) {
    atom_t d = 0, st = 0;
    if (!PL_get_arg(1, head, key) || !PL_get_arg(2, head, val) || !PL_get_atom(key, &d) ||
        !PL_get_atom(val, &st)) {
      PL_type_error("door_state_pair", head);
      return nullptr;
    }
    auto it = g.index.find(d);
    if (it == g.index.end()) continue;
    (*doors)[it->second] = st == closed    ? DoorState::Closed
                           : st == unknown ? DoorState::Unknown
                                           : DoorState::Open;
  }
  if (!PL_get_nil(list)) {
    PL_type_error("list", pairs);
    return nullptr;
  }
  return doors;
}

// '$set_topology'(+Gen, +DoorGen, +Nodes, +Edges, +DoorPairs): Nodes =
// [Name-Type, ...] (first type of a name wins), Edges =
// [e(A,B,DirAB,DirBA,Cost,ActAB,ActBA), ...], DoorPairs as '$set_doors'.
// Graph and door table are installed together, so no query ever sees the
// new graph with the doors of none.
foreign_t pl_set_topology(term_t gen, term_t door_gen, term_t nodes, term_t edges, term_t door_pairs) {
  std::int64_t g = 0, dg = 0;
  if (!PL_get_int64_ex(gen, &g) || !PL_get_int64_ex(door_gen, &dg)) return false;
  static const atom_t nd = PL_new_atom("nd");
  auto ag = std::make_shared<AtomGraph>();
  std::vector<NodeSpec> specs;

  term_t head = PL_new_term_ref(), list = PL_copy_term_ref(nodes);
  term_t key = PL_new_term_ref(), val = PL_new_term_ref();
  while (PL_get_list(list, head, list)) {
    atom_t name = 0, type = 0;
    if (!PL_get_arg(1, head, key) || !PL_get_arg(2, head, val) || !PL_get_atom(key, &name) ||
        !PL_get_atom(val, &type))
      return PL_type_error("node_type_pair", head);
    auto nt = node_type_of(type);
    if (!nt) return PL_domain_error("node_type", val);
    if (ag->index.contains(name)) continue;
    ag->index.emplace(name, static_cast<std::uint32_t>(specs.size()));
    ag->hold(name);
    size_t len = 0;
    const char* text = PL_atom_nchars(name, &len);
    specs.push_back({name, std::string(text ? text : "", len), *nt});
  }
  if (!PL_get_nil(list)) return PL_type_error("list", nodes);

  std::vector<ArcSpec> arcs;
  list = PL_copy_term_ref(edges);
  term_t cost_t = PL_new_term_ref();
  while (PL_get_list(list, head, list)) {
    atom_t a = 0, b = 0, dab = 0, dba = 0, aab = 0, aba = 0;
    double cost = 0;
    if (!get_atom_arg(head, 1, key, &a) || !get_atom_arg(head, 2, key, &b) ||
        !get_atom_arg(head, 3, key, &dab) || !get_atom_arg(head, 4, key, &dba) ||
        !PL_get_arg(5, head, cost_t) || !PL_get_float(cost_t, &cost) ||
        !get_atom_arg(head, 6, key, &aab) || !get_atom_arg(head, 7, key, &aba))
      return PL_type_error("edge", head);
    if (!(cost >= 0.0) || !std::isfinite(cost)) return PL_domain_error("edge_cost", cost_t);
    auto ia = ag->index.find(a), ib = ag->index.find(b);
    if (ia == ag->index.end() || ib == ag->index.end()) continue;  // undeclared node
    for (atom_t x : {dab, dba, aab, aba}) ag->hold(x);
    if (aab != nd) arcs.push_back({ia->second, ib->second, cost, dab, aab});
    if (aba != nd) arcs.push_back({ib->second, ia->second, cost, dba, aba});
  }
  if (!PL_get_nil(list)) return PL_type_error("list", edges);

  try {
    ag->graph = std::make_unique<RouteGraph>(std::move(specs), std::move(arcs));
  } catch (const std::exception& e) {
    return PL_resource_error("memory");
  }
  auto doors = door_table(*ag, door_pairs);
  if (!doors) return false;
  State& s = state();
  std::lock_guard lock(s.mu);
  s.graph = std::move(ag);
  s.doors = std::move(doors);
  s.have_topology = s.have_doors = true;
  s.topology_gen = g;
  s.door_gen = dg;
  return true;
}

// '$set_doors'(+Gen, +Pairs): Pairs = [Door-State, ...] of non-open doors.
foreign_t pl_set_doors(term_t gen, term_t pairs) {
  std::int64_t g = 0;
  if (!PL_get_int64_ex(gen, &g)) return false;
  Snapshot snap = snapshot();
  if (!snap.graph) return PL_existence_error("route_graph", gen);
  auto doors = door_table(*snap.graph, pairs);
  if (!doors) return false;
  State& s = state();
  std::lock_guard lock(s.mu);
  if (s.graph != snap.graph) return true;  // topology replaced meanwhile: stay stale
  s.doors = std::move(doors);
  s.have_doors = true;
  s.door_gen = g;
  return true;
}

bool node_list(term_t t, const AtomGraph& g, std::vector<std::uint32_t>& out) {
  term_t head = PL_new_term_ref(), list = PL_copy_term_ref(t);
  while (PL_get_list(list, head, list)) {
    atom_t a = 0;
    if (!PL_get_atom(head, &a)) return false;
    if (auto it = g.index.find(a); it != g.index.end()) out.push_back(it->second);
  }
  return PL_get_nil(list);
}

struct Query {
  Snapshot snap;
  std::uint32_t from = 0, to = 0;
  std::vector<std::uint32_t> closed, open, forbidden, avoid;
  std::vector<NodeCost> node_costs;
  SearchOptions opt;
  bool integral_penalty = true;
};

// [cost(Node, Cost, Tag), ...] with Tag an atom (routing.pl gives the
// hazard's id). Nodes the graph does not have are skipped, as node_list
// does. False on a malformed list or a cost that is not finite and >= 0.
bool node_cost_list(term_t t, const AtomGraph& g, std::vector<NodeCost>& out, bool* integral) {
  term_t head = PL_new_term_ref(), list = PL_copy_term_ref(t), arg = PL_new_term_ref();
  while (PL_get_list(list, head, list)) {
    atom_t node = 0, tag = 0;
    double cost = 0;
    if (!get_atom_arg(head, 1, arg, &node) || !PL_get_arg(2, head, arg) || !PL_get_float(arg, &cost) ||
        !get_atom_arg(head, 3, arg, &tag) || !(cost >= 0.0) || !std::isfinite(cost))
      return false;
    if (cost != std::floor(cost)) *integral = false;
    if (auto it = g.index.find(node); it != g.index.end()) out.push_back({it->second, cost, tag});
  }
  return PL_get_nil(list);
}

// Parses From, To and opts(Unknown, Penalty, Closed, Open, Avoid, NodeCosts).
// The tags of NodeCosts are atoms that routing.pl holds while it searches,
// so they need no registration here. False: the
// graph does not know a node (routing validated names, so the facts
// changed under us); a Prolog exception is pending only for bad types.
bool parse_query(term_t from, term_t to, term_t opts, Query& q, bool* type_error) {
  *type_error = false;
  q.snap = snapshot();
  if (!q.snap.graph) return false;
  const AtomGraph& g = *q.snap.graph;
  atom_t fa = 0, ta = 0;
  if (!PL_get_atom(from, &fa) || (to && !PL_get_atom(to, &ta))) return false;
  auto fi = g.index.find(fa);
  if (fi == g.index.end()) return false;
  q.from = fi->second;
  if (to) {
    auto ti = g.index.find(ta);
    if (ti == g.index.end()) return false;
    q.to = ti->second;
  }
  static const atom_t forbid = PL_new_atom("forbid");
  atom_t policy = 0;
  term_t pen = PL_new_term_ref(), cl = PL_new_term_ref(), op = PL_new_term_ref(), av = PL_new_term_ref(),
         nc = PL_new_term_ref();
  double penalty = 0;
  if (!get_atom_arg(opts, 1, cl, &policy) || !PL_get_arg(2, opts, pen) ||
      !PL_get_float(pen, &penalty) || !PL_get_arg(3, opts, cl) || !PL_get_arg(4, opts, op) ||
      !PL_get_arg(5, opts, av) || !PL_get_arg(6, opts, nc) || !node_list(cl, g, q.closed) ||
      !node_list(op, g, q.open) || !node_list(av, g, q.avoid) ||
      !node_cost_list(nc, g, q.node_costs, &q.integral_penalty)) {
    *type_error = true;
    return PL_type_error("route_options", opts);
  }
  // The route starts and ends where it must, avoided or not.
  std::erase_if(q.avoid, [&](std::uint32_t n) { return n == q.from || (to && n == q.to); });
  q.opt.avoid = q.avoid;
  q.opt.unknown_doors_allowed = policy != forbid;
  q.opt.unknown_door_penalty = penalty;
  q.integral_penalty = q.integral_penalty && penalty == std::floor(penalty);
  q.opt.node_costs = q.node_costs;
  q.opt.extra_closed = q.closed;
  q.opt.extra_open = q.open;
  return true;
}

std::span<const DoorState> door_span(const Snapshot& s) {
  if (!s.doors) return {};
  return *s.doors;
}

bool unify_atoms(term_t t, const std::vector<Label>& labels) {
  term_t list = PL_copy_term_ref(t), head = PL_new_term_ref();
  for (Label l : labels)
    if (!PL_unify_list(list, head, list) || !PL_unify_atom(head, static_cast<atom_t>(l)))
      return false;
  return PL_unify_nil(list);
}

bool unify_nodes(term_t t, const RouteGraph& g, const std::vector<std::uint32_t>& nodes) {
  std::vector<Label> labels;
  labels.reserve(nodes.size());
  for (auto n : nodes) labels.push_back(g.node(n).label);
  return unify_atoms(t, labels);
}

// A cost as the rules print it: an integer when the sum is whole by
// construction (every term integral) and fits in 64 bits, else a float.
bool unify_cost(term_t t, double cost, bool integral) {
  return integral && std::fabs(cost) < 9.0e18 ? PL_unify_int64(t, static_cast<std::int64_t>(std::llround(cost)))
                                              : PL_unify_float(t, cost);
}

// Penalties as [unknown_door(Door, Cost) | node_cost(Node, Tag, Cost)].
bool unify_penalties(term_t t, const RouteGraph& g, const std::vector<Penalty>& ps, bool integral) {
  static const functor_t unknown_door = PL_new_functor(PL_new_atom("unknown_door"), 2),
                         node_cost = PL_new_functor(PL_new_atom("node_cost"), 3);
  term_t list = PL_copy_term_ref(t), head = PL_new_term_ref(), c = PL_new_term_ref();
  for (const Penalty& p : ps) {
    const atom_t node = static_cast<atom_t>(g.node(p.node).label);
    if (!PL_unify_list(list, head, list) || !PL_put_variable(c) || !unify_cost(c, p.cost, integral)) return false;
    const bool ok = p.kind == Penalty::Kind::UnknownDoor
                        ? PL_unify_term(head, PL_FUNCTOR, unknown_door, PL_ATOM, node, PL_TERM, c)
                        : PL_unify_term(head, PL_FUNCTOR, node_cost, PL_ATOM, node, PL_ATOM,
                                        static_cast<atom_t>(p.tag), PL_TERM, c);
    if (!ok) return false;
  }
  return PL_unify_nil(list);
}

// '$route'(+From, +To, +Opts, -Path, -Actions, -Directions, -Cost,
//          -breakdown(Distance, Penalties))
foreign_t pl_route(term_t from, term_t to, term_t opts, term_t path, term_t actions,
                   term_t directions, term_t cost, term_t breakdown) {
  Query q;
  bool type_error = false;
  if (!parse_query(from, to, opts, q, &type_error)) return false;
  const RouteGraph& g = *q.snap.graph->graph;
  auto r = g.route(q.from, q.to, door_span(q.snap), q.opt);
  if (!r) return false;
  // Whole sums come back as integers (the thesis prints Cost = 700).
  const bool integral = g.integral_costs() && q.integral_penalty;
  static const functor_t breakdown_f = PL_new_functor(PL_new_atom("breakdown"), 2);
  term_t dist = PL_new_term_ref(), pens = PL_new_term_ref();
  return unify_nodes(path, g, r->path) && unify_atoms(actions, r->actions) &&
         unify_atoms(directions, r->directions) && unify_cost(cost, r->cost, integral) &&
         unify_cost(dist, r->distance, g.integral_costs()) && unify_penalties(pens, g, r->penalties, integral) &&
         PL_unify_term(breakdown, PL_FUNCTOR, breakdown_f, PL_TERM, dist, PL_TERM, pens);
}

// '$blockers'(+From, +To, +Opts, +Forbidden, -Doors)
foreign_t pl_blockers(term_t from, term_t to, term_t opts, term_t forbidden, term_t doors) {
  Query q;
  bool type_error = false;
  if (!parse_query(from, to, opts, q, &type_error)) return false;
  if (!node_list(forbidden, *q.snap.graph, q.forbidden)) return PL_type_error("list", forbidden);
  q.opt.forbidden = q.forbidden;
  const RouteGraph& g = *q.snap.graph->graph;
  auto r = g.blockers(q.from, q.to, door_span(q.snap), q.opt);
  return r && unify_nodes(doors, g, *r);
}

// '$reachable'(+From, +Opts, -Nodes)
foreign_t pl_reachable(term_t from, term_t opts, term_t nodes) {
  Query q;
  bool type_error = false;
  if (!parse_query(from, 0, opts, q, &type_error)) return false;
  const RouteGraph& g = *q.snap.graph->graph;
  return unify_nodes(nodes, g, g.reachable(q.from, door_span(q.snap), q.opt));
}

}  // namespace

void register_graph_predicates() {
  const char* m = "hestia_graph";
  PL_register_foreign_in_module(m, "$generations", 2, reinterpret_cast<pl_function_t>(pl_generations), 0);
  PL_register_foreign_in_module(m, "$set_topology", 5, reinterpret_cast<pl_function_t>(pl_set_topology), 0);
  PL_register_foreign_in_module(m, "$set_doors", 2, reinterpret_cast<pl_function_t>(pl_set_doors), 0);
  PL_register_foreign_in_module(m, "$route", 8, reinterpret_cast<pl_function_t>(pl_route), 0);
  PL_register_foreign_in_module(m, "$blockers", 5, reinterpret_cast<pl_function_t>(pl_blockers), 0);
  PL_register_foreign_in_module(m, "$reachable", 3, reinterpret_cast<pl_function_t>(pl_reachable), 0);
}

}  // namespace hestia::kb
