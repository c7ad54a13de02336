#include "hestia/kb/route_graph.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace hestia::kb {
namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

// Costs are sums of doubles; two routes that add the same numbers in a
// different order must still tie, so equality allows a relative epsilon.
bool same_cost(double a, double b) {
  if (a == b) return true;  // also inf == inf, where a - b is NaN
  return std::fabs(a - b) <= 1e-9 * std::max({1.0, std::fabs(a), std::fabs(b)});
}

struct Key {
  std::uint32_t blocked;
  double cost;
  std::uint32_t hops;
};

// -1: a before b, 0: tie, 1: a after b.
int compare(const Key& a, const Key& b) {
  if (a.blocked != b.blocked) return a.blocked < b.blocked ? -1 : 1;
  if (!same_cost(a.cost, b.cost)) return a.cost < b.cost ? -1 : 1;
  if (a.hops != b.hops) return a.hops < b.hops ? -1 : 1;
  return 0;
}

struct HeapItem {
  Key key;
  std::uint32_t node;
};

struct HeapLater {
  bool operator()(const HeapItem& a, const HeapItem& b) const {
    return compare(a.key, b.key) > 0;
  }
};

// Per-thread search state. Stamps make "reset" O(1): a slot is valid only
// when its stamp equals the current query's.
struct Scratch {
  std::vector<Key> key;
  std::vector<std::uint32_t> pred;
  std::vector<std::uint32_t> pred_arc;
  std::vector<std::uint32_t> seen;
  std::vector<std::uint32_t> done;
  std::vector<HeapItem> heap;
  std::vector<std::uint32_t> queue;
  std::uint32_t stamp = 0;

  void begin(std::size_t n) {
    if (seen.size() < n) {
      key.resize(n);
      pred.resize(n);
      pred_arc.resize(n);
      seen.resize(n, 0);
      done.resize(n, 0);
    }
    if (++stamp == 0) {  // wrapped: clear once every 4 billion queries
      std::fill(seen.begin(), seen.end(), 0);
      std::fill(done.begin(), done.end(), 0);
      stamp = 1;
    }
    heap.clear();
    queue.clear();
  }
};

Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

bool contains(std::span<const std::uint32_t> xs, std::uint32_t v) {
  return std::find(xs.begin(), xs.end(), v) != xs.end();
}

}  // namespace

RouteGraph::RouteGraph(std::vector<NodeSpec> nodes, std::vector<ArcSpec> arcs)
    : nodes_(std::move(nodes)) {
  const auto n = static_cast<std::uint32_t>(nodes_.size());
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0U);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return nodes_[a].name < nodes_[b].name;
  });
  rank_.resize(n);
  for (std::uint32_t r = 0; r < n; ++r) rank_[order[r]] = r;

  for (const auto& a : arcs) {
    if (a.from >= n || a.to >= n) throw std::invalid_argument("arc names an unknown node index");
    if (!(a.cost >= 0.0) || !std::isfinite(a.cost))
      throw std::invalid_argument("arc cost must be finite and >= 0");
  }
  // Parallel arcs: keep the cheapest, so that the search sees one arc per
  // ordered pair and the answer does not depend on fact order.
  // A total order, so that which of equal-cost parallel arcs is kept does
  // not depend on the order they were given in.
  std::sort(arcs.begin(), arcs.end(), [](const ArcSpec& x, const ArcSpec& y) {
    if (x.from != y.from) return x.from < y.from;
    if (x.to != y.to) return x.to < y.to;
    if (x.cost != y.cost) return x.cost < y.cost;
    if (x.direction != y.direction) return x.direction < y.direction;
    return x.action < y.action;
  });
  arcs.erase(std::unique(arcs.begin(), arcs.end(),
                         [](const ArcSpec& x, const ArcSpec& y) {
                           return x.from == y.from && x.to == y.to;
                         }),
             arcs.end());

  offsets_.assign(n + 1, 0);
  for (const auto& a : arcs) ++offsets_[a.from + 1];
  std::partial_sum(offsets_.begin(), offsets_.end(), offsets_.begin());
  targets_.reserve(arcs.size());
  costs_.reserve(arcs.size());
  directions_.reserve(arcs.size());
  actions_.reserve(arcs.size());
  for (const auto& a : arcs) {  // already grouped by `from`
    targets_.push_back(a.to);
    costs_.push_back(a.cost);
    directions_.push_back(a.direction);
    actions_.push_back(a.action);
    if (a.cost != std::floor(a.cost)) integral_ = false;
  }
}

RouteGraph::Pass RouteGraph::passage(std::uint32_t v, std::span<const DoorState> doors,
                                     const SearchOptions& opt) const {
  if (contains(opt.avoid, v)) return Pass::Never;
  if (nodes_[v].type != NodeType::Door) return Pass::Free;
  if (contains(opt.forbidden, v)) return Pass::Never;
  DoorState s = v < doors.size() ? doors[v] : DoorState::Open;
  if (contains(opt.extra_closed, v))
    s = DoorState::Closed;
  else if (contains(opt.extra_open, v))
    s = DoorState::Open;
  switch (s) {
    case DoorState::Open:
      return Pass::Free;
    case DoorState::Unknown:
      return opt.unknown_doors_allowed ? Pass::Penalised : Pass::Blocking;
    case DoorState::Closed:
      break;
  }
  return Pass::Blocking;
}

double RouteGraph::node_cost(std::uint32_t v, const SearchOptions& opt) {
  double c = 0.0;
  for (const NodeCost& nc : opt.node_costs)
    if (nc.node == v) c += nc.cost;
  return c;
}

template <bool CountBlocking>
bool RouteGraph::search(std::uint32_t from, std::uint32_t to, std::span<const DoorState> doors,
                        const SearchOptions& opt) const {
  Scratch& s = scratch();
  s.begin(nodes_.size());
  const Pass source_pass = passage(from, doors, opt);
  if (source_pass == Pass::Never) return false;
  if (source_pass == Pass::Blocking && !CountBlocking && from != to) return false;

  const std::uint32_t cur = s.stamp;
  s.seen[from] = cur;
  s.key[from] = Key{CountBlocking && source_pass == Pass::Blocking ? 1U : 0U, node_cost(from, opt), 0};
  s.pred[from] = kNone;
  s.heap.push_back({s.key[from], from});
  while (!s.heap.empty()) {
    std::pop_heap(s.heap.begin(), s.heap.end(), HeapLater{});
    const HeapItem top = s.heap.back();
    s.heap.pop_back();
    const std::uint32_t u = top.node;
    if (s.done[u] == cur || compare(top.key, s.key[u]) != 0) continue;  // stale
    s.done[u] = cur;
    if (u == to) return true;
    const Key ku = s.key[u];
    for (std::uint32_t a = offsets_[u]; a < offsets_[u + 1]; ++a) {
      const std::uint32_t v = targets_[a];
      if (s.done[v] == cur) continue;
      const Pass p = passage(v, doors, opt);
      if (p == Pass::Never || (p == Pass::Blocking && !CountBlocking)) continue;
      Key kv{ku.blocked + (p == Pass::Blocking ? 1U : 0U),
             ku.cost + costs_[a] + (p == Pass::Penalised ? opt.unknown_door_penalty : 0.0) +
                 node_cost(v, opt),
             ku.hops + 1};
      int c = s.seen[v] == cur ? compare(kv, s.key[v]) : -1;
      if (c < 0) {
        s.seen[v] = cur;
        s.key[v] = kv;
        s.pred[v] = u;
        s.pred_arc[v] = a;
        s.heap.push_back({kv, v});
        std::push_heap(s.heap.begin(), s.heap.end(), HeapLater{});
      } else if (c == 0 && rank_[u] < rank_[s.pred[v]]) {
        s.pred[v] = u;  // same key: the first name wins, deterministically
        s.pred_arc[v] = a;
      }
    }
  }
  return false;
}

std::optional<RouteResult> RouteGraph::route(std::uint32_t from, std::uint32_t to,
                                             std::span<const DoorState> doors,
                                             const SearchOptions& opt) const {
  if (from >= nodes_.size() || to >= nodes_.size()) return std::nullopt;
  if (!search<false>(from, to, doors, opt)) return std::nullopt;
  const Scratch& s = scratch();
  RouteResult r;
  r.cost = s.key[to].cost;
  for (std::uint32_t v = to; v != kNone; v = s.pred[v]) {
    r.path.push_back(v);
    if (s.pred[v] != kNone) {
      r.actions.push_back(actions_[s.pred_arc[v]]);
      r.directions.push_back(directions_[s.pred_arc[v]]);
    }
  }
  std::reverse(r.path.begin(), r.path.end());
  std::reverse(r.actions.begin(), r.actions.end());
  std::reverse(r.directions.begin(), r.directions.end());
  // The breakdown, charged as search() charged it, so that it adds up.
  for (std::size_t i = 0; i < r.path.size(); ++i) {
    const std::uint32_t v = r.path[i];
    if (i > 0) {
      r.distance += costs_[s.pred_arc[v]];
      if (passage(v, doors, opt) == Pass::Penalised)
        r.penalties.push_back({Penalty::Kind::UnknownDoor, v, opt.unknown_door_penalty});
    }
    for (const NodeCost& nc : opt.node_costs)
      if (nc.node == v) r.penalties.push_back({Penalty::Kind::Node, v, nc.cost, nc.tag});
  }
  return r;
}

std::optional<std::vector<std::uint32_t>> RouteGraph::blockers(
    std::uint32_t from, std::uint32_t to, std::span<const DoorState> doors,
    const SearchOptions& opt) const {
  if (from >= nodes_.size() || to >= nodes_.size()) return std::nullopt;
  if (!search<true>(from, to, doors, opt)) return std::nullopt;
  const Scratch& s = scratch();
  std::vector<std::uint32_t> out;
  for (std::uint32_t v = to; v != kNone; v = s.pred[v])
    if (passage(v, doors, opt) == Pass::Blocking) out.push_back(v);
  std::sort(out.begin(), out.end(),
            [&](std::uint32_t a, std::uint32_t b) { return rank_[a] < rank_[b]; });
  return out;
}

std::vector<std::uint32_t> RouteGraph::reachable(std::uint32_t from,
                                                 std::span<const DoorState> doors,
                                                 const SearchOptions& opt) const {
  std::vector<std::uint32_t> out;
  if (from >= nodes_.size()) return out;
  Scratch& s = scratch();
  s.begin(nodes_.size());
  const std::uint32_t cur = s.stamp;
  s.seen[from] = cur;
  s.queue.push_back(from);
  const Pass source_pass = passage(from, doors, opt);
  const bool can_leave = source_pass == Pass::Free || source_pass == Pass::Penalised;
  for (std::size_t head = 0; head < s.queue.size() && can_leave; ++head) {
    const std::uint32_t u = s.queue[head];
    for (std::uint32_t a = offsets_[u]; a < offsets_[u + 1]; ++a) {
      const std::uint32_t v = targets_[a];
      if (s.seen[v] == cur) continue;
      const Pass p = passage(v, doors, opt);
      if (p != Pass::Free && p != Pass::Penalised) continue;
      s.seen[v] = cur;
      s.queue.push_back(v);
    }
  }
  out.assign(s.queue.begin(), s.queue.end());
  std::sort(out.begin(), out.end(),
            [&](std::uint32_t a, std::uint32_t b) { return rank_[a] < rank_[b]; });
  return out;
}

}  // namespace hestia::kb
