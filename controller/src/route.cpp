// A route and its one JSON form (see route.hpp).
#include "hestia/controller/route.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hestia::controller {

using kb::Value;
using json = nlohmann::ordered_json;

namespace {

json number_json(const Value& v) {
  if (v.kind() == Value::Kind::Integer) return v.as_int();
  const double d = v.as_double();
  return std::isfinite(d) ? json(d) : json(nullptr);
}

RoutePenalty penalty_of(const Value& t) {
  const auto& a = t.args();
  if (t.kind() == Value::Kind::Compound && t.functor() == "unknown_door" && a.size() == 2 && a[1].is_number())
    return {"unknown_door", a[0].text(), a[1], "", ""};
  if (t.kind() == Value::Kind::Compound && t.functor() == "hazard" && a.size() == 4 && a[3].is_number())
    return {"hazard", a[2].text(), a[3], a[0].text(), a[1].text()};
  throw std::invalid_argument("not a route penalty: " + t.to_prolog());
}

}  // namespace

std::string cost_number_text(const Value& v) {
  if (v.kind() == Value::Kind::Integer) return std::to_string(v.as_int());
  std::ostringstream s;
  s << v.as_double();
  return s.str();
}

json RoutePenalty::to_json() const {
  json j{{"kind", kind}, {"node", node}};
  if (kind == "hazard") {
    j["hazard"] = hazard;
    j["hazard_kind"] = hazard_kind;
  }
  j["cost"] = number_json(cost);
  return j;
}

std::string RoutePenalty::text(bool at_start) const {
  if (kind == "unknown_door") return cost_number_text(cost) + " for " + node + ", whose state is unknown";
  return cost_number_text(cost) + " for the hazard " + hazard + " (" + hazard_kind + ") in " + node +
         (at_start ? ", where the route starts" : "");
}

Route Route::from_terms(std::string from, std::string to, const Value& route, const Value& penalties) {
  if (route.kind() != Value::Kind::Compound || route.functor() != "route" || route.args().size() != 4)
    throw std::invalid_argument("not a route/4 answer: " + route.to_prolog());
  Route r;
  r.from = std::move(from);
  r.to = std::move(to);
  r.path = route.args()[0].as_atoms();
  r.actions = route.args()[1].as_atoms();
  r.directions = route.args()[2].as_atoms();
  r.cost = route.args()[3];
  for (const Value& p : penalties.as_list()) r.penalties.push_back(penalty_of(p));
  return r;
}

Value Route::distance() const {
  bool integral = cost.kind() == Value::Kind::Integer;
  double d = cost.as_double();
  std::int64_t i = integral ? cost.as_int() : 0;
  for (const auto& p : penalties) {
    integral = integral && p.cost.kind() == Value::Kind::Integer;
    d -= p.cost.as_double();
    if (integral) i -= p.cost.as_int();
  }
  return integral ? Value::integer(i) : Value::real(d);
}

json Route::to_json() const {
  json pens = json::array();
  for (const auto& p : penalties) pens.push_back(p.to_json());
  return {{"from", from},
          {"to", to},
          {"path", path},
          {"actions", actions},
          {"directions", directions},
          {"cost", number_json(cost)},
          {"distance", number_json(distance())},
          {"penalties", std::move(pens)}};
}

std::string Route::cost_text() const {
  std::string s = "cost " + cost_number_text(cost);
  if (penalties.empty()) return s;
  s += ": " + cost_number_text(distance()) + " distance";
  for (const auto& p : penalties) s += " + " + p.text(p.node == from);
  return s;
}

std::optional<Route> ask_route(kb::Engine& e, const std::string& from, const std::string& to,
                                const Value& options) {
  auto sol = e.first("route(F, T, R, [penalties(Ps)|O])",
                     {{"F", Value::atom(from)}, {"T", Value::atom(to)}, {"O", options}});
  if (!sol) return std::nullopt;
  return Route::from_terms(from, to, (*sol)["R"], (*sol)["Ps"]);
}

}  // namespace hestia::controller
