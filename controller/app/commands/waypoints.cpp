// hestia waypoints: a route as the metric poses a robot base drives to, in
// the YAML that Nav2 waypoint-follower users know, or JSON.
#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <iostream>

#include "answers.hpp"
#include "command.hpp"
#include "hestia/controller/route.hpp"
#include "hestia/kb/api.hpp"
#include "subcommand.hpp"

namespace hestia::controller::commands::waypoints {
namespace {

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
  const std::vector<Target> poses = route_targets(c.kb().engine(), a.from, a.to);
  if (as_json) {
    out << waypoints_json(a.from, a.to, poses).dump() << "\n";  // the one waypoints object (route.hpp)
    return kOk;
  }
  YAML::Emitter y;
  y.SetDoublePrecision(7);  // sub-millimetre, without 17-digit noise
  y << YAML::BeginMap << YAML::Key << "frame_id" << YAML::Value << "map";
  y << YAML::Key << "waypoints" << YAML::Value << YAML::BeginSeq;
  for (const auto& p : poses) {
    y << YAML::BeginMap;
    const double x = p.pose.x, yy = p.pose.y, yaw = p.pose.yaw;
    y << YAML::Key << "node" << YAML::Value << p.node;
    y << YAML::Key << "header" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "frame_id"
      << YAML::Value << "map" << YAML::EndMap;
    y << YAML::Key << "pose" << YAML::Value << YAML::BeginMap;
    y << YAML::Key << "position" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "x" << YAML::Value
      << x << YAML::Key << "y" << YAML::Value << yy << YAML::Key << "z" << YAML::Value << 0.0 << YAML::EndMap;
    y << YAML::Key << "orientation" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "x"
      << YAML::Value << 0.0 << YAML::Key << "y" << YAML::Value << 0.0 << YAML::Key << "z" << YAML::Value
      << std::sin(yaw / 2) << YAML::Key << "w" << YAML::Value << std::cos(yaw / 2) << YAML::EndMap;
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
