// hestia plan | map: the route from the knowledge base, its waypoints and
// hazards, planned over an occupancy map by hestia::navigation.
#include <CLI/CLI.hpp>
#include "nav_commands.hpp"

#include <cmath>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "hestia/navigation/map.hpp"
#include "hestia/navigation/planner.hpp"
#include "hestia/navigation/render.hpp"
#include "json_value.hpp"

namespace hestia::controller {

namespace nav = hestia::navigation;
using kb::Value;

namespace {

// An error of this module: text on stderr, `extra` plus error and message
// as JSON on stdout with --json.
[[noreturn]] void report(Command& c, const std::string& code, const std::string& message, json extra = json::object(),
                         int exit_code = kInputError) {
  c.err() << "hestia: error: " << message << "\n";
  if (c.json_mode()) {
    json j{{"error", code}};
    for (auto& [k, v] : extra.items()) j[k] = v;
    j["message"] = message;
    c.out() << j.dump() << "\n";
  }
  throw Reported{exit_code};
}

nav::OccupancyMap load_map(Command& c, const std::string& path) {
  try {
    return nav::load_map_yaml(path);
  } catch (const nav::MapError& e) {
    report(c, "map_error", e.what(), {{"file", e.file().string()}});
  }
}

// --map, else the house's map/1 fact (a path already resolved against the
// facts file that names it), else empty.
std::string map_path(kb::Engine& e, const std::string& option) {
  if (!option.empty()) return option;
  if (auto s = e.first("house:map(F)")) return s->get<std::string>("F");
  return "";
}

std::optional<nav::Waypoint> waypoint_of(kb::Engine& e, const std::string& node) {
  auto s = e.first("waypoint(N, X, Y, Yaw)", {{"N", Value::atom(node)}});
  if (!s) return std::nullopt;
  return nav::Waypoint{node, (*s)["X"].as_double(), (*s)["Y"].as_double(), (*s)["Yaw"].as_double()};
}

std::optional<nav::Hazard> hazard_of(const std::string& id, const std::string& kind, const Value& shape) {
  try {
    if (shape.kind() == Value::Kind::Compound && shape.functor() == "circle" && shape.args().size() == 3)
      return nav::Hazard{id, kind,
                         nav::Circle{shape.args()[0].as_double(), shape.args()[1].as_double(),
                                     shape.args()[2].as_double()}};
    // Perception's shapes: a sphere keeps out its circle on the floor, a box
    // its footprint rectangle (whatever their heights: the robot is tall).
    if (shape.kind() == Value::Kind::Compound && shape.functor() == "sphere" && shape.args().size() == 4)
      return nav::Hazard{id, kind,
                         nav::Circle{shape.args()[0].as_double(), shape.args()[1].as_double(),
                                     shape.args()[3].as_double()}};
    if (shape.kind() == Value::Kind::Compound && shape.functor() == "box" && shape.args().size() == 7) {
      const auto& a = shape.args();
      const double cx = a[0].as_double(), cy = a[1].as_double(), hx = a[3].as_double() / 2,
                   hy = a[4].as_double() / 2, c = std::cos(a[6].as_double()), s = std::sin(a[6].as_double());
      nav::Polygon p;
      for (const auto& [u, v] : {std::pair{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}})
        p.points.push_back({cx + c * u - s * v, cy + s * u + c * v});
      return nav::Hazard{id, kind, p};
    }
    if (shape.kind() == Value::Kind::Compound && shape.functor() == "polygon" && shape.args().size() == 1) {
      nav::Polygon p;
      for (const Value& pt : shape.args()[0].as_list()) {
        if (pt.kind() != Value::Kind::Compound || pt.functor() != "point" || pt.args().size() != 2)
          return std::nullopt;
        p.points.push_back({pt.args()[0].as_double(), pt.args()[1].as_double()});
      }
      if (p.points.size() < 3) return std::nullopt;
      return nav::Hazard{id, kind, p};
    }
  } catch (const kb::Error&) {
  }
  return std::nullopt;
}

std::vector<nav::Hazard> hazards_of(Command& c, kb::Engine& e) {
  std::vector<nav::Hazard> out;
  for (const auto& s : e.query("hazard_zone(Id, K, _R, Shape, _O)")) {
    const std::string id = s["Id"].is_atom() ? s["Id"].as_atom() : s["Id"].to_prolog();
    const std::string kind = s["K"].is_atom() ? s["K"].as_atom() : s["K"].to_prolog();
    if (auto h = hazard_of(id, kind, s["Shape"]))
      out.push_back(std::move(*h));
    else
      c.err() << "hestia: warning: hazard " << id << " has a shape that is not circle/3, polygon/1, box/7 or sphere/4: "
              << s["Shape"].to_prolog() << "; ignored\n";
  }
  return out;
}

// Every node with a waypoint, its type and (doors) state; every connection.
nav::Scene scene_of(Command& c, kb::Engine& e) {
  nav::Scene sc;
  for (const auto& s : e.query("waypoint(N, X, Y, _Yaw)")) {
    nav::SceneNode n;
    n.name = s["N"].as_atom();
    n.x = s["X"].as_double();
    n.y = s["Y"].as_double();
    const kb::Bindings b{{"N", Value::atom(n.name)}};
    if (e.holds("house:room(N)", b)) {
      n.kind = nav::SceneNode::Kind::Room;
    } else if (e.holds("house:door(N)", b)) {
      n.kind = nav::SceneNode::Kind::Door;
      if (auto st = e.first("door_state(N, S)", b)) n.door_state = (*st)["S"].as_atom();
    }
    sc.nodes.push_back(std::move(n));
  }
  for (const auto& s : e.query("house:connection(A, B, _D, _C)"))
    sc.edges.push_back({s["A"].as_atom(), s["B"].as_atom()});
  sc.hazards = hazards_of(c, e);
  return sc;
}

void write_picture(Command& c, const nav::OccupancyMap& map, const nav::Scene& scene, const std::string& png,
                   int& width, int& height) {
  const cv::Mat img = nav::render(map, scene);
  try {
    nav::write_png(png, img);
  } catch (const nav::MapError& e) {
    report(c, "png_error", e.what(), {{"file", png}});
  }
  width = img.cols;
  height = img.rows;
}

}  // namespace

int cmd_plan(const PlanArgs& a, std::ostream& out, std::ostream& err) {
  Command c(a.kb, out, err);
  kb::Engine& e = c.kb().engine();
  const std::string map_file = map_path(e, a.map);
  if (map_file.empty()) report(c, "no_map", "no map: pass --map MAP.yaml");
  json route;
  std::vector<std::string> path;
  try {
    const RouteAnswer r = find_route(e, a.from, a.to);
    if (!r.found) {
      c.err() << "hestia: "
              << r.no_route_message(r.blocked_by.size() > 1 ? "; opening them gives a route"
                                                            : "; opening it gives a route")
              << "\n";
      if (c.json_mode()) out << r.to_json().dump() << "\n";
      return kNoAnswer;
    }
    path = r.path;
    route = r.to_json();
  } catch (const kb::PrologError& pe) {
    c.fail(pe);
  }

  std::vector<nav::Waypoint> waypoints;
  for (std::size_t i = 0; i < path.size(); ++i) {
    auto w = waypoint_of(e, path[i]);
    if (w) {
      waypoints.push_back(*w);
    } else if (i == 0 || i + 1 == path.size()) {
      report(c, "no_waypoint",
             "node " + path[i] + " has no waypoint: add waypoint(" + path[i] + ", X, Y, Yaw) to the facts",
             {{"node", path[i]}});
    } else {
      err << "hestia: warning: node " << path[i] << " has no waypoint; the path goes straight past it\n";
    }
  }
  const nav::OccupancyMap map = load_map(c, map_file);
  nav::Scene scene = scene_of(c, e);
  nav::PlanOptions opt;
  opt.robot_radius = a.robot_radius;
  opt.unknown_is_free = a.unknown_free;
  opt.time_budget_s = a.time_budget;
  opt.attempts = a.attempts;
  std::vector<nav::Segment> segments;
  try {
    segments = nav::plan_route(map, waypoints, scene.hazards, opt);
  } catch (const nav::BlockedWaypointError& be) {
    report(c, "waypoint_blocked", be.what(), {{"node", be.node()}, {"reason", be.reason()}});
  } catch (const nav::NoPathError& ne) {
    report(c, "no_path", ne.what(), {{"from", ne.from()}, {"to", ne.to()}});
  } catch (const std::invalid_argument& ie) {
    report(c, "usage", ie.what());
  }

  double length = 0, ms = 0;
  json segs = json::array();
  for (const auto& s : segments) {
    length += s.length_m;
    ms += s.planning_ms;
    json poses = json::array();
    for (const auto& p : s.poses) poses.push_back({{"x", p.x}, {"y", p.y}, {"yaw", p.yaw}});
    segs.push_back({{"from", s.from}, {"to", s.to}, {"poses", poses}, {"length_m", s.length_m},
                    {"planning_ms", s.planning_ms}});
  }
  int w = 0, h = 0;
  if (!a.png.empty()) {
    scene.segments = segments;
    write_picture(c, map, scene, a.png, w, h);
  }
  if (c.json_mode()) {
    out << json{{"route", route}, {"segments", segs}, {"length_m", length}, {"planning_ms", ms}}.dump() << "\n";
    return kOk;
  }
  out << a.from << " -> " << a.to << ": " << segments.size() << (segments.size() == 1 ? " segment, " : " segments, ")
      << std::fixed << std::setprecision(2) << length << " m (route cost " << route["cost"].dump() << "), planned in "
      << std::setprecision(1) << ms << " ms\n";
  std::size_t width = 4;
  for (const auto& s : segments) width = std::max(width, s.from.size() + s.to.size() + 4);
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const auto& s = segments[i];
    out << "  " << std::setw(2) << i + 1 << ". " << std::left << std::setw(static_cast<int>(width))
        << (s.from + " -> " + s.to) << std::right << std::setw(8) << std::setprecision(2) << s.length_m << " m  "
        << std::setw(3) << s.poses.size() << " poses\n";
  }
  if (!a.png.empty()) out << "picture: " << a.png << " (" << w << " x " << h << " px)\n";
  return kOk;
}

int cmd_map(const MapArgs& a, std::ostream& out, std::ostream& err) {
  if (a.rooms_cmd && a.rooms_cmd->parsed()) return cmd_map_rooms(a.rooms, out, err);
  if (a.octomap_cmd && a.octomap_cmd->parsed()) return cmd_map_octomap(a.octomap, out, err);
  Command c(a.kb, out, err);
  if (a.png.empty())
    c.fail("usage", "hestia map needs --png FILE (draw the house) or a subcommand: rooms, octomap; see hestia map --help",
           kInputError);
  kb::Engine& e = c.kb().engine();
  const nav::Scene scene = scene_of(c, e);
  const std::string map_file = map_path(e, a.map);
  const nav::OccupancyMap map = map_file.empty() ? nav::blank_map_for(scene) : load_map(c, map_file);
  int w = 0, h = 0;
  write_picture(c, map, scene, a.png, w, h);
  if (c.json_mode()) {
    out << json{{"png", a.png}, {"width", w}, {"height", h}, {"nodes", scene.nodes.size()},
                {"edges", scene.edges.size()}, {"hazards", scene.hazards.size()}}
               .dump()
        << "\n";
  } else {
    out << "picture: " << a.png << " (" << w << " x " << h << " px; " << scene.nodes.size() << " nodes, "
        << scene.edges.size() << " connections, " << scene.hazards.size() << " hazards)\n";
  }
  return kOk;
}

std::pair<int, int> draw_house(Command& c, const std::vector<DrivenPath>& paths, const std::string& png) {
  kb::Engine& e = c.kb().engine();
  nav::Scene scene = scene_of(c, e);
  for (const auto& p : paths) {
    nav::Segment seg;
    seg.from = p.from;
    seg.to = p.to;
    for (const auto& q : p.poses) seg.poses.push_back({q[0], q[1], q[2]});
    scene.segments.push_back(std::move(seg));
  }
  const std::string map_file = map_path(e, "");
  const nav::OccupancyMap map = map_file.empty() ? nav::blank_map_for(scene) : load_map(c, map_file);
  int w = 0, h = 0;
  write_picture(c, map, scene, png, w, h);
  return {w, h};
}

}  // namespace hestia::controller
