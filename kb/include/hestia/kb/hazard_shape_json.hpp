// The one JSON form of a hazard's shape (hazard_shape.hpp), used by the
// state store and by every command that prints a hazard:
//   {"shape":"circle","center":[x,y],"radius":r}
//   {"shape":"polygon","points":[[x,y],...]}
//   {"shape":"box","center":[x,y,z],"size":[sx,sy,sz],"yaw":yaw}
//   {"shape":"sphere","center":[x,y,z],"radius":r}
// Metres and radians, map frame.
//
// Header-only over nlohmann-json (Debian's nlohmann-json3-dev), so that
// hestia::kb itself does not expose the library: whoever includes this
// header links nlohmann_json::nlohmann_json. Works with nlohmann::json and
// nlohmann::ordered_json alike.
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

#include "hestia/kb/hazard_shape.hpp"

namespace hestia::kb {

// The shape's fields, merged into an object with update() to make a whole
// hazard's JSON.
template <class Json = nlohmann::json>
Json shape_to_json(const HazardShape& shape) {
  return std::visit(
      [](const auto& s) -> Json {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, hazard::Circle>) {
          return {{"shape", "circle"}, {"center", {s.x, s.y}}, {"radius", s.radius}};
        } else if constexpr (std::is_same_v<T, hazard::Polygon>) {
          Json pts = Json::array();
          for (const auto& p : s.points) pts.push_back({p[0], p[1]});
          return {{"shape", "polygon"}, {"points", pts}};
        } else if constexpr (std::is_same_v<T, hazard::Box>) {
          return {{"shape", "box"}, {"center", s.center}, {"size", s.size}, {"yaw", s.yaw}};
        } else {
          return {{"shape", "sphere"}, {"center", s.center}, {"radius", s.radius}};
        }
      },
      shape);
}

namespace detail {
template <class Json>
double json_number(const Json& j, const char* field) {
  if (!j.is_number())
    throw ShapeError("hazard shape: \"" + std::string(field) + "\" must be a number (metres or radians), not " +
                     j.dump());
  return j.template get<double>();
}

template <std::size_t N, class Json>
std::array<double, N> json_numbers(const Json& j, const char* field) {
  if (!j.is_array() || j.size() != N)
    throw ShapeError("hazard shape: \"" + std::string(field) + "\" must be a list of " + std::to_string(N) +
                     " numbers, not " + j.dump());
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = json_number(j[i], field);
  return out;
}

template <class Json>
const Json& json_field(const Json& j, const char* field) {
  auto it = j.find(field);
  if (it == j.end()) throw ShapeError("hazard shape " + j.dump() + ": \"" + field + "\" is missing");
  return *it;
}
}  // namespace detail

// Reads the fields shape_to_json() writes (other fields are ignored) and
// checks the shape (shape_problem()). Throws ShapeError naming what is
// wrong.
template <class Json>
HazardShape shape_from_json(const Json& j) {
  using detail::json_field;
  using detail::json_number;
  using detail::json_numbers;
  if (!j.is_object()) throw ShapeError("hazard shape: expected a JSON object, not " + j.dump());
  const Json& kind = json_field(j, "shape");
  const std::string name = kind.is_string() ? kind.template get<std::string>() : kind.dump();
  HazardShape out;
  if (name == "circle") {
    const auto c = json_numbers<2>(json_field(j, "center"), "center");
    out = hazard::Circle{c[0], c[1], json_number(json_field(j, "radius"), "radius")};
  } else if (name == "polygon") {
    const Json& pts = json_field(j, "points");
    if (!pts.is_array()) throw ShapeError("hazard shape: \"points\" must be a list of [x, y], not " + pts.dump());
    hazard::Polygon p;
    for (const auto& pt : pts) p.points.push_back(json_numbers<2>(pt, "points"));
    out = std::move(p);
  } else if (name == "box") {
    out = hazard::Box{json_numbers<3>(json_field(j, "center"), "center"), json_numbers<3>(json_field(j, "size"), "size"),
                      json_number(json_field(j, "yaw"), "yaw")};
  } else if (name == "sphere") {
    out = hazard::Sphere{json_numbers<3>(json_field(j, "center"), "center"),
                         json_number(json_field(j, "radius"), "radius")};
  } else {
    throw ShapeError("hazard shape: \"shape\" is " + kind.dump() + "; expected circle, polygon, box or sphere");
  }
  if (auto problem = shape_problem(out)) throw ShapeError("hazard shape " + j.dump() + ": " + *problem);
  return out;
}

}  // namespace hestia::kb
