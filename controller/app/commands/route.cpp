// hestia route: the minimum-cost route between two nodes, or the doors that block it.
#include <CLI/CLI.hpp>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "route_answer.hpp"
#include "subcommand.hpp"

namespace hestia::controller::commands::route {
namespace {
using kb::Value;

struct RouteArgs {
  KbOptions kb;
  std::string from, to;
  std::vector<std::string> closed, avoid;
  std::string unknown_doors = "allow";
  std::optional<double> unknown_penalty;
};

int cmd_route(const RouteArgs& a, std::ostream& out, std::ostream& err) {
  Command c(a.kb, out, err);
  kb::Engine& e = c.kb().engine();
  const RouteAnswer r = find_route(e, a.from, a.to, route_options(a.closed, a.unknown_doors, a.avoid, a.unknown_penalty));
  if (c.json_mode()) out << r.to_json().dump() << "\n";
  if (!r.found) {
    if (r.blocked_by.empty() && r.hazards.empty() && !a.avoid.empty() &&
        kb::api::route(e, a.from, a.to, Value::list({Value::compound("closed", {atom_list(a.closed)})}))) {
      std::string nodes;
      for (const auto& n : a.avoid) nodes += (nodes.empty() ? "" : ", ") + n;
      err << "hestia: no route from " << a.from << " to " << a.to << " avoids " << nodes
          << ": every way passes through it; route without --avoid to see it\n";
      return kNoAnswer;
    }
    err << "hestia: " << r.no_route_text() << "\n";
    return kNoAnswer;
  }
  if (!c.json_mode()) r.print_steps(out);
  return kOk;
}

}  // namespace

Registered add(CLI::App& cmd) {
  auto a = std::make_shared<RouteArgs>();
  cmd.add_option("FROM", a->from, "start node, e.g. kitchen")->required();
  cmd.add_option("TO", a->to, "goal node, e.g. bedroom")->required();
  cmd.add_option("--closed", a->closed, "treat these doors as closed for this query")->delimiter(',');
  cmd.add_option("--avoid", a->avoid, "never pass through these nodes (e.g. a room with a hazard)")
      ->delimiter(',');
  cmd.add_option("--unknown-doors", a->unknown_doors,
                    "route through doors in state unknown (allow, at a penalty) or not (forbid)")
      ->check(CLI::IsMember({"allow", "forbid"}))
      ->capture_default_str();
  cmd.add_option("--unknown-door-penalty", a->unknown_penalty,
                    "cost added per unknown door passed (default 100)")
      ->check(CLI::NonNegativeNumber);
  add_kb_options(&cmd, a->kb);
  cmd.footer("Example: hestia route kitchen bedroom --closed door_two --json");
  return {[a](std::ostream& out, std::ostream& err) { return cmd_route(*a, out, err); }, {}, a};
}

}  // namespace hestia::controller::commands::route
