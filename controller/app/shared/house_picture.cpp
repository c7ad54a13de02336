// The house as pictures show it and plans avoid it: see house_picture.hpp.
// Compiled into hestia-full only (OpenCV, OMPL through hestia::navigation).
#include "house_picture.hpp"

#include "hestia/kb/api.hpp"

#include <cmath>
#include <iostream>
#include <optional>
#include <stdexcept>

namespace hestia::controller {

namespace nav = hestia::navigation;
using kb::Value;

nav::OccupancyMap load_map(const std::string& path) {
  try {
    return nav::load_map_yaml(path);
  } catch (const nav::MapError& e) {
    throw InputError("map_error", e.what(), {}, {{"file", e.file().string()}});
  }
}

std::string map_path(kb::Engine& e, const std::string& option) {
  if (!option.empty()) return option;
  return kb::api::map_file(e).value_or("");
}

std::optional<nav::Waypoint> waypoint_of(kb::Engine& e, const std::string& node) {
  auto w = kb::api::waypoint(e, node);
  if (!w) return std::nullopt;
  return nav::Waypoint{node, w->x, w->y, w->yaw};
}

namespace {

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

std::vector<nav::Hazard> hazards_of(std::ostream& warn, kb::Engine& e) {
  std::vector<nav::Hazard> out;
  for (const auto& z : kb::api::hazard_zones(e)) {
    if (auto h = hazard_of(z.id, z.kind, z.shape))
      out.push_back(std::move(*h));
    else
      warn << "hestia: warning: hazard " << z.id << " has a shape that is not circle/3, polygon/1, box/7 or sphere/4: "
              << z.shape.to_prolog() << "; ignored\n";
  }
  return out;
}

}  // namespace

nav::Scene scene_of(Command& c, kb::Engine& e) { return scene_of(c.err(), e); }

nav::Scene scene_of(std::ostream& warn, kb::Engine& e) {
  nav::Scene sc;
  for (const auto& w : kb::api::waypoints(e)) {
    nav::SceneNode n;
    n.name = w.node;
    n.x = w.x;
    n.y = w.y;
    if (kb::api::is_room(e, n.name)) {
      n.kind = nav::SceneNode::Kind::Room;
    } else if (kb::api::is_door(e, n.name)) {
      n.kind = nav::SceneNode::Kind::Door;
      n.door_state = kb::api::door_state(e, n.name).state;
    }
    sc.nodes.push_back(std::move(n));
  }
  for (const auto& k : kb::api::connections(e)) sc.edges.push_back({k.from, k.to});
  sc.hazards = hazards_of(warn, e);
  return sc;
}

void write_picture(Command& c, const nav::OccupancyMap& map, const nav::Scene& scene, const std::string& png,
                   int& width, int& height) {
  const cv::Mat img = nav::render(map, scene, {}, c.err());
  try {
    nav::write_png(png, img);
  } catch (const nav::MapError& e) {
    throw InputError("png_error", e.what(), {}, {{"file", png}});
  }
  width = img.cols;
  height = img.rows;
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
  const nav::OccupancyMap map = map_file.empty() ? nav::blank_map_for(scene) : load_map(map_file);
  int w = 0, h = 0;
  write_picture(c, map, scene, png, w, h);
  return {w, h};
}

std::pair<int, int> draw_run(Command& c, const RunSummary& run, const std::string& png) {
  std::vector<DrivenPath> paths;
  for (const auto& t : run.trails) {
    if (t.poses.size() < 2) continue;
    DrivenPath p{t.from, t.to, {}};
    for (const auto& q : t.poses) p.poses.push_back({q.x, q.y, q.yaw});
    paths.push_back(std::move(p));
  }
  return draw_house(c, paths, png);
}

}  // namespace hestia::controller
