// hestia waypoints: a route as the metric poses a robot base drives to, in
// the YAML that Nav2 waypoint-follower users know, or JSON.
#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <iostream>

#include "command.hpp"
#include "hestia/controller/route.hpp"
#include "hestia/kb/api.hpp"
#include "subcommand.hpp"

namespace hestia::controller::commands::waypoints {
namespace {

using kb::Value;

struct WaypointArgs {
  KbOptions kb;
  std::string from, to;
  std::string format;  // empty: not given (yaml, or json with --json)
};

int cmd_waypoints(const WaypointArgs& a, std::ostream& out, std::ostream& err) {
  Command c(a.kb, out, err);
  // --json is short for --format json; asking for both with different formats is no silent choice.
  if (c.json_mode() && a.format == "yaml")
    throw UsageError("--json and --format yaml disagree; use one");
  const bool as_json = c.json_mode() || a.format == "json";
  kb::Engine& e = c.kb().engine();
  // A node without waypoint/4 is existence_error(waypoint, Node): the
  // boundary reports it as no_waypoint (errors.hpp).
  const std::optional<Value> sol = kb::api::route_poses(e, a.from, a.to);
  if (!sol)
    throw NoAnswer("no_route", "no route from " + a.from + " to " + a.to,
                   "`hestia route " + a.from + " " + a.to + "` tells which doors block it",
                   {{"from", a.from}, {"to", a.to}});
  struct Pose {
    std::string node;
    double x, y, yaw;
  };
  std::vector<Pose> poses;
  for (const Value& p : sol->as_list()) {
    const auto& args = p.args();
    poses.push_back({args.at(0).as_atom(), args.at(1).as_double(), args.at(2).as_double(), args.at(3).as_double()});
  }
  if (as_json) {
    std::vector<Target> targets;  // the one waypoints object (route.hpp), as `hestia run` prints it
    for (const auto& p : poses) targets.push_back({p.node, {p.x, p.y, p.yaw}});
    out << waypoints_json(a.from, a.to, targets).dump() << "\n";
    return kOk;
  }
  YAML::Emitter y;
  y.SetDoublePrecision(7);  // sub-millimetre, without 17-digit noise
  y << YAML::BeginMap << YAML::Key << "frame_id" << YAML::Value << "map";
  y << YAML::Key << "waypoints" << YAML::Value << YAML::BeginSeq;
  for (const auto& p : poses) {
    y << YAML::BeginMap;
    y << YAML::Key << "node" << YAML::Value << p.node;
    y << YAML::Key << "header" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "frame_id"
      << YAML::Value << "map" << YAML::EndMap;
    y << YAML::Key << "pose" << YAML::Value << YAML::BeginMap;
    y << YAML::Key << "position" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "x" << YAML::Value
      << p.x << YAML::Key << "y" << YAML::Value << p.y << YAML::Key << "z" << YAML::Value << 0.0 << YAML::EndMap;
    y << YAML::Key << "orientation" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "x"
      << YAML::Value << 0.0 << YAML::Key << "y" << YAML::Value << 0.0 << YAML::Key << "z" << YAML::Value
      << std::sin(p.yaw / 2) << YAML::Key << "w" << YAML::Value << std::cos(p.yaw / 2) << YAML::EndMap;
    y << YAML::EndMap << YAML::EndMap;
  }
  y << YAML::EndSeq << YAML::EndMap;
  out << y.c_str() << "\n";
  return kOk;
}

}  // namespace

Registered add(CLI::App& cmd) {
  auto a = std::make_shared<WaypointArgs>();
  cmd.add_option("FROM", a->from, "start node")->required();
  cmd.add_option("TO", a->to, "goal node")->required();
  cmd.add_option("--format", a->format,
                 "yaml (Nav2 waypoint-follower style, the default) or json; --json is --format json")
      ->check(CLI::IsMember({"yaml", "json"}));
  add_kb_options(&cmd, a->kb);
  cmd.footer("Each pose faces the next; the last keeps its node's yaw. Units: metres, radians, frame map.\n"
             "Example: hestia waypoints kitchen bedroom --format json");
  return {[a](std::ostream& out, std::ostream& err) { return cmd_waypoints(*a, out, err); }, {}, a,
          [a] { return a->kb.json || a->format == "json"; }};
}

}  // namespace hestia::controller::commands::waypoints
