#include "real_scenes.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

namespace hp = hestia::perception;
namespace fs = std::filesystem;

namespace hestia::testing {

namespace {

std::vector<std::string> pcd_names(const fs::path& dir, const std::string& prefix) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".pcd" && e.path().stem().string().rfind(prefix, 0) == 0)
      out.push_back(e.path().stem().string());
  // learn2 before learn14: by the number, then the name.
  auto number = [](const std::string& s) {
    const auto i = s.find_first_of("0123456789");
    return i == std::string::npos ? -1 : std::atoi(s.c_str() + i);
  };
  std::sort(out.begin(), out.end(), [&](const std::string& a, const std::string& b) {
    return number(a) != number(b) ? number(a) < number(b) : a < b;
  });
  return out;
}

hp::SensorPose pose_from_points(const std::vector<hp::Point3>& pts, const fs::path& file) {
  const auto plane = hp::fit_plane(pts, 0.01);
  if (!plane) throw std::runtime_error(file.string() + ": no table plane found in " + std::to_string(pts.size()) + " points");
  return hp::pose_from_plane(*plane);
}

bool inside(const hp::Zone& z, const hp::Point3& p) {
  const double c = std::cos(z.yaw), s = std::sin(z.yaw), dx = p.x - z.cx, dy = p.y - z.cy;
  return std::abs(c * dx + s * dy) <= z.sx / 2 && std::abs(-s * dx + c * dy) <= z.sy / 2;
}

std::string describe(const hp::Zone& z) {
  std::ostringstream o;
  o.precision(3);
  o << "(" << z.cx << ", " << z.cy << ") " << z.sx << " x " << z.sy << " m";
  return o.str();
}

}  // namespace

std::vector<std::string> mosd_files(const fs::path& dir) { return pcd_names(dir, "learn"); }
std::vector<std::string> pcl_files(const fs::path& dir) { return pcd_names(dir, ""); }

RealScene load_mosd(const fs::path& file) {
  RealScene s;
  s.name = file.stem().string();
  s.cloud = hp::load_pcd(file);
  s.labels = hp::load_pcd_field(file, "label");
  std::vector<hp::Point3> table;
  for (std::size_t i = 0; i < s.cloud.points.size(); ++i)
    if (s.labels[i] >= 1 && s.labels[i] <= 9 && hp::finite(s.cloud.points[i])) table.push_back(s.cloud.points[i]);
  s.pose = pose_from_points(table, file);
  return s;
}

RealScene load_pcl(const fs::path& file) {
  RealScene s;
  s.name = file.stem().string();
  s.cloud = hp::load_pcd(file);
  if (s.name.rfind("room_scan", 0) == 0) {
    s.params.floor_max_offset = 0.3;  // z-up, the floor 0.12 m under the scanner's origin
    return s;
  }
  std::vector<hp::Point3> finite;
  for (const auto& p : s.cloud.points)
    if (hp::finite(p)) finite.push_back(p);
  s.pose = pose_from_points(finite, file);
  return s;
}

double footprint_area(const std::vector<hp::Zone>& zones) {
  double a = 0;
  for (const auto& z : zones) a += z.sx * z.sy;
  return a;
}

ZoneComparison compare_zones(const std::vector<hp::Zone>& fast, const std::vector<hp::Zone>& baseline) {
  ZoneComparison r;
  r.fast = fast.size();
  r.baseline = baseline.size();
  r.fast_area = footprint_area(fast);
  r.baseline_area = footprint_area(baseline);
  std::vector<bool> used(fast.size(), false);
  for (const auto& b : baseline) {
    std::size_t best = fast.size();
    for (std::size_t i = 0; i < fast.size(); ++i)
      if (!used[i] && (best == fast.size() || std::hypot(fast[i].cx - b.cx, fast[i].cy - b.cy) <
                                                  std::hypot(fast[best].cx - b.cx, fast[best].cy - b.cy)))
        best = i;
    if (best == fast.size()) {
      r.problems.push_back("baseline zone " + describe(b) + ": no fast zone left");
      continue;
    }
    const hp::Zone& f = fast[best];
    const double area_b = b.sx * b.sy, area_f = f.sx * f.sy;
    const bool centre = std::hypot(f.cx - b.cx, f.cy - b.cy) <= 0.02 + 0.1 * b.sx;
    const bool size = std::abs(area_f - area_b) <= 0.1 * area_b ||
                      (std::abs(f.sx - b.sx) <= 0.02 && std::abs(f.sy - b.sy) <= 0.02);
    if (centre && size) {
      used[best] = true;
      ++r.matched;
    } else {
      r.problems.push_back("baseline zone " + describe(b) + ": nearest fast zone " + describe(f));
    }
  }
  for (std::size_t i = 0; i < fast.size(); ++i) {
    if (used[i]) continue;  // the same as a baseline zone, whatever lies under it
    const hp::Zone& f = fast[i];
    std::size_t held = 0;
    for (const auto& b : baseline) held += inside(f, {static_cast<float>(b.cx), static_cast<float>(b.cy), 0});
    if (held >= 2) {
      ++r.merges;
      r.problems.push_back("fast zone " + describe(f) + " holds " + std::to_string(held) + " baseline zones");
    }
  }
  return r;
}

LabelComparison compare_labels(const RealScene& scene, const std::vector<hp::Zone>& zones) {
  LabelComparison r;
  const hp::Cloud map = hp::transformed(scene.cloud, scene.pose);
  const double threshold = scene.params.floor_threshold;
  std::map<std::uint32_t, std::size_t> total;                // object -> its points above the threshold
  std::map<std::uint32_t, std::vector<std::size_t>> in_zone;  // object -> its points in each zone
  std::vector<std::size_t> object_points(zones.size(), 0);
  for (std::size_t i = 0; i < map.points.size() && i < scene.labels.size(); ++i) {
    const std::uint32_t obj = scene.labels[i] / 10;
    const hp::Point3& p = map.points[i];
    if (obj < 2 || !hp::finite(p) || p.z <= threshold) continue;
    ++total[obj];
    auto& v = in_zone[obj];
    v.resize(zones.size(), 0);
    for (std::size_t k = 0; k < zones.size(); ++k)
      if (inside(zones[k], p) && p.z <= zones[k].cz + zones[k].sz / 2 + 0.01) {
        ++v[k];
        ++object_points[k];
      }
  }
  r.objects = total.size();
  for (const auto& [obj, n] : total) {
    const auto& v = in_zone[obj];
    const std::size_t best = v.empty() ? 0 : *std::max_element(v.begin(), v.end());
    if (2 * best >= n)
      ++r.covered;
    else
      r.problems.push_back("object " + std::to_string(obj) + " (" + std::to_string(n) + " points): at most " +
                           std::to_string(best) + " in one zone");
  }
  for (std::size_t k = 0; k < zones.size(); ++k)
    if (2 * object_points[k] < zones[k].points) {
      ++r.zones_without_object;
      r.problems.push_back("zone " + describe(zones[k]) + ": " + std::to_string(object_points[k]) + " object points of " +
                           std::to_string(zones[k].points));
    }
  return r;
}

}  // namespace hestia::testing
