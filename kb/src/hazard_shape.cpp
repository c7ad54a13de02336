#include "hestia/kb/hazard_shape.hpp"

#include <cmath>

namespace hestia::kb {

namespace {

bool finite(std::initializer_list<double> xs) {
  for (double x : xs)
    if (!std::isfinite(x)) return false;
  return true;
}

double number_arg(const Value& term, const Value& v) {
  if (!v.is_number())
    throw ShapeError("hazard shape " + term.to_prolog() + ": " + v.to_prolog() +
                     " is not a number (metres or radians)");
  return v.as_double();
}

}  // namespace

const char* shape_name(const HazardShape& shape) {
  static constexpr const char* kNames[] = {"circle", "polygon", "box", "sphere"};
  return kNames[shape.index()];
}

std::optional<std::string> shape_problem(const HazardShape& shape) {
  return std::visit(
      [](const auto& s) -> std::optional<std::string> {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, hazard::Circle>) {
          if (!finite({s.x, s.y, s.radius})) return "a number is not finite";
          if (!(s.radius > 0)) return "the radius must be > 0 metres";
        } else if constexpr (std::is_same_v<T, hazard::Polygon>) {
          if (s.points.size() < 3)
            return "a polygon needs at least three corners, not " + std::to_string(s.points.size());
          for (const auto& p : s.points)
            if (!finite({p[0], p[1]})) return "a corner is not finite";
        } else if constexpr (std::is_same_v<T, hazard::Box>) {
          if (!finite({s.center[0], s.center[1], s.center[2], s.size[0], s.size[1], s.size[2], s.yaw}))
            return "a number is not finite";
          if (!(s.size[0] > 0 && s.size[1] > 0 && s.size[2] > 0)) return "every size must be > 0 metres";
        } else {
          if (!finite({s.center[0], s.center[1], s.center[2], s.radius})) return "a number is not finite";
          if (!(s.radius > 0)) return "the radius must be > 0 metres";
        }
        return std::nullopt;
      },
      shape);
}

Value to_term(const HazardShape& shape) {
  return std::visit(
      [](const auto& s) -> Value {
        using T = std::decay_t<decltype(s)>;
        auto r = [](double v) { return Value::real(v); };
        if constexpr (std::is_same_v<T, hazard::Circle>) {
          return Value::compound("circle", {r(s.x), r(s.y), r(s.radius)});
        } else if constexpr (std::is_same_v<T, hazard::Polygon>) {
          std::vector<Value> pts;
          for (const auto& p : s.points) pts.push_back(Value::compound("point", {r(p[0]), r(p[1])}));
          return Value::compound("polygon", {Value::list(std::move(pts))});
        } else if constexpr (std::is_same_v<T, hazard::Box>) {
          return Value::compound("box", {r(s.center[0]), r(s.center[1]), r(s.center[2]), r(s.size[0]),
                                         r(s.size[1]), r(s.size[2]), r(s.yaw)});
        } else {
          return Value::compound("sphere", {r(s.center[0]), r(s.center[1]), r(s.center[2]), r(s.radius)});
        }
      },
      shape);
}

HazardShape shape_from_term(const Value& t) {
  HazardShape out;
  const bool compound = t.kind() == Value::Kind::Compound;
  const std::size_t n = compound ? t.args().size() : 0;
  auto num = [&](std::size_t i) { return number_arg(t, t.args()[i]); };
  if (compound && t.functor() == "circle" && n == 3) {
    out = hazard::Circle{num(0), num(1), num(2)};
  } else if (compound && t.functor() == "polygon" && n == 1 && t.args()[0].is_list()) {
    hazard::Polygon p;
    for (const Value& pt : t.args()[0].as_list()) {
      if (pt.kind() != Value::Kind::Compound || pt.functor() != "point" || pt.args().size() != 2)
        throw ShapeError("hazard shape " + t.to_prolog() + ": a corner " + pt.to_prolog() +
                         " is not point(X, Y)");
      p.points.push_back({number_arg(t, pt.args()[0]), number_arg(t, pt.args()[1])});
    }
    out = std::move(p);
  } else if (compound && t.functor() == "box" && n == 7) {
    out = hazard::Box{{num(0), num(1), num(2)}, {num(3), num(4), num(5)}, num(6)};
  } else if (compound && t.functor() == "sphere" && n == 4) {
    out = hazard::Sphere{{num(0), num(1), num(2)}, num(3)};
  } else {
    throw ShapeError("hazard shape " + t.to_prolog() +
                     " is not circle(X, Y, R), polygon([point(X, Y), ...]), box(Cx, Cy, Cz, Sx, Sy, Sz, Yaw) or "
                     "sphere(Cx, Cy, Cz, R)");
  }
  if (auto problem = shape_problem(out)) throw ShapeError("hazard shape " + t.to_prolog() + ": " + *problem);
  return out;
}

}  // namespace hestia::kb
