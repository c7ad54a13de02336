// The semantic object map: thesis Algorithms 2 (cut), 3 (instances), 4 (cycle).
#include "hestia/perception/object_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "internal.hpp"

namespace hestia::perception {

namespace {

struct Box3 {
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  bool empty() const { return lo[0] > hi[0]; }
  void add(const Point3& p) {
    const double v[3] = {p.x, p.y, p.z};
    for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], v[i]), hi[i] = std::max(hi[i], v[i]);
  }
  bool contains(const Point3& p) const {
    const double v[3] = {p.x, p.y, p.z};
    for (int i = 0; i < 3; ++i)
      if (v[i] < lo[i] || v[i] > hi[i]) return false;
    return true;
  }
  bool intersects(const Box3& o) const {
    for (int i = 0; i < 3; ++i)
      if (std::max(lo[i], o.lo[i]) > std::min(hi[i], o.hi[i])) return false;
    return true;
  }
};

Box3 bounds(const std::vector<Point3>& pts) {
  Box3 b;
  for (const auto& p : pts) b.add(p);
  return b;
}

Point3 centroid(const std::vector<Point3>& pts) {
  double s[3] = {0, 0, 0};
  for (const auto& p : pts) s[0] += p.x, s[1] += p.y, s[2] += p.z;
  const double n = pts.empty() ? 1.0 : static_cast<double>(pts.size());
  return {static_cast<float>(s[0] / n), static_cast<float>(s[1] / n), static_cast<float>(s[2] / n)};
}

// a * b, and the inverse of a rigid transform.
Transform mul(const Transform& a, const Transform& b) {
  Transform r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) {
      double v = j == 3 ? a.m[i][3] : 0.0;
      for (int k = 0; k < 3; ++k) v += a.m[i][k] * b.m[k][j];
      r.m[i][j] = v;
    }
  return r;
}

Transform inverse(const Transform& a) {
  Transform r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r.m[i][j] = a.m[j][i];
    r.m[i][3] = -(a.m[0][i] * a.m[0][3] + a.m[1][i] * a.m[1][3] + a.m[2][i] * a.m[2][3]);
  }
  return r;
}

// Algorithm 2: the current cloud's bounding box, shrunk on the side the
// camera moves towards (its mean velocity over the `n` frames since prev).
Box3 corrected_box(const std::vector<Point3>& c, const Transform& prev, const Transform& curr, int n, double coef) {
  Box3 b = bounds(c);
  if (b.empty()) return b;
  const double mean[3] = {(b.lo[0] + b.hi[0]) / 2, (b.lo[1] + b.hi[1]) / 2, (b.lo[2] + b.hi[2]) / 2};
  const Transform rel = mul(curr, inverse(prev));
  const double k = 1.0 / std::max(n, 1);
  SensorPose vel;
  vel.x = rel.m[0][3] * k;
  vel.y = rel.m[1][3] * k;
  vel.z = rel.m[2][3] * k;
  vel.roll = std::atan2(rel.m[2][1], rel.m[2][2]) * k;
  vel.pitch = -std::asin(std::clamp(rel.m[2][0], -1.0, 1.0)) * k;
  vel.yaw = std::atan2(rel.m[1][0], rel.m[0][0]) * k;
  const Point3 pv = to_transform(vel).apply(
      {static_cast<float>(mean[0]), static_cast<float>(mean[1]), static_cast<float>(mean[2])});
  const double score[3] = {pv.x - mean[0], pv.y - mean[1], pv.z - mean[2]};
  const double sum = std::abs(score[0]) + std::abs(score[1]) + std::abs(score[2]);
  if (!(sum > 0)) return b;
  for (int i = 0; i < 3; ++i) {
    const double len = b.hi[i] - b.lo[i], cut = std::abs(score[i]) / sum * len / coef;
    if (score[i] > 0)
      b.lo[i] += cut;
    else
      b.hi[i] -= cut;
  }
  return b;
}

}  // namespace

struct ObjectMap::Impl {
  struct Instance {
    std::vector<Point3> points;
  };
  struct Label {
    bool hyst = false;
    int idetec = 0, icut = 0;
    int active = -1;  // instance being accumulated
    std::vector<Instance> instances;
  };
  ObjectMapParams p;
  std::map<std::string, Label> labels;
  Transform prev;
  bool have_prev = false;

  void accumulate(Instance& in, const std::vector<Point3>& pts) const {
    in.points.insert(in.points.end(), pts.begin(), pts.end());
    in.points = detail::voxel_downsample(in.points, p.voxel);
  }

  // Algorithm 3.
  int select(const Label& l, const std::vector<Point3>& c) const {
    const Box3 cb = bounds(c);
    const Point3 cc = centroid(c);
    int index = -1;
    double best = 1e300;
    for (std::size_t i = 0; i < l.instances.size(); ++i) {
      const auto& o = l.instances[i].points;
      if (o.empty() || !cb.intersects(bounds(o))) continue;
      const Point3 co = centroid(o);
      const double d = std::hypot(cc.x - co.x, cc.y - co.y, cc.z - co.z);
      if (d < best) best = d, index = static_cast<int>(i);
    }
    return index;
  }
};

ObjectMap::ObjectMap(const ObjectMapParams& p) : impl_(std::make_unique<Impl>()) {
  if (!(p.th1 > p.th2 && p.th2 >= 0 && p.th1 <= 1)) throw std::invalid_argument("object map: need 0 <= th2 < th1 <= 1");
  if (p.max_n_det < 0 || p.max_n_cut < 0) throw std::invalid_argument("object map: max_n_det and max_n_cut must be >= 0");
  if (!(p.coef > 0) || !(p.voxel > 0)) throw std::invalid_argument("object map: coef and voxel must be > 0");
  if (p.stride < 1 || p.stride > 16) throw std::invalid_argument("object map: stride must be between 1 and 16");
  impl_->p = p;
}

ObjectMap::~ObjectMap() = default;

void ObjectMap::add_frame(const Cloud& cloud, const SensorPose& pose, const std::map<std::string, double>& probs) {
  for (const auto& [name, pr] : probs)
    if (!(pr >= 0 && pr <= 1))
      throw std::invalid_argument("object map: probability of '" + name + "' is not in [0, 1]");
  Impl& m = *impl_;
  const Transform t = to_transform(pose);
  std::vector<Point3> pc;
  const auto s = static_cast<std::uint32_t>(m.p.stride);
  auto take = [&](const Point3& q) {
    if (!finite(q)) return;
    const Point3 w = t.apply(q);
    if (m.p.floor_z < 0 || w.z >= m.p.floor_z) pc.push_back(w);
  };
  if (cloud.organized()) {
    for (std::uint32_t r = 0; r < cloud.height; r += s)
      for (std::uint32_t c = 0; c < cloud.width; c += s) take(cloud.at(c, r));
  } else {
    for (std::size_t i = 0; i < cloud.points.size(); i += std::size_t{s} * s) take(cloud.points[i]);
  }
  for (const auto& [name, pr] : probs) m.labels.try_emplace(name, Impl::Label{false, m.p.max_n_det, m.p.max_n_cut, -1, {}});
  const int det = m.p.max_n_det, cut = m.p.max_n_cut;
  for (auto& [name, l] : m.labels) {
    const auto it = probs.find(name);
    const double pr = it == probs.end() ? 0.0 : it->second;
    if (pr > m.p.th1 && !l.hyst) {
      if (l.idetec > 0) {
        --l.idetec;
      } else {
        int idx = m.select(l, pc);
        if (idx < 0) {
          l.instances.emplace_back();
          idx = static_cast<int>(l.instances.size()) - 1;
        }
        l.active = idx;
        m.accumulate(l.instances[static_cast<std::size_t>(idx)], pc);
        l.hyst = true;
        l.idetec = det;
      }
    } else if (pr > m.p.th2) {
      if (l.hyst) {
        m.accumulate(l.instances[static_cast<std::size_t>(l.active)], pc);
      } else {
        l.idetec = det;
        l.icut = cut;
      }
    } else {
      if (l.hyst) {
        if (l.icut > 0) {
          --l.icut;
        } else {
          const Box3 bb = m.have_prev ? corrected_box(pc, m.prev, t, 1, m.p.coef) : bounds(pc);
          auto& pts = l.instances[static_cast<std::size_t>(l.active)].points;
          pts.erase(std::remove_if(pts.begin(), pts.end(), [&](const Point3& q) { return bb.contains(q); }),
                    pts.end());
          l.hyst = false;
          l.icut = cut;
        }
      } else {
        l.idetec = det;
      }
    }
  }
  m.prev = t;
  m.have_prev = true;
}

std::vector<MappedObject> ObjectMap::objects() const {
  std::vector<MappedObject> out;
  for (const auto& [name, l] : impl_->labels) {
    int k = 0;
    for (const auto& in : l.instances) {
      ++k;
      if (in.points.empty()) continue;
      const Box3 b = bounds(in.points);
      out.push_back({name, k,
                     {static_cast<float>(b.lo[0]), static_cast<float>(b.lo[1]), static_cast<float>(b.lo[2])},
                     {static_cast<float>(b.hi[0]), static_cast<float>(b.hi[1]), static_cast<float>(b.hi[2])},
                     in.points.size()});
    }
  }
  return out;
}

}  // namespace hestia::perception
