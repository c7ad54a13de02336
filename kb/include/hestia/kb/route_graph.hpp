// Route graph: the minimum-cost search behind routing:route/4.
//
// Contract
// - Nodes and edges are built once (build()); a graph is then immutable.
//   Door states live in a separate DoorTable so that a door changing state
//   costs O(doors changed), not a rebuild.
// - Costs are in the house's own unit (the thesis uses 100 per edge); they
//   must be finite and >= 0. Labels are opaque 64-bit values chosen by the
//   caller (the Prolog glue uses atom handles); names are used only to break
//   ties deterministically and to order results.
// - Thread safety: a built RouteGraph and a DoorTable are read-only and may
//   be searched from any number of threads at once. Each search uses
//   thread-local scratch space, so searches never allocate O(V) memory after
//   the first one on a thread.
// - Nothing here throws except std::bad_alloc and std::invalid_argument from
//   build() on malformed input (an edge naming an unknown node index).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace hestia::kb {

using Label = std::uint64_t;

enum class NodeType : std::uint8_t { Room, Door, Interior, Cross };
enum class DoorState : std::uint8_t { Open, Closed, Unknown };

struct NodeSpec {
  Label label;
  std::string name;
  NodeType type;
};

// One direction of a connection. Steps whose Table 4.1 action is ND are not
// given to the graph at all. Of parallel arcs (same from and to) the
// cheapest is kept; among equally cheap ones, the one with the smallest
// (direction, action) labels, whatever the order they were given in.
struct ArcSpec {
  std::uint32_t from;
  std::uint32_t to;
  double cost;
  Label direction;
  Label action;
};

// An extra cost for being at a node on the route, e.g. an observed hazard
// there that the rules say to pass at a penalty. Several for one node add
// up; each is reported on its own in RouteResult::penalties. `tag` is the
// caller's (the Prolog glue uses the hazard's atom).
struct NodeCost {
  std::uint32_t node;
  double cost;  // finite, >= 0, in the edge costs' unit
  Label tag;
};

struct SearchOptions {
  bool unknown_doors_allowed = true;
  double unknown_door_penalty = 100.0;
  std::span<const std::uint32_t> extra_closed;  // closed for this query only
  std::span<const std::uint32_t> extra_open;    // open for this query only
  std::span<const std::uint32_t> forbidden;     // never passable (blockers)
  // Nodes of any type never entered (a room with a hazard to keep out of);
  // callers leave the query's own From and To out of it.
  std::span<const std::uint32_t> avoid;
  // Charged for every node of the route, From and To included (a route
  // that starts at a hazard still passes it), and for every blocker set's
  // route. Linear in its size per relaxed arc: meant for a few entries.
  std::span<const NodeCost> node_costs;
};

// One part of a route's cost that is not distance.
struct Penalty {
  enum class Kind : std::uint8_t {
    UnknownDoor,  // an `unknown` door passed at SearchOptions::unknown_door_penalty
    Node,         // a SearchOptions::node_costs entry (tag says which)
  };
  Kind kind;
  std::uint32_t node;
  double cost;
  Label tag = 0;  // NodeCost::tag for Kind::Node, else 0
};

struct RouteResult {
  std::vector<std::uint32_t> path;  // node indices, source first
  std::vector<Label> actions;       // one per step
  std::vector<Label> directions;    // one per step
  double cost = 0.0;                // distance plus every penalty
  double distance = 0.0;            // the sum of the arc costs alone
  // In path order; at one node the unknown door's first, then the node
  // costs in the order SearchOptions::node_costs gave them. The unknown
  // door a route starts on is not charged (the robot is through it).
  std::vector<Penalty> penalties;
};

class RouteGraph {
 public:
  RouteGraph(std::vector<NodeSpec> nodes, std::vector<ArcSpec> arcs);

  std::size_t node_count() const { return nodes_.size(); }
  std::size_t arc_count() const { return targets_.size(); }
  const NodeSpec& node(std::uint32_t i) const { return nodes_[i]; }
  bool is_door(std::uint32_t i) const { return nodes_[i].type == NodeType::Door; }
  // True when every arc cost is a whole number, so that sums can be given
  // back as integers (the thesis prints Cost = 700, not 700.0).
  bool integral_costs() const { return integral_; }

  // Minimum-cost route. Ties: fewer steps first, then each node's
  // predecessor is the one whose name sorts first. nullopt: no route.
  std::optional<RouteResult> route(std::uint32_t from, std::uint32_t to,
                                   std::span<const DoorState> doors,
                                   const SearchOptions& opt) const;

  // The smallest set of blocking doors (closed, or unknown when forbidden)
  // whose opening gives a route; ties by route cost. Sorted by name.
  // nullopt when no route exists even with all such doors open.
  std::optional<std::vector<std::uint32_t>> blockers(
      std::uint32_t from, std::uint32_t to, std::span<const DoorState> doors,
      const SearchOptions& opt) const;

  // Nodes with a route from `from` (itself included), sorted by name.
  std::vector<std::uint32_t> reachable(std::uint32_t from,
                                       std::span<const DoorState> doors,
                                       const SearchOptions& opt) const;

 private:
  enum class Pass : std::uint8_t { Free, Penalised, Blocking, Never };
  Pass passage(std::uint32_t v, std::span<const DoorState> doors,
               const SearchOptions& opt) const;
  static double node_cost(std::uint32_t v, const SearchOptions& opt);
  template <bool CountBlocking>
  bool search(std::uint32_t from, std::uint32_t to,
              std::span<const DoorState> doors, const SearchOptions& opt) const;

  std::vector<NodeSpec> nodes_;
  std::vector<std::uint32_t> rank_;     // position of each node in name order
  std::vector<std::uint32_t> offsets_;  // CSR: arcs of node i are [off[i], off[i+1])
  std::vector<std::uint32_t> targets_;
  std::vector<double> costs_;
  std::vector<Label> directions_;
  std::vector<Label> actions_;
  bool integral_ = true;
};

}  // namespace hestia::kb
