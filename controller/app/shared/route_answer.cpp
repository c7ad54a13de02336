// A route as the knowledge base answers it: see route_answer.hpp.
#include "route_answer.hpp"

#include <algorithm>
#include <iomanip>
#include <ostream>

#include "text_width.hpp"

namespace hestia::controller {

using kb::Value;

std::string action_phrase(const std::string& a) {
  if (a == "cd") return "cross the door";
  if (a == "fc") return "follow the corridor";
  return a;
}

Value atom_list(const std::vector<std::string>& names) {
  std::vector<Value> items;
  for (const auto& n : names) items.push_back(Value::atom(n));
  return Value::list(std::move(items));
}

Value route_options(const std::vector<std::string>& closed, const std::string& unknown_doors,
                    const std::vector<std::string>& avoid, std::optional<double> unknown_door_penalty) {
  std::vector<Value> opts{Value::compound("closed", {atom_list(closed)}),
                          Value::compound("unknown_doors", {Value::atom(unknown_doors)})};
  if (unknown_door_penalty) opts.push_back(Value::compound("unknown_door_penalty", {Value::real(*unknown_door_penalty)}));
  if (!avoid.empty()) opts.push_back(Value::compound("avoid", {atom_list(avoid)}));
  return Value::list(std::move(opts));
}

RouteAnswer find_route(kb::Engine& e, const std::string& from, const std::string& to, const Value& options) {
  RouteAnswer r;
  r.from = from;
  r.to = to;
  if (auto route = kb::api::route(e, from, to, options)) {
    r.found = true;
    r.route = std::move(*route);
  } else if (auto ids = kb::api::route_hazard_blockers(e, from, to, options)) {
    // Hazards first: route_blockers/4 keeps them out, so it would call
    // the nodes "not connected" when a hazard is all that is in the way.
    for (const kb::HazardRecord& h : kb::api::observed_hazards(e))
      if (std::find(ids->begin(), ids->end(), h.id) != ids->end()) r.hazards.push_back(h);
  } else if (auto bl = kb::api::route_blockers(e, from, to, options)) {
    r.blocked_by = *bl;
  }
  return r;
}

json RouteAnswer::to_json() const {
  if (!found) {
    json j{{"error", "no_route"}, {"message", no_route_text()}, {"from", from}, {"to", to}, {"blocked_by", blocked_by}};
    if (!hazards.empty()) {
      json hs = json::array();
      for (const auto& h : hazards) hs.push_back({{"id", h.id}, {"kind", h.kind}, {"room", h.room}});
      j["hazards"] = std::move(hs);
    }
    return j;
  }
  return route_json(from, to, route);
}

std::string RouteAnswer::no_route_message(const std::string& advice) const {
  std::string m = "no route from " + from + " to " + to;
  if (!hazards.empty()) {
    m += hazards.size() > 1 ? ": blocked by the hazards " : ": blocked by the hazard ";
    for (std::size_t i = 0; i < hazards.size(); ++i)
      m += (i ? ", " : "") + hazards[i].id + " (" + hazards[i].kind + ") in " + hazards[i].room;
    return m + ", which routes keep out of";
  }
  if (blocked_by.empty()) return m + ": they are not connected, even with every door open";
  m += blocked_by.size() > 1 ? ": blocked by doors " : ": blocked by door ";
  for (std::size_t i = 0; i < blocked_by.size(); ++i) m += (i ? ", " : "") + blocked_by[i];
  return m + advice;
}

std::string RouteAnswer::no_route_text() const {
  return no_route_message(blocked_by.empty()       ? ""
                          : blocked_by.size() > 1 ? "; opening them gives a route"
                                                  : "; opening it gives a route");
}

void RouteAnswer::print_steps(std::ostream& out) const {
  const auto& [path, actions, directions, cost, penalties] = route;
  out << from << " -> " << to << ": cost " << cost_number_text(cost) << ", " << actions.size()
      << (actions.size() == 1 ? " step" : " steps") << "\n";
  std::size_t w = 4;
  for (const auto& n : path) w = std::max(w, display_width(n));
  for (std::size_t i = 0; i < actions.size(); ++i)
    out << "  " << std::setw(2) << i + 1 << ". " << pad(path[i], w) << "  " << pad(directions[i], 5) << "  "
        << pad(action_phrase(actions[i]), 19) << "  -> " << path[i + 1] << "\n";
  if (!penalties.empty()) out << "  " << route_cost_text(from, route) << "\n";
}

}  // namespace hestia::controller
