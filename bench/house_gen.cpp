#include "house_gen.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace hestia::bench {
namespace {

// splitmix64: tiny, fast and the same everywhere.
struct Rng {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::uint64_t below(std::uint64_t n) { return next() % n; }
};

struct Plan {
  std::size_t rows, cols, interiors;  // interiors per corridor segment
};

std::size_t segment_count(std::size_t rows, std::size_t cols) {
  return rows * (cols - 1) + cols * (rows - 1);
}

std::size_t base_nodes(const Plan& p) {
  return p.rows * p.cols + segment_count(p.rows, p.cols) * (p.interiors + 2);
}

// About 12 nodes per junction: two corridor segments of two interiors and
// two doors each, and a room or so per segment. Small houses fall back to
// one interior per segment, then to a smaller grid.
Plan plan_for(std::size_t n) {
  const std::size_t k = std::max<std::size_t>(4, n / 12);
  std::size_t rows = std::max<std::size_t>(2, static_cast<std::size_t>(std::sqrt(static_cast<double>(k))));
  std::size_t cols = std::max<std::size_t>(2, k / rows);
  while (true) {
    const std::size_t s = segment_count(rows, cols);
    Plan two{rows, cols, 2};
    if (base_nodes(two) + 2 * s <= n) return two;  // at least one room per segment
    Plan one{rows, cols, 1};
    if (base_nodes(one) <= n) return one;
    if (cols > rows && cols > 2)
      --cols;
    else if (rows > 2)
      --rows;
    else
      throw std::invalid_argument("a generated house needs at least 16 nodes");
  }
}

double dist2(const Node& n, double x, double y) {
  return (n.x - x) * (n.x - x) + (n.y - y) * (n.y - y);
}

}  // namespace

const char* kind_name(Kind k) {
  switch (k) {
    case Kind::Room: return "room";
    case Kind::Door: return "door";
    case Kind::Interior: return "interior";
    case Kind::Cross: return "cross";
  }
  return "?";
}

const char* heading_name(Heading h) {
  switch (h) {
    case Heading::North: return "north";
    case Heading::South: return "south";
    case Heading::East: return "east";
    case Heading::West: return "west";
  }
  return "?";
}

Heading reverse(Heading h) {
  switch (h) {
    case Heading::North: return Heading::South;
    case Heading::South: return Heading::North;
    case Heading::East: return Heading::West;
    case Heading::West: return Heading::East;
  }
  return h;
}

bool step_allowed(Kind from, Kind to) {
  auto nd = [](Kind a, Kind b) {
    return (a == Kind::Room && b == Kind::Cross) || (a == Kind::Cross && b == Kind::Interior);
  };
  return !nd(from, to) && !nd(to, from);
}

std::size_t House::count(Kind k) const {
  return static_cast<std::size_t>(
      std::count_if(nodes.begin(), nodes.end(), [k](const Node& n) { return n.kind == k; }));
}

bool House::is_closed(std::uint32_t node) const {
  return std::binary_search(closed.begin(), closed.end(), node);
}

House generate_house(std::size_t n, std::uint64_t seed) {
  if (n < 16) throw std::invalid_argument("a generated house needs at least 16 nodes");
  const Plan plan = plan_for(n);
  const std::size_t base = base_nodes(plan);
  const std::size_t odd = (n - base) % 2;  // one corridor gets one more interior
  const std::size_t room_count = (n - base - odd) / 2;

  House h;
  h.rows = plan.rows;
  h.cols = plan.cols;
  h.nodes.reserve(n);
  Rng rng{seed};
  std::size_t doors = 0, interiors = 0, rooms = 0;
  auto add = [&](Kind k, double x, double y, std::string name) {
    h.nodes.push_back({std::move(name), k, x, y});
    return static_cast<std::uint32_t>(h.nodes.size() - 1);
  };
  auto add_door = [&](double x, double y) { return add(Kind::Door, x, y, "door_" + std::to_string(++doors)); };
  auto connect = [&](std::uint32_t a, std::uint32_t b, Heading hd) {
    h.connections.push_back({a, b, hd, 60 + static_cast<int>(rng.below(81))});
  };

  std::vector<std::uint32_t> junction(plan.rows * plan.cols);
  for (std::size_t r = 0; r < plan.rows; ++r)
    for (std::size_t c = 0; c < plan.cols; ++c)
      junction[r * plan.cols + c] =
          add(Kind::Cross, static_cast<double>(c), static_cast<double>(r),
              "cross_" + std::to_string(r) + "_" + std::to_string(c));

  struct Segment {
    std::vector<std::uint32_t> interiors;
    bool east_west;
  };
  std::vector<Segment> segments;
  auto make_segment = [&](std::uint32_t a, std::uint32_t b, Heading hd) {
    const std::size_t len = plan.interiors + (segments.empty() ? odd : 0);
    const Node& na = h.nodes[a];
    const double dx = (h.nodes[b].x - na.x) / static_cast<double>(len + 3);
    const double dy = (h.nodes[b].y - na.y) / static_cast<double>(len + 3);
    const double x0 = na.x, y0 = na.y;
    Segment seg{{}, hd == Heading::East};
    std::uint32_t prev = add_door(x0 + dx, y0 + dy);
    connect(a, prev, hd);
    for (std::size_t i = 0; i < len; ++i) {
      const double t = static_cast<double>(i + 2);
      std::uint32_t it = add(Kind::Interior, x0 + t * dx, y0 + t * dy,
                             "interior_" + std::to_string(++interiors));
      connect(prev, it, hd);
      seg.interiors.push_back(it);
      prev = it;
    }
    const double t = static_cast<double>(len + 2);
    std::uint32_t last = add_door(x0 + t * dx, y0 + t * dy);
    connect(prev, last, hd);
    connect(last, b, hd);
    segments.push_back(std::move(seg));
  };
  for (std::size_t r = 0; r < plan.rows; ++r)
    for (std::size_t c = 0; c < plan.cols; ++c) {
      if (c + 1 < plan.cols) make_segment(junction[r * plan.cols + c], junction[r * plan.cols + c + 1], Heading::East);
      if (r + 1 < plan.rows) make_segment(junction[r * plan.cols + c], junction[(r + 1) * plan.cols + c], Heading::South);
    }

  std::vector<std::uint32_t> room_door(n, 0);
  std::vector<std::uint32_t> room_nodes;
  for (std::size_t k = 0; k < room_count; ++k) {
    const Segment& seg = segments[k % segments.size()];
    const std::uint32_t at = seg.interiors[rng.below(seg.interiors.size())];
    const bool first_side = ((k / segments.size()) % 2) == 0;
    const Heading hd = seg.east_west ? (first_side ? Heading::North : Heading::South)
                                     : (first_side ? Heading::West : Heading::East);
    const double ox = hd == Heading::East ? 0.1 : hd == Heading::West ? -0.1 : 0.0;
    const double oy = hd == Heading::South ? 0.1 : hd == Heading::North ? -0.1 : 0.0;
    const Node& ni = h.nodes[at];
    const double x = ni.x, y = ni.y;
    std::uint32_t d = add_door(x + ox, y + oy);
    std::uint32_t room = add(Kind::Room, x + 2 * ox, y + 2 * oy, "room_" + std::to_string(++rooms));
    connect(at, d, hd);
    connect(d, room, hd);
    room_door[room] = d;
    room_nodes.push_back(room);
  }
  if (h.nodes.size() != n) throw std::logic_error("house generator: wrong node count");

  // Close ~10% of the doors.
  std::vector<std::uint32_t> all_doors;
  for (std::uint32_t i = 0; i < h.nodes.size(); ++i)
    if (h.nodes[i].kind == Kind::Door) all_doors.push_back(i);
  const std::size_t to_close =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(0.1 * static_cast<double>(all_doors.size()))));
  for (std::size_t i = 0; i < to_close; ++i)
    std::swap(all_doors[i], all_doors[i + rng.below(all_doors.size() - i)]);
  h.closed.assign(all_doors.begin(), all_doors.begin() + static_cast<std::ptrdiff_t>(to_close));
  std::sort(h.closed.begin(), h.closed.end());

  // Connected components under the closed doors (the steps are symmetric).
  for (const auto& c : h.connections)
    if (!step_allowed(h.nodes[c.from].kind, h.nodes[c.to].kind))
      throw std::logic_error("house generator: an ND step");
  std::vector<std::vector<std::uint32_t>> adj(n);
  for (const auto& c : h.connections)
    if (!h.is_closed(c.from) && !h.is_closed(c.to)) {
      adj[c.from].push_back(c.to);
      adj[c.to].push_back(c.from);
    }
  std::vector<std::uint32_t> comp(n, UINT32_MAX);
  std::vector<std::size_t> comp_rooms;
  for (std::uint32_t s = 0; s < n; ++s) {
    if (comp[s] != UINT32_MAX || h.is_closed(s)) continue;
    const auto id = static_cast<std::uint32_t>(comp_rooms.size());
    comp_rooms.push_back(0);
    std::vector<std::uint32_t> stack{s};
    comp[s] = id;
    while (!stack.empty()) {
      std::uint32_t u = stack.back();
      stack.pop_back();
      if (h.nodes[u].kind == Kind::Room) ++comp_rooms[id];
      for (std::uint32_t v : adj[u])
        if (comp[v] == UINT32_MAX) {
          comp[v] = id;
          stack.push_back(v);
        }
    }
  }
  const auto main_comp = static_cast<std::uint32_t>(
      std::max_element(comp_rooms.begin(), comp_rooms.end()) - comp_rooms.begin());
  std::vector<std::uint32_t> candidates;
  for (std::uint32_t r : room_nodes)
    if (comp[r] == main_comp) candidates.push_back(r);
  if (candidates.size() < 2) throw std::logic_error("house generator: no connected pair of rooms");

  // Far-apart pairs: rooms nearest to opposite corners of the grid.
  const double right = static_cast<double>(plan.cols - 1), bottom = static_cast<double>(plan.rows - 1);
  const std::array<std::array<double, 4>, 2> diagonals{{{0, 0, right, bottom}, {right, 0, 0, bottom}}};
  std::array<std::array<std::vector<std::uint32_t>, 2>, 2> near;
  for (std::size_t d = 0; d < 2; ++d)
    for (std::size_t end = 0; end < 2; ++end) {
      auto& v = near[d][end];
      v = candidates;
      const double cx = diagonals[d][2 * end], cy = diagonals[d][2 * end + 1];
      std::stable_sort(v.begin(), v.end(), [&](std::uint32_t a, std::uint32_t b) {
        return dist2(h.nodes[a], cx, cy) < dist2(h.nodes[b], cx, cy);
      });
    }
  for (std::size_t i = 0; i < 4 && i < candidates.size(); ++i)
    for (std::size_t d = 0; d < 2; ++d) {
      std::uint32_t a = near[d][0][i], b = near[d][1][i];
      if (i % 2 == 1) std::swap(a, b);
      const auto p = std::make_pair(a, b);
      if (a != b && std::find(h.pairs.begin(), h.pairs.end(), p) == h.pairs.end()) h.pairs.push_back(p);
    }
  if (h.pairs.empty()) h.pairs.emplace_back(candidates[0], candidates[1]);

  // A door whose state does not change any pair's route: the door of a
  // reachable room that is in no pair. Failing that (tiny houses), an open
  // door that leaves every pair connected when closed.
  auto in_pair = [&](std::uint32_t v) {
    return std::any_of(h.pairs.begin(), h.pairs.end(),
                       [v](const auto& p) { return p.first == v || p.second == v; });
  };
  h.toggle_door = UINT32_MAX;
  for (std::uint32_t r : candidates)
    if (!in_pair(r)) {
      h.toggle_door = room_door[r];
      break;
    }
  for (std::uint32_t d = 0; d < n && h.toggle_door == UINT32_MAX; ++d) {
    if (h.nodes[d].kind != Kind::Door || h.is_closed(d)) continue;
    std::vector<char> seen(n, 0);
    std::vector<std::uint32_t> stack{h.pairs[0].first};
    seen[h.pairs[0].first] = 1;
    while (!stack.empty()) {
      std::uint32_t u = stack.back();
      stack.pop_back();
      for (std::uint32_t v : adj[u])
        if (!seen[v] && v != d) {
          seen[v] = 1;
          stack.push_back(v);
        }
    }
    if (std::all_of(h.pairs.begin(), h.pairs.end(),
                    [&](const auto& p) { return seen[p.first] && seen[p.second]; }))
      h.toggle_door = d;
  }
  if (h.toggle_door == UINT32_MAX) throw std::logic_error("house generator: no door to toggle");
  return h;
}

namespace {

std::string header(const House& h) {
  return "% Generated by hestia bench/house_gen.cpp: " + std::to_string(h.nodes.size()) + " nodes, " +
         std::to_string(h.rows) + " x " + std::to_string(h.cols) + " junction grid, " +
         std::to_string(h.closed.size()) + " closed doors.\n";
}

// One fact per line, each ending in a newline.
std::vector<std::string> fact_lines(const House& h) {
  std::vector<std::string> out;
  out.reserve(h.nodes.size() + h.connections.size() + h.closed.size());
  for (Kind k : {Kind::Room, Kind::Door, Kind::Interior, Kind::Cross})
    for (const Node& n : h.nodes)
      if (n.kind == k) out.push_back(std::string(kind_name(k)) + "(" + n.name + ").\n");
  for (const Connection& c : h.connections)
    out.push_back("connection(" + h.nodes[c.from].name + ", " + h.nodes[c.to].name + ", " +
                  heading_name(c.heading) + ", " + std::to_string(c.cost) + ").\n");
  for (std::uint32_t d : h.closed) out.push_back("closed(" + h.nodes[d].name + ").\n");
  return out;
}

void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream f(file, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("cannot write " + file.string());
  f.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!f) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace

std::string facts_text(const House& h) {
  std::string out = header(h);
  for (const std::string& line : fact_lines(h)) out += line;
  return out;
}

void write_facts(const House& h, const std::filesystem::path& file) { write_text(file, facts_text(h)); }

}  // namespace hestia::bench
