// A route's one JSON form (see route.hpp).
#include "hestia/controller/route.hpp"

#include <cmath>
#include <sstream>

namespace hestia::controller {

using kb::Value;
using kb::api::RoutePenalty;
using json = nlohmann::ordered_json;

namespace {

json number_json(const Value& v) {
  if (v.kind() == Value::Kind::Integer) return v.as_int();
  const double d = v.as_double();
  return std::isfinite(d) ? json(d) : json(nullptr);
}

}  // namespace

std::string cost_number_text(const Value& v) {
  if (v.kind() == Value::Kind::Integer) return std::to_string(v.as_int());
  std::ostringstream s;
  s << v.as_double();
  return s.str();
}

json penalty_json(const RoutePenalty& p) {
  const bool hazard = p.kind == RoutePenalty::Kind::Hazard;
  json j{{"kind", hazard ? "hazard" : "unknown_door"}, {"node", p.node}};
  if (hazard) {
    j["hazard"] = p.hazard;
    j["hazard_kind"] = p.hazard_kind;
  }
  j["cost"] = number_json(p.cost);
  return j;
}

json route_json(const std::string& from, const std::string& to, const kb::api::Route& r) {
  json pens = json::array();
  for (const auto& p : r.penalties) pens.push_back(penalty_json(p));
  return {{"from", from},
          {"to", to},
          {"path", r.path},
          {"actions", r.actions},
          {"directions", r.directions},
          {"cost", number_json(r.cost)},
          {"distance", number_json(r.distance())},
          {"penalties", std::move(pens)}};
}

json waypoints_json(const std::string& from, const std::string& to, const std::vector<Target>& poses) {
  json list = json::array();
  for (const auto& t : poses)
    list.push_back({{"node", t.node},
                    {"x", t.pose.x},
                    {"y", t.pose.y},
                    {"yaw", t.pose.yaw},
                    {"orientation",
                     {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(t.pose.yaw / 2)}, {"w", std::cos(t.pose.yaw / 2)}}}});
  return {{"from", from}, {"to", to}, {"frame_id", "map"}, {"poses", std::move(list)}};
}

std::string penalty_text(const RoutePenalty& p, bool at_start) {
  if (p.kind == RoutePenalty::Kind::UnknownDoor)
    return cost_number_text(p.cost) + " for " + p.node + ", whose state is unknown";
  return cost_number_text(p.cost) + " for the hazard " + p.hazard + " (" + p.hazard_kind + ") in " + p.node +
         (at_start ? ", where the route starts" : "");
}

std::string route_cost_text(const std::string& from, const kb::api::Route& r) {
  std::string s = "cost " + cost_number_text(r.cost);
  if (r.penalties.empty()) return s;
  s += ": " + cost_number_text(r.distance()) + " distance";
  for (const auto& p : r.penalties) s += " + " + penalty_text(p, p.node == from);
  return s;
}

}  // namespace hestia::controller
