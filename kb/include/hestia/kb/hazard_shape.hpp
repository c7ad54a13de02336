// A hazard's shape: the one C++ type for the zone a hazard keeps the robot
// out of, with its conversions to and from the rules' Prolog term
// (kb::Value). The JSON conversion is in hazard_shape_json.hpp.
//
// Contract
// - Units and frame: metres and radians, in the house's map frame (x, y on
//   the floor plane, z up). Every number is finite.
// - The shapes are the ones the rules accept (hazards:hazard_shape/1):
//     Circle   circle(X, Y, R)                     a disc on the floor, R > 0
//     Polygon  polygon([point(X, Y), ...])         at least three corners
//     Box      box(Cx, Cy, Cz, Sx, Sy, Sz, Yaw)    perception's obstacles:
//              an oriented box centred on (Cx, Cy, Cz), Sx long along Yaw
//              (radians, counter-clockwise from +x), Sy across it, Sz high;
//              every size > 0
//     Sphere   sphere(Cx, Cy, Cz, R)               perception's superficial
//              objects (a knife), R > 0
// - shape_problem() says what makes a shape invalid (nullopt if none);
//   shape_from_term() throws ShapeError for a term that is not a valid
//   shape, naming the term and what is wrong. Both are pure functions, safe
//   from any thread.
#pragma once

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "hestia/kb/value.hpp"

namespace hestia::kb {

namespace hazard {
struct Circle {
  double x = 0, y = 0, radius = 0;
  friend bool operator==(const Circle&, const Circle&) = default;
};
struct Polygon {
  std::vector<std::array<double, 2>> points;  // x, y of each corner, in order
  friend bool operator==(const Polygon&, const Polygon&) = default;
};
struct Box {
  std::array<double, 3> center{};
  std::array<double, 3> size{};
  double yaw = 0;
  friend bool operator==(const Box&, const Box&) = default;
};
struct Sphere {
  std::array<double, 3> center{};
  double radius = 0;
  friend bool operator==(const Sphere&, const Sphere&) = default;
};
}  // namespace hazard

using HazardShape = std::variant<hazard::Circle, hazard::Polygon, hazard::Box, hazard::Sphere>;

// A shape (term or JSON) that is not a valid hazard shape.
class ShapeError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// "circle", "polygon", "box" or "sphere".
const char* shape_name(const HazardShape& shape);

// What makes the shape invalid (a size <= 0, a number that is not finite,
// fewer than three corners), or nullopt if it is valid.
std::optional<std::string> shape_problem(const HazardShape& shape);

// The rules' term for the shape, e.g. box(1.0, 2.0, 0.3, 0.5, 0.4, 0.6, 0.0)
// (numbers as floats).
Value to_term(const HazardShape& shape);

// The shape of a term hazards:hazard_shape/1 accepts (integers convert).
// Throws ShapeError otherwise.
HazardShape shape_from_term(const Value& term);

}  // namespace hestia::kb
