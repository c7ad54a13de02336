// Hazard shapes as terms, text and JSON: see hazard_shapes.hpp.
#include "hazard_shapes.hpp"

#include <cmath>
#include <exception>
#include <sstream>

namespace hestia::controller {

using kb::Value;

json shape_json(const Value& s) {
  auto num = [](const Value& v) { return v.as_double(); };
  try {
    if (s.kind() == Value::Kind::Compound) {
      const auto& a = s.args();
      if (s.functor() == "box" && a.size() == 7)
        return {{"shape", "box"},
                {"center", {num(a[0]), num(a[1]), num(a[2])}},
                {"size", {num(a[3]), num(a[4]), num(a[5])}},
                {"yaw", num(a[6])}};
      if (s.functor() == "sphere" && a.size() == 4)
        return {{"shape", "sphere"}, {"center", {num(a[0]), num(a[1]), num(a[2])}}, {"radius", num(a[3])}};
      if (s.functor() == "circle" && a.size() == 3)
        return {{"shape", "circle"}, {"center", {num(a[0]), num(a[1])}}, {"radius", num(a[2])}};
      if (s.functor() == "polygon" && a.size() == 1) {
        json pts = json::array();
        for (const Value& p : a[0].as_list()) pts.push_back({num(p.args().at(0)), num(p.args().at(1))});
        return {{"shape", "polygon"}, {"points", pts}};
      }
    }
  } catch (const std::exception&) {
  }
  return {{"shape", "other"}, {"term", s.to_prolog()}};
}

std::optional<Value> parse_shape(kb::Engine& e, const std::string& text) {
  try {
    if (auto s = e.first("catch(term_string(S, T), _, fail), ground(S)", {{"T", Value::string(text)}}))
      return (*s)["S"];
  } catch (const kb::Error&) {
  }
  return std::nullopt;
}


}  // namespace hestia::controller
