// Deterministic generator of house-like route graphs for the benchmarks.
//
// Contract
// - generate_house(n, seed) gives exactly n nodes (n >= 16) and is a pure
//   function of (n, seed): the same arguments give the same house, names,
//   costs and closed doors on every machine (own PRNG, no <random>
//   distributions, whose output is implementation-defined).
// - Layout: a grid of `cross` junctions (rows x cols, at least 2 x 2, so
//   there are cycles and alternative routes). Each pair of neighbouring
//   junctions is joined by a corridor segment
//     cross -> door -> interior ... interior -> door -> cross
//   (Table 4.1: cross-door fc, door-interior cd, interior-interior fc).
//   Rooms hang off corridor interiors through their own door
//   (interior -> door -> room, cd/cd). No step is ND: there are no
//   room-cross, interior-cross or room-... steps the rules would refuse.
// - Headings: east along a row, south along a column (rows grow
//   southwards); rooms sit north/south of east-west corridors and
//   east/west of north-south ones. Costs are integers in [60, 140].
// - About 10% of the doors (rounded, at least one) are closed.
// - pairs: up to 8 (From, To) room pairs, far apart (rooms nearest to
//   opposite corners of the grid), each with a route under the closed
//   doors. toggle_door: an open door that lies on no route between other
//   nodes (the door of a room in no pair) when there is one, else an open
//   door whose closing leaves every pair connected.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace hestia::bench {

enum class Kind : std::uint8_t { Room, Door, Interior, Cross };
enum class Heading : std::uint8_t { North, South, East, West };

const char* kind_name(Kind k);
const char* heading_name(Heading h);
Heading reverse(Heading h);
// Table 4.1: false for the ND steps (room-cross, cross-interior, both ways).
bool step_allowed(Kind from, Kind to);

struct Node {
  std::string name;
  Kind kind;
  double x = 0, y = 0;  // position in junction units, for choosing far-apart pairs
};

struct Connection {
  std::uint32_t from;
  std::uint32_t to;
  Heading heading;  // from -> to
  int cost;
};

struct House {
  std::size_t rows = 0, cols = 0;  // junction grid
  std::vector<Node> nodes;
  std::vector<Connection> connections;
  std::vector<std::uint32_t> closed;  // doors closed at start, ascending
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  std::uint32_t toggle_door = 0;

  std::size_t count(Kind k) const;
  bool is_closed(std::uint32_t node) const;
};

constexpr std::uint64_t kDefaultSeed = 0x5eed'4e57'1a2bULL;

// Throws std::invalid_argument for n < 16, std::logic_error if the house
// ends up with no connected pair of rooms (a generator bug).
House generate_house(std::size_t n, std::uint64_t seed = kDefaultSeed);

// The house as a caretaker facts file (room/1, door/1, interior/1,
// cross/1, connection/4, closed/1).
std::string facts_text(const House& h);
void write_facts(const House& h, const std::filesystem::path& file);

}  // namespace hestia::bench
