// RouteGraph on its own, no Prolog: shortest paths, deterministic ties,
// door states and per-query overrides, blockers, reachability, and a
// property test against a brute-force reference on random graphs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "hestia/kb/route_graph.hpp"

namespace hestia::kb {
namespace {

constexpr Label kNoLabel = 0;

// A small graph described by names. Undirected edges become two arcs whose
// direction/action labels encode the step (from * 1000 + to), so a test can
// check which arc a step used.
class Builder {
 public:
  std::uint32_t add(const std::string& name, NodeType type = NodeType::Room) {
    nodes_.push_back({1000000 + nodes_.size(), name, type});
    return static_cast<std::uint32_t>(nodes_.size() - 1);
  }
  std::uint32_t door(const std::string& name) { return add(name, NodeType::Door); }
  std::uint32_t id(const std::string& name) const {
    for (std::uint32_t i = 0; i < nodes_.size(); ++i)
      if (nodes_[i].name == name) return i;
    throw std::logic_error("no node " + name);
  }
  void arc(std::uint32_t a, std::uint32_t b, double cost, Label dir = kNoLabel,
           Label act = kNoLabel) {
    arcs_.push_back({a, b, cost, dir ? dir : step_label(a, b), act ? act : step_label(a, b) + 1});
  }
  void edge(std::uint32_t a, std::uint32_t b, double cost) {
    arc(a, b, cost);
    arc(b, a, cost);
  }
  void edge(const std::string& a, const std::string& b, double cost) { edge(id(a), id(b), cost); }
  static Label step_label(std::uint32_t a, std::uint32_t b) { return (a + 1) * 10000 + (b + 1) * 10; }

  RouteGraph build() const { return RouteGraph(nodes_, arcs_); }
  std::vector<NodeSpec>& nodes() { return nodes_; }
  std::vector<ArcSpec>& arcs() { return arcs_; }

 private:
  std::vector<NodeSpec> nodes_;
  std::vector<ArcSpec> arcs_;
};

std::vector<std::string> names(const RouteGraph& g, const std::vector<std::uint32_t>& path) {
  std::vector<std::string> out;
  for (auto i : path) out.push_back(g.node(i).name);
  return out;
}

using V = std::vector<std::string>;

// kitchen -1- hall -1- bedroom, and kitchen -5- bedroom directly.
TEST(RouteGraph, ShortestPathPrefersCheaperLongerRoute) {
  Builder b;
  b.add("kitchen");
  b.add("hall");
  b.add("bedroom");
  b.add("attic");  // isolated
  b.edge("kitchen", "hall", 1);
  b.edge("hall", "bedroom", 1);
  b.edge("kitchen", "bedroom", 5);
  const RouteGraph g = b.build();
  EXPECT_EQ(g.node_count(), 4U);
  EXPECT_EQ(g.arc_count(), 6U);

  auto r = g.route(b.id("kitchen"), b.id("bedroom"), {}, {});
  ASSERT_TRUE(r);
  EXPECT_EQ(names(g, r->path), (V{"kitchen", "hall", "bedroom"}));
  EXPECT_DOUBLE_EQ(r->cost, 2.0);
  ASSERT_EQ(r->actions.size(), 2U);
  ASSERT_EQ(r->directions.size(), 2U);
  EXPECT_EQ(r->directions[0], Builder::step_label(b.id("kitchen"), b.id("hall")));
  EXPECT_EQ(r->directions[1], Builder::step_label(b.id("hall"), b.id("bedroom")));
  EXPECT_EQ(r->actions[0], Builder::step_label(b.id("kitchen"), b.id("hall")) + 1);
  EXPECT_EQ(r->actions[1], Builder::step_label(b.id("hall"), b.id("bedroom")) + 1);

  // The reverse way uses the reverse arcs.
  auto back = g.route(b.id("bedroom"), b.id("kitchen"), {}, {});
  ASSERT_TRUE(back);
  EXPECT_EQ(names(g, back->path), (V{"bedroom", "hall", "kitchen"}));
  EXPECT_EQ(back->directions[0], Builder::step_label(b.id("bedroom"), b.id("hall")));

  // A route to itself is the node alone, cost 0, no steps.
  auto self = g.route(b.id("hall"), b.id("hall"), {}, {});
  ASSERT_TRUE(self);
  EXPECT_EQ(names(g, self->path), (V{"hall"}));
  EXPECT_TRUE(self->actions.empty());
  EXPECT_EQ(self->cost, 0.0);

  EXPECT_FALSE(g.route(b.id("kitchen"), b.id("attic"), {}, {}));
  // Out-of-range indices are "no route", not UB.
  EXPECT_FALSE(g.route(0, 99, {}, {}));
  EXPECT_FALSE(g.route(99, 0, {}, {}));
}

TEST(RouteGraph, ArcsAreDirected) {
  Builder b;
  auto a = b.add("a"), c = b.add("c");
  b.arc(a, c, 1);  // one way only
  const RouteGraph g = b.build();
  EXPECT_TRUE(g.route(a, c, {}, {}));
  EXPECT_FALSE(g.route(c, a, {}, {}));
}

TEST(RouteGraph, EqualCostPrefersFewerSteps) {
  Builder b;
  b.add("s");
  b.add("a1");
  b.add("a2");
  b.add("a3");
  b.add("z");
  b.add("t");
  // s-a1-a2-a3-t costs 4 in 4 steps; s-z-t costs 4 in 2 steps. z sorts
  // after every a*, so only the step count can pick it.
  b.edge("s", "a1", 1);
  b.edge("a1", "a2", 1);
  b.edge("a2", "a3", 1);
  b.edge("a3", "t", 1);
  b.edge("s", "z", 2);
  b.edge("z", "t", 2);
  const RouteGraph g = b.build();
  auto r = g.route(b.id("s"), b.id("t"), {}, {});
  ASSERT_TRUE(r);
  EXPECT_EQ(names(g, r->path), (V{"s", "z", "t"}));
  EXPECT_DOUBLE_EQ(r->cost, 4.0);
}

TEST(RouteGraph, FloatingPointSumsThatAreEqualStillTie) {
  // 0.1 + 0.2 != 0.3 in binary floating point; the two routes must still
  // count as the same cost, so the one with fewer steps wins.
  Builder b;
  b.add("s");
  b.add("a");
  b.add("b");
  b.add("t");
  b.add("m");
  b.edge("s", "a", 0.1);
  b.edge("a", "b", 0.2);
  b.edge("b", "t", 0.3);  // 0.6 in 3 steps
  b.edge("s", "m", 0.3);
  b.edge("m", "t", 0.3);  // 0.6 in 2 steps
  const RouteGraph g = b.build();
  auto r = g.route(b.id("s"), b.id("t"), {}, {});
  ASSERT_TRUE(r);
  EXPECT_EQ(names(g, r->path), (V{"s", "m", "t"}));
  EXPECT_NEAR(r->cost, 0.6, 1e-12);
  EXPECT_FALSE(g.integral_costs());
}

// Two equal routes, same cost and steps: the predecessor whose name sorts
// first wins, whatever the node indices and whatever the arc order.
TEST(RouteGraph, EqualCostAndStepsPicksPredecessorByNameWhateverTheInputOrder) {
  // Indices deliberately against name order: "beta" (index 1) sorts
  // before "gamma" (index 0), and "alpha" is added last.
  const std::vector<std::pair<std::string, std::string>> edges = {
      {"src", "gamma"}, {"gamma", "dst"}, {"src", "beta"}, {"beta", "dst"},
      {"src", "omega"}, {"omega", "dst"}, {"beta", "alpha"}, {"alpha", "dst"}};
  std::mt19937 rng(12345);
  std::optional<V> first_path;
  for (int trial = 0; trial < 30; ++trial) {
    Builder b;
    std::vector<std::string> order = {"gamma", "beta", "src", "dst", "omega", "alpha"};
    if (trial > 0) std::shuffle(order.begin(), order.end(), rng);
    for (const auto& n : order) b.add(n);
    for (const auto& [x, y] : edges) b.edge(x, y, 10);
    auto& arcs = b.arcs();
    if (trial > 0) std::shuffle(arcs.begin(), arcs.end(), rng);
    const RouteGraph g = b.build();
    auto r = g.route(b.id("src"), b.id("dst"), {}, {});
    ASSERT_TRUE(r);
    EXPECT_EQ(names(g, r->path), (V{"src", "beta", "dst"})) << "trial " << trial;
    EXPECT_DOUBLE_EQ(r->cost, 20.0);
    if (!first_path) first_path = names(g, r->path);
    EXPECT_EQ(names(g, r->path), *first_path);
  }
}

// Parallel arcs with the same cost but different labels (a house that
// writes connection(a, b, east, 100) and connection(a, b, north, 100)): the
// step's labels must not depend on the order in which arcs were given.
TEST(RouteGraph, EqualCostParallelArcsGiveTheSameLabelsWhateverTheOrder) {
  std::mt19937 rng(7);
  std::optional<std::pair<std::vector<Label>, std::vector<Label>>> seen;
  for (int trial = 0; trial < 40; ++trial) {
    Builder b;
    auto a = b.add("a"), c = b.add("c");
    // Many filler nodes and arcs so that the arc sort is not a small,
    // insertion-sorted (stable) one.
    for (int i = 0; i < 40; ++i) {
      auto n = b.add("n" + std::to_string(i));
      b.edge(a, n, 1);
    }
    for (Label l = 1; l <= 8; ++l) b.arc(a, c, 5, 500 + l, 600 + l);
    std::shuffle(b.arcs().begin(), b.arcs().end(), rng);
    const RouteGraph g = b.build();
    auto r = g.route(a, c, {}, {});
    ASSERT_TRUE(r);
    ASSERT_EQ(r->directions.size(), 1U);
    EXPECT_EQ(r->cost, 5.0);
    std::pair labels{r->directions, r->actions};
    if (!seen) seen = labels;
    EXPECT_EQ(labels, *seen) << "trial " << trial << ": direction " << r->directions[0];
  }
}

TEST(RouteGraph, ParallelArcsKeepTheCheapest) {
  for (bool cheap_first : {true, false}) {
    Builder b;
    auto a = b.add("a"), c = b.add("c");
    if (cheap_first) b.arc(a, c, 3, 31, 32);
    b.arc(a, c, 7, 71, 72);
    b.arc(a, c, 5, 51, 52);
    if (!cheap_first) b.arc(a, c, 3, 31, 32);
    const RouteGraph g = b.build();
    EXPECT_EQ(g.arc_count(), 1U);
    auto r = g.route(a, c, {}, {});
    ASSERT_TRUE(r);
    EXPECT_EQ(r->cost, 3.0);
    EXPECT_EQ(r->directions, (std::vector<Label>{31}));
    EXPECT_EQ(r->actions, (std::vector<Label>{32}));
  }
}

TEST(RouteGraph, ZeroCostArcsAreAllowed) {
  Builder b;
  b.add("a");
  b.add("b");
  b.add("c");
  b.edge("a", "b", 0);
  b.edge("b", "c", 0);
  b.edge("a", "c", 0);
  const RouteGraph g = b.build();
  auto r = g.route(b.id("a"), b.id("c"), {}, {});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->cost, 0.0);
  EXPECT_EQ(names(g, r->path), (V{"a", "c"}));  // fewer steps
}

// kb bug (route_graph.cpp same_cost): two finite costs whose sum overflows
// to infinity make every later comparison of that key "not equal"
// (inf - inf is NaN), so the search drops the node as stale and reports no
// route although one exists. The facts checker accepts such costs (finite).
TEST(RouteGraph, CostsWhoseSumOverflowsStillGiveARoute) {
  Builder b;
  b.add("a");
  b.add("b");
  b.add("c");
  b.edge("a", "b", 1.5e308);
  b.edge("b", "c", 1.5e308);
  const RouteGraph g = b.build();
  auto r = g.route(b.id("a"), b.id("c"), {}, {});
  ASSERT_TRUE(r) << "a - b - c exists";
  EXPECT_EQ(names(g, r->path), (V{"a", "b", "c"}));
  EXPECT_TRUE(g.route(b.id("a"), b.id("b"), {}, {}));
}

TEST(RouteGraph, InvalidInputThrowsInvalidArgument) {
  std::vector<NodeSpec> nodes = {{1, "a", NodeType::Room}, {2, "b", NodeType::Room}};
  auto make = [&](ArcSpec a) { return RouteGraph(nodes, {a}); };
  EXPECT_THROW(make({0, 2, 1.0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(make({2, 0, 1.0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(make({0, std::numeric_limits<std::uint32_t>::max(), 1.0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(make({0, 1, -1.0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(make({0, 1, std::nan(""), 0, 0}), std::invalid_argument);
  EXPECT_THROW(make({0, 1, std::numeric_limits<double>::infinity(), 0, 0}), std::invalid_argument);
  EXPECT_NO_THROW(make({0, 1, 0.0, 0, 0}));
  EXPECT_NO_THROW(make({1, 0, 2.5, 0, 0}));
  // An empty graph is fine, and has no routes.
  RouteGraph empty({}, {});
  EXPECT_EQ(empty.node_count(), 0U);
  EXPECT_FALSE(empty.route(0, 0, {}, {}));
  EXPECT_TRUE(empty.reachable(0, {}, {}).empty());
  EXPECT_FALSE(empty.blockers(0, 0, {}, {}));
}

TEST(RouteGraph, IntegralCosts) {
  {
    Builder b;
    b.add("a");
    b.add("b");
    b.edge("a", "b", 100);
    EXPECT_TRUE(b.build().integral_costs());
  }
  {
    Builder b;
    b.add("a");
    b.add("b");
    b.add("c");
    b.edge("a", "b", 100);
    b.edge("b", "c", 2.5);
    EXPECT_FALSE(b.build().integral_costs());
  }
  {
    Builder b;  // 1e15 is whole; 0.5 is not
    b.add("a");
    b.add("b");
    b.arc(0, 1, 1e15);
    EXPECT_TRUE(b.build().integral_costs());
    b.arc(1, 0, 0.5);
    EXPECT_FALSE(b.build().integral_costs());
  }
}

// kitchen - door_one - hall - door_two - bedroom, plus a detour
// hall - back - bedroom costing more.
class DoorGraph : public ::testing::Test {
 protected:
  void SetUp() override {
    kitchen = b.add("kitchen");
    d1 = b.door("door_one");
    hall = b.add("hall");
    d2 = b.door("door_two");
    bedroom = b.add("bedroom");
    back = b.add("back_corridor", NodeType::Cross);
    b.edge(kitchen, d1, 100);
    b.edge(d1, hall, 100);
    b.edge(hall, d2, 100);
    b.edge(d2, bedroom, 100);
    b.edge(hall, back, 100);
    b.edge(back, bedroom, 150);  // detour: 250 instead of 200
    g.emplace(b.build());
    doors.assign(g->node_count(), DoorState::Open);
  }
  std::optional<RouteResult> route(std::uint32_t f, std::uint32_t t, const SearchOptions& o = {}) {
    return g->route(f, t, doors, o);
  }
  Builder b;
  std::optional<RouteGraph> g;
  std::vector<DoorState> doors;
  std::uint32_t kitchen{}, d1{}, hall{}, d2{}, bedroom{}, back{};
};

TEST_F(DoorGraph, IsDoor) {
  EXPECT_TRUE(g->is_door(d1));
  EXPECT_FALSE(g->is_door(hall));
  EXPECT_FALSE(g->is_door(back));
}

TEST_F(DoorGraph, OpenDoorsArePassed) {
  auto r = route(kitchen, bedroom);
  ASSERT_TRUE(r);
  EXPECT_EQ(names(*g, r->path), (V{"kitchen", "door_one", "hall", "door_two", "bedroom"}));
  EXPECT_EQ(r->cost, 400.0);
}

TEST_F(DoorGraph, ClosedDoorIsAvoidedOrBlocks) {
  doors[d2] = DoorState::Closed;
  auto r = route(kitchen, bedroom);
  ASSERT_TRUE(r);
  EXPECT_EQ(names(*g, r->path), (V{"kitchen", "door_one", "hall", "back_corridor", "bedroom"}));
  EXPECT_EQ(r->cost, 450.0);

  doors[d1] = DoorState::Closed;
  EXPECT_FALSE(route(kitchen, bedroom));
  EXPECT_FALSE(route(kitchen, hall));
  // Entering the closed door itself is not allowed either.
  EXPECT_FALSE(route(kitchen, d1));
  // Nor is starting from it.
  EXPECT_FALSE(route(d1, hall));
  EXPECT_FALSE(route(d1, kitchen));
  // The other side still works.
  EXPECT_TRUE(route(hall, bedroom));
}

TEST_F(DoorGraph, ShortDoorTableMeansOpen) {
  // Doors beyond the end of the table are open.
  std::vector<DoorState> short_table(d1 + 1, DoorState::Open);
  auto r = g->route(kitchen, bedroom, short_table, {});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->cost, 400.0);
  short_table[d1] = DoorState::Closed;
  EXPECT_FALSE(g->route(kitchen, bedroom, short_table, {}));
}

TEST_F(DoorGraph, UnknownDoorPenaltyAndForbid) {
  doors[d2] = DoorState::Unknown;
  SearchOptions o;
  o.unknown_door_penalty = 10;  // 410 through the door < 450 detour
  auto r = route(kitchen, bedroom, o);
  ASSERT_TRUE(r);
  EXPECT_EQ(names(*g, r->path), (V{"kitchen", "door_one", "hall", "door_two", "bedroom"}));
  EXPECT_EQ(r->cost, 410.0);

  o.unknown_door_penalty = 100;  // 500 > 450: the detour wins
  r = route(kitchen, bedroom, o);
  ASSERT_TRUE(r);
  EXPECT_EQ(names(*g, r->path), (V{"kitchen", "door_one", "hall", "back_corridor", "bedroom"}));
  EXPECT_EQ(r->cost, 450.0);

  // 450 == 450 in 4 steps each: bedroom's predecessor is the name that
  // sorts first, back_corridor before door_two.
  o.unknown_door_penalty = 50;
  r = route(kitchen, bedroom, o);
  ASSERT_TRUE(r);
  EXPECT_EQ(names(*g, r->path), (V{"kitchen", "door_one", "hall", "back_corridor", "bedroom"}));
  EXPECT_EQ(r->cost, 450.0);
  // One unit less and the door wins on cost.
  o.unknown_door_penalty = 49;
  r = route(kitchen, bedroom, o);
  ASSERT_TRUE(r);
  EXPECT_EQ(names(*g, r->path), (V{"kitchen", "door_one", "hall", "door_two", "bedroom"}));
  EXPECT_EQ(r->cost, 449.0);

  // Penalty is per unknown door entered.
  doors[d1] = DoorState::Unknown;
  o.unknown_door_penalty = 10;
  r = route(kitchen, bedroom, o);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->cost, 420.0);

  // Forbidden: unknown is treated as closed.
  o.unknown_doors_allowed = false;
  EXPECT_FALSE(route(kitchen, bedroom, o));
  doors[d1] = DoorState::Open;
  r = route(kitchen, bedroom, o);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->cost, 450.0);
  EXPECT_EQ(names(*g, r->path), (V{"kitchen", "door_one", "hall", "back_corridor", "bedroom"}));
}

TEST_F(DoorGraph, PenaltiesBreakTheCostDown) {
  doors[d2] = DoorState::Unknown;
  SearchOptions o;
  o.unknown_door_penalty = 10;
  const std::vector<NodeCost> hazards{{hall, 20, 77}, {hall, 5, 78}};
  o.node_costs = hazards;
  auto r = route(kitchen, bedroom, o);
  ASSERT_TRUE(r);
  EXPECT_EQ(names(*g, r->path), (V{"kitchen", "door_one", "hall", "door_two", "bedroom"}));
  EXPECT_EQ(r->distance, 400.0);
  EXPECT_EQ(r->cost, 435.0);
  ASSERT_EQ(r->penalties.size(), 3U);  // path order: hall's two, then door_two
  EXPECT_EQ(r->penalties[0].kind, Penalty::Kind::Node);
  EXPECT_EQ(r->penalties[0].node, hall);
  EXPECT_EQ(r->penalties[0].cost, 20.0);
  EXPECT_EQ(r->penalties[0].tag, 77U);
  EXPECT_EQ(r->penalties[1].tag, 78U);
  EXPECT_EQ(r->penalties[2].kind, Penalty::Kind::UnknownDoor);
  EXPECT_EQ(r->penalties[2].node, d2);
  EXPECT_EQ(r->penalties[2].cost, 10.0);
  double sum = r->distance;
  for (const auto& p : r->penalties) sum += p.cost;
  EXPECT_EQ(sum, r->cost);

  // No penalties: an empty breakdown, distance == cost.
  r = route(kitchen, hall);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->penalties.empty());
  EXPECT_EQ(r->distance, r->cost);
}

TEST_F(DoorGraph, NodeCostsSteerTheSearch) {
  // A cost on door_two (400 + 60) makes the 450 detour cheaper ...
  const std::vector<NodeCost> on_d2{{d2, 60, 1}};
  SearchOptions o;
  o.node_costs = on_d2;
  auto r = route(kitchen, bedroom, o);
  ASSERT_TRUE(r);
  EXPECT_EQ(names(*g, r->path), (V{"kitchen", "door_one", "hall", "back_corridor", "bedroom"}));
  EXPECT_EQ(r->cost, 450.0);
  EXPECT_TRUE(r->penalties.empty());
  // ... and one of 40 does not.
  const std::vector<NodeCost> cheap{{d2, 40, 1}};
  o.node_costs = cheap;
  r = route(kitchen, bedroom, o);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->cost, 440.0);
  ASSERT_EQ(r->penalties.size(), 1U);
  // The ends are charged too: a route that starts or ends at a cost pays it.
  const std::vector<NodeCost> ends{{kitchen, 7, 1}, {hall, 3, 2}};
  o.node_costs = ends;
  r = route(kitchen, hall, o);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->cost, 210.0);
  EXPECT_EQ(r->distance, 200.0);
  ASSERT_EQ(r->penalties.size(), 2U);
  EXPECT_EQ(r->penalties[0].node, kitchen);
  EXPECT_EQ(r->penalties[1].node, hall);
}

TEST_F(DoorGraph, TheStartingUnknownDoorIsNotCharged) {
  doors[d1] = DoorState::Unknown;
  auto r = route(d1, bedroom);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->cost, 300.0);
  EXPECT_TRUE(r->penalties.empty());
  r = route(kitchen, hall);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->cost, 300.0);
  ASSERT_EQ(r->penalties.size(), 1U);
  EXPECT_EQ(r->penalties[0].node, d1);
}

TEST_F(DoorGraph, PerQueryOverrides) {
  const std::vector<std::uint32_t> one{d1}, two{d2};
  SearchOptions o;
  o.extra_closed = one;
  EXPECT_FALSE(route(kitchen, hall, o));
  EXPECT_TRUE(route(kitchen, hall));  // nothing persisted

  doors[d1] = DoorState::Closed;
  EXPECT_FALSE(route(kitchen, hall));
  SearchOptions open1;
  open1.extra_open = one;
  auto r = route(kitchen, hall, open1);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->cost, 200.0);

  // Closed wins for a door in both lists.
  SearchOptions both;
  both.extra_open = one;
  both.extra_closed = one;
  EXPECT_FALSE(route(kitchen, hall, both));

  // extra_open makes an unknown door free (no penalty), even when forbidden.
  doors[d1] = DoorState::Open;
  doors[d2] = DoorState::Unknown;
  SearchOptions open2;
  open2.extra_open = two;
  open2.unknown_doors_allowed = false;
  r = route(kitchen, bedroom, open2);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->cost, 400.0);
}

TEST_F(DoorGraph, Reachable) {
  auto all = g->reachable(kitchen, doors, {});
  EXPECT_EQ(names(*g, all),
            (V{"back_corridor", "bedroom", "door_one", "door_two", "hall", "kitchen"}));
  doors[d1] = DoorState::Closed;
  EXPECT_EQ(names(*g, g->reachable(kitchen, doors, {})), (V{"kitchen"}));
  EXPECT_EQ(names(*g, g->reachable(bedroom, doors, {})),
            (V{"back_corridor", "bedroom", "door_two", "hall"}));
  // From a closed door: only itself.
  EXPECT_EQ(names(*g, g->reachable(d1, doors, {})), (V{"door_one"}));
  // Unknown doors count as passable unless forbidden.
  doors[d1] = DoorState::Unknown;
  EXPECT_EQ(g->reachable(kitchen, doors, {}).size(), 6U);
  SearchOptions forbid;
  forbid.unknown_doors_allowed = false;
  EXPECT_EQ(names(*g, g->reachable(kitchen, doors, forbid)), (V{"kitchen"}));
  EXPECT_TRUE(g->reachable(99, doors, {}).empty());
}

TEST_F(DoorGraph, BlockersEmptyWhenRouteExists) {
  auto bl = g->blockers(kitchen, bedroom, doors, {});
  ASSERT_TRUE(bl);
  EXPECT_TRUE(bl->empty());
}

TEST_F(DoorGraph, BlockersSmallestSet) {
  doors[d1] = DoorState::Closed;
  doors[d2] = DoorState::Closed;
  auto bl = g->blockers(kitchen, bedroom, doors, {});
  ASSERT_TRUE(bl);
  // Only door_one is needed: the detour avoids door_two.
  EXPECT_EQ(names(*g, *bl), (V{"door_one"}));

  // Unknown doors are blockers only when forbidden.
  doors[d1] = DoorState::Unknown;
  bl = g->blockers(kitchen, bedroom, doors, {});
  ASSERT_TRUE(bl);
  EXPECT_TRUE(bl->empty());
  SearchOptions forbid;
  forbid.unknown_doors_allowed = false;
  bl = g->blockers(kitchen, bedroom, doors, forbid);
  ASSERT_TRUE(bl);
  EXPECT_EQ(names(*g, *bl), (V{"door_one"}));

  // A forbidden door is never a way through.
  const std::vector<std::uint32_t> never{d1};
  SearchOptions o;
  o.forbidden = never;
  EXPECT_FALSE(g->blockers(kitchen, bedroom, doors, o));
  EXPECT_FALSE(g->route(kitchen, bedroom, std::vector<DoorState>(g->node_count()), o));
}

TEST_F(DoorGraph, BlockersCountTheStartingDoor) {
  doors[d1] = DoorState::Closed;
  auto bl = g->blockers(d1, hall, doors, {});
  ASSERT_TRUE(bl);
  EXPECT_EQ(names(*g, *bl), (V{"door_one"}));
}

TEST(RouteGraph, BlockersPreferFewerDoorsThenCheaperRouteAndSortByName) {
  Builder b;
  auto s = b.add("s");
  auto t = b.add("t");
  // Route 1: s - zz_door - yy_door - t, cost 3 (two closed doors; names
  // deliberately in reverse index order).
  auto zz = b.door("zz_door");
  auto yy = b.door("yy_door");
  b.edge(s, zz, 1);
  b.edge(zz, yy, 1);
  b.edge(yy, t, 1);
  // Route 2: s - m - big_door - t, cost 100 (one closed door).
  auto m = b.add("m");
  auto big = b.door("big_door");
  b.edge(s, m, 50);
  b.edge(m, big, 25);
  b.edge(big, t, 25);
  // Route 3: s - n - cheap_door - t, cost 60 (one closed door).
  auto n = b.add("n");
  auto cheap = b.door("cheap_door");
  b.edge(s, n, 30);
  b.edge(n, cheap, 15);
  b.edge(cheap, t, 15);
  const RouteGraph g = b.build();
  std::vector<DoorState> doors(g.node_count(), DoorState::Open);
  for (auto d : {zz, yy, big, cheap}) doors[d] = DoorState::Closed;

  auto bl = g.blockers(s, t, doors, {});
  ASSERT_TRUE(bl);
  EXPECT_EQ(names(g, *bl), (V{"cheap_door"}));

  const std::vector<std::uint32_t> no_cheap{cheap};
  SearchOptions o;
  o.forbidden = no_cheap;
  bl = g.blockers(s, t, doors, o);
  ASSERT_TRUE(bl);
  EXPECT_EQ(names(g, *bl), (V{"big_door"}));

  const std::vector<std::uint32_t> two{cheap, big};
  o.forbidden = two;
  bl = g.blockers(s, t, doors, o);
  ASSERT_TRUE(bl);
  EXPECT_EQ(names(g, *bl), (V{"yy_door", "zz_door"}));  // sorted by name, not index

  const std::vector<std::uint32_t> all{cheap, big, zz};
  o.forbidden = all;
  EXPECT_FALSE(g.blockers(s, t, doors, o));
  EXPECT_FALSE(g.blockers(s, 99, doors, {}));
}

// --- property test against a reference ---------------------------------

struct RefKey {
  std::uint32_t blocked;
  std::int64_t cost;
  std::uint32_t hops;
  auto operator<=>(const RefKey&) const = default;
};

struct RandomGraph {
  std::vector<NodeSpec> nodes;
  std::vector<ArcSpec> arcs;
  std::vector<DoorState> doors;
};

RandomGraph random_graph(std::uint32_t seed, std::uint32_t n, std::uint32_t extra_edges) {
  std::mt19937 rng(seed);
  RandomGraph rg;
  // Names in an order unrelated to indices.
  std::vector<std::uint32_t> perm(n);
  std::iota(perm.begin(), perm.end(), 0U);
  std::shuffle(perm.begin(), perm.end(), rng);
  std::uniform_int_distribution<int> type_d(0, 9);
  std::uniform_int_distribution<int> state_d(0, 5);
  for (std::uint32_t i = 0; i < n; ++i) {
    const bool door = type_d(rng) < 3;
    rg.nodes.push_back({static_cast<Label>(i + 1), "n" + std::to_string(perm[i]),
                        door ? NodeType::Door : NodeType::Room});
    DoorState st = DoorState::Open;
    if (door) {
      int s = state_d(rng);
      st = s == 0 ? DoorState::Closed : s == 1 ? DoorState::Unknown : DoorState::Open;
    }
    rg.doors.push_back(st);
  }
  // Small integer costs: many equal-cost alternatives, so ties matter.
  std::uniform_int_distribution<int> cost_d(1, 4);
  std::uniform_int_distribution<std::uint32_t> node_d(0, n - 1);
  auto add = [&](std::uint32_t a, std::uint32_t b) {
    const double c = cost_d(rng);
    rg.arcs.push_back({a, b, c, a * 100000ULL + b, b});
    if (type_d(rng) < 8) rg.arcs.push_back({b, a, c, b * 100000ULL + a, a});  // mostly both ways
  };
  for (std::uint32_t i = 1; i < n; ++i) add(i, node_d(rng) % i);  // a spanning tree
  for (std::uint32_t k = 0; k < extra_edges; ++k) {
    auto a = node_d(rng), b = node_d(rng);
    if (a != b) add(a, b);
  }
  return rg;
}

// Bellman-Ford style relaxation to a fixed point on (blocked, cost, hops)
// keys, then predecessors chosen among all optimal ones by name.
struct Reference {
  const RandomGraph& rg;
  bool allow_unknown = true;
  std::int64_t penalty = 3;
  bool count_blocking = false;

  enum class Pass { Free, Penalised, Blocking };
  Pass pass(std::uint32_t v) const {
    if (rg.nodes[v].type != NodeType::Door) return Pass::Free;
    switch (rg.doors[v]) {
      case DoorState::Open: return Pass::Free;
      case DoorState::Unknown: return allow_unknown ? Pass::Penalised : Pass::Blocking;
      case DoorState::Closed: return Pass::Blocking;
    }
    return Pass::Blocking;
  }

  // Cheapest arc per ordered pair (as the graph keeps it).
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::int64_t> cheapest() const {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::int64_t> m;
    for (const auto& a : rg.arcs) {
      auto key = std::pair{a.from, a.to};
      auto c = static_cast<std::int64_t>(a.cost);
      auto it = m.find(key);
      if (it == m.end() || c < it->second) m[key] = c;
    }
    return m;
  }

  std::optional<RefKey> step(const RefKey& ku, std::uint32_t v, std::int64_t c) const {
    Pass p = pass(v);
    if (p == Pass::Blocking && !count_blocking) return std::nullopt;
    return RefKey{ku.blocked + (p == Pass::Blocking ? 1U : 0U),
                  ku.cost + c + (p == Pass::Penalised ? penalty : 0), ku.hops + 1};
  }

  // Returns the path (empty: none).
  std::vector<std::uint32_t> path(std::uint32_t from, std::uint32_t to, RefKey* out_key) const {
    const auto n = rg.nodes.size();
    const auto arcs = cheapest();
    std::vector<std::optional<RefKey>> key(n);
    Pass sp = pass(from);
    if (sp == Pass::Blocking && !count_blocking && from != to) return {};
    key[from] = RefKey{sp == Pass::Blocking && count_blocking ? 1U : 0U, 0, 0};
    for (bool changed = true; changed;) {
      changed = false;
      for (const auto& [uv, c] : arcs) {
        const auto [u, v] = uv;
        if (!key[u] || v == from) continue;
        if (u == to) continue;  // the search stops at the target; never pass through it
        auto kv = step(*key[u], v, c);
        if (kv && (!key[v] || *kv < *key[v])) {
          key[v] = kv;
          changed = true;
        }
      }
    }
    if (!key[to]) return {};
    *out_key = *key[to];
    std::vector<std::uint32_t> p{to};
    for (std::uint32_t v = to; v != from;) {
      std::optional<std::uint32_t> best;
      for (const auto& [uv, c] : arcs) {
        const auto [u, w] = uv;
        if (w != v || !key[u]) continue;
        auto kv = step(*key[u], v, c);
        if (kv && *kv == *key[v] && (!best || rg.nodes[u].name < rg.nodes[*best].name)) best = u;
      }
      if (!best) throw std::logic_error("reference: no predecessor");
      v = *best;
      p.push_back(v);
    }
    std::reverse(p.begin(), p.end());
    return p;
  }

  std::set<std::uint32_t> reachable(std::uint32_t from) const {
    std::set<std::uint32_t> seen{from};
    Pass sp = pass(from);
    if (sp == Pass::Blocking) return seen;
    std::vector<std::uint32_t> stack{from};
    while (!stack.empty()) {
      auto u = stack.back();
      stack.pop_back();
      for (const auto& a : rg.arcs)
        if (a.from == u && !seen.contains(a.to) && pass(a.to) != Pass::Blocking) {
          seen.insert(a.to);
          stack.push_back(a.to);
        }
    }
    return seen;
  }
};

TEST(RouteGraphProperty, MatchesReferenceOnRandomGraphs) {
  int routes_found = 0, no_route = 0, blocked_cases = 0;
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    const RandomGraph rg = random_graph(seed, 200, 150);
    const RouteGraph g(rg.nodes, rg.arcs);
    ASSERT_TRUE(g.integral_costs());
    std::mt19937 rng(seed * 977);
    std::uniform_int_distribution<std::uint32_t> node_d(0, 199);
    for (bool allow : {true, false}) {
      Reference ref{rg, allow, 3, false};
      SearchOptions opt;
      opt.unknown_doors_allowed = allow;
      opt.unknown_door_penalty = 3;
      for (int q = 0; q < 15; ++q) {
        const auto from = node_d(rng), to = node_d(rng);
        RefKey rk{};
        const auto want = ref.path(from, to, &rk);
        const auto got = g.route(from, to, rg.doors, opt);
        SCOPED_TRACE("seed " + std::to_string(seed) + " " + rg.nodes[from].name + " -> " +
                     rg.nodes[to].name + (allow ? " allow" : " forbid"));
        if (want.empty()) {
          EXPECT_FALSE(got);
          ++no_route;
        } else {
          ++routes_found;
          ASSERT_TRUE(got);
          EXPECT_EQ(got->cost, static_cast<double>(rk.cost));
          EXPECT_EQ(got->path.size(), rk.hops + 1);
          EXPECT_EQ(names(g, got->path), names(g, want));
          // Labels: one per step, those of the arc taken.
          ASSERT_EQ(got->directions.size(), got->path.size() - 1);
          ASSERT_EQ(got->actions.size(), got->path.size() - 1);
          for (std::size_t i = 0; i + 1 < got->path.size(); ++i) {
            EXPECT_EQ(got->directions[i], got->path[i] * 100000ULL + got->path[i + 1]);
            EXPECT_EQ(got->actions[i], got->path[i + 1]);
          }
        }

        // Blockers: the smallest number of blocking doors on any route.
        Reference bref{rg, allow, 3, true};
        RefKey bk{};
        const auto bpath = bref.path(from, to, &bk);
        const auto bl = g.blockers(from, to, rg.doors, opt);
        if (bpath.empty()) {
          EXPECT_FALSE(bl);
        } else {
          ASSERT_TRUE(bl);
          EXPECT_EQ(bl->size(), bk.blocked);
          EXPECT_TRUE(std::is_sorted(bl->begin(), bl->end(), [&](auto a, auto b) {
            return g.node(a).name < g.node(b).name;
          }));
          if (bk.blocked > 0) ++blocked_cases;
          // Opening them gives a route.
          SearchOptions open = opt;
          open.extra_open = *bl;
          EXPECT_TRUE(g.route(from, to, rg.doors, open) || from == to);
        }

        // Reachable agrees with a plain graph search.
        const auto reach = g.reachable(from, rg.doors, opt);
        const auto want_reach = ref.reachable(from);
        EXPECT_EQ(std::set<std::uint32_t>(reach.begin(), reach.end()), want_reach);
        EXPECT_EQ(reach.size(), want_reach.size());  // no duplicates
        EXPECT_TRUE(std::is_sorted(reach.begin(), reach.end(), [&](auto a, auto b) {
          return g.node(a).name < g.node(b).name;
        }));
        EXPECT_EQ(std::find(reach.begin(), reach.end(), to) != reach.end(), got.has_value())
            << "reachable() and route() disagree";
      }
    }
  }
  // The random graphs must exercise all the cases.
  EXPECT_GT(routes_found, 50);
  EXPECT_GT(no_route, 5);
  EXPECT_GT(blocked_cases, 5);
}

TEST(RouteGraphProperty, ShuffledArcsGiveTheSameRoutes) {
  RandomGraph rg = random_graph(99, 200, 200);
  const RouteGraph g1(rg.nodes, rg.arcs);
  std::mt19937 rng(5);
  std::shuffle(rg.arcs.begin(), rg.arcs.end(), rng);
  const RouteGraph g2(rg.nodes, rg.arcs);
  std::uniform_int_distribution<std::uint32_t> node_d(0, 199);
  int compared = 0;
  for (int q = 0; q < 200; ++q) {
    const auto from = node_d(rng), to = node_d(rng);
    auto r1 = g1.route(from, to, rg.doors, {});
    auto r2 = g2.route(from, to, rg.doors, {});
    ASSERT_EQ(r1.has_value(), r2.has_value());
    if (!r1) continue;
    ++compared;
    EXPECT_EQ(r1->path, r2->path);
    EXPECT_EQ(r1->directions, r2->directions);
    EXPECT_EQ(r1->cost, r2->cost);
  }
  EXPECT_GT(compared, 50);
}

// Searches share one built graph; each thread has its own scratch space.
TEST(RouteGraphProperty, ConcurrentSearchesAgree) {
  const RandomGraph rg = random_graph(42, 200, 150);
  const RouteGraph g(rg.nodes, rg.arcs);
  std::vector<std::tuple<std::uint32_t, std::uint32_t, std::optional<RouteResult>>> expected;
  std::mt19937 rng(1);
  std::uniform_int_distribution<std::uint32_t> node_d(0, 199);
  for (int q = 0; q < 100; ++q) {
    auto f = node_d(rng), t = node_d(rng);
    expected.emplace_back(f, t, g.route(f, t, rg.doors, {}));
  }
  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k)
    threads.emplace_back([&, k] {
      for (int rep = 0; rep < 20; ++rep)
        for (const auto& [f, t, want] : expected) {
          auto got = g.route(f, t, rg.doors, {});
          // Interleave another kind of search on this thread's scratch.
          (void)g.reachable(t, rg.doors, {});
          if (got.has_value() != want.has_value() ||
              (got && (got->path != want->path || got->cost != want->cost)))
            ++mismatches[static_cast<std::size_t>(k)];
        }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(mismatches, (std::vector<int>{0, 0, 0, 0}));
}

// A thread that searches a big graph and then a small one (and back) must
// not be confused by the scratch space left by the other.
TEST(RouteGraphProperty, ScratchIsSharedSafelyBetweenGraphsOfDifferentSizes) {
  const RandomGraph big_rg = random_graph(3, 200, 100);
  const RouteGraph big(big_rg.nodes, big_rg.arcs);
  Builder b;
  b.add("a");
  b.add("b");
  b.add("c");
  b.edge("a", "b", 1);
  const RouteGraph small = b.build();
  for (int i = 0; i < 50; ++i) {
    (void)big.reachable(static_cast<std::uint32_t>(i), big_rg.doors, {});
    EXPECT_TRUE(small.route(0, 1, {}, {}));
    EXPECT_FALSE(small.route(0, 2, {}, {}));
    EXPECT_EQ(small.reachable(0, {}, {}).size(), 2U);
  }
}

}  // namespace
}  // namespace hestia::kb
