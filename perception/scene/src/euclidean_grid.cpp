// Euclidean clustering without a KdTree: the same components as PCL's
// EuclideanClusterExtraction (points joined when at most `tolerance` apart,
// transitively), found on a hash grid of cubes of side tolerance / sqrt(3).
//
// Why it is exact: two points in one cube are at most the cube's diagonal,
// the tolerance, apart, so a cube is always inside one component; two points
// within the tolerance lie in cubes at most two apart along each axis, so
// only the 124 cubes around a cube can hold a neighbour. For a pair of
// occupied cubes not yet in one component, the pair is joined if any point
// of one is within the tolerance of any point of the other; the test first
// compares the cubes' point bounding boxes (too far: never; every corner
// within reach: always) and then only the points that face the other box.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

#include "internal.hpp"

namespace hestia::perception::detail {

namespace {

struct Box3 {
  float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
};

// Squared distance from p to the box (0 inside).
double dist2_to(const Box3& b, const Point3& p) {
  const float v[3] = {p.x, p.y, p.z};
  double d = 0;
  for (int k = 0; k < 3; ++k) {
    const double g = std::max({0.0, static_cast<double>(b.lo[k]) - v[k], static_cast<double>(v[k]) - b.hi[k]});
    d += g * g;
  }
  return d;
}

// The smallest and largest squared distances between points of two boxes.
void box_range2(const Box3& a, const Box3& b, double& near2, double& far2) {
  near2 = far2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double g = std::max({0.0, static_cast<double>(a.lo[k]) - b.hi[k], static_cast<double>(b.lo[k]) - a.hi[k]});
    const double f = std::max(static_cast<double>(a.hi[k]) - b.lo[k], static_cast<double>(b.hi[k]) - a.lo[k]);
    near2 += g * g;
    far2 += f * f;
  }
}

double dist2(const Point3& a, const Point3& b) {
  const double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
  return dx * dx + dy * dy + dz * dz;
}

constexpr int kBits = 21;  // bits per axis of a cube's key: 2 million cubes a side
constexpr std::int64_t kMask = (std::int64_t{1} << kBits) - 1;

std::uint64_t key_of(std::int64_t ix, std::int64_t iy, std::int64_t iz) {
  return static_cast<std::uint64_t>(ix & kMask) | (static_cast<std::uint64_t>(iy & kMask) << kBits) |
         (static_cast<std::uint64_t>(iz & kMask) << (2 * kBits));
}

// Open addressing: cube key -> cube number.
class CubeTable {
 public:
  explicit CubeTable(std::size_t expected) {
    std::size_t cap = 16;
    while (cap < 2 * expected) cap *= 2;
    keys_.assign(cap, kEmpty);
    ids_.assign(cap, -1);
    mask_ = cap - 1;
  }
  // The cube's number, adding it as `next` if new.
  int insert(std::uint64_t key, int next) {
    std::size_t i = slot(key);
    while (keys_[i] != kEmpty && keys_[i] != key) i = (i + 1) & mask_;
    if (keys_[i] == kEmpty) {
      keys_[i] = key;
      ids_[i] = next;
    }
    return ids_[i];
  }
  int find(std::uint64_t key) const {
    std::size_t i = slot(key);
    while (keys_[i] != kEmpty) {
      if (keys_[i] == key) return ids_[i];
      i = (i + 1) & mask_;
    }
    return -1;
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  std::size_t slot(std::uint64_t key) const {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ULL) >> 20) & mask_;
  }
  std::vector<std::uint64_t> keys_;
  std::vector<int> ids_;
  std::size_t mask_ = 0;
};

}  // namespace

int euclidean_labels(const std::vector<Point3>& pts, double tolerance, std::vector<int>& labels) {
  labels.assign(pts.size(), -1);
  if (pts.empty()) return 0;
  // A hair under tolerance / sqrt(3), so that float rounding cannot put two
  // points of one cube farther apart than the tolerance.
  const double side = tolerance / std::sqrt(3.0) * (1 - 1e-6);
  float lo[3] = {pts[0].x, pts[0].y, pts[0].z};
  for (const auto& p : pts) {
    lo[0] = std::min(lo[0], p.x);
    lo[1] = std::min(lo[1], p.y);
    lo[2] = std::min(lo[2], p.z);
  }
  // 1. Cubes: number them, count their points, sort the points by cube.
  std::vector<int> cube_of(pts.size());
  std::vector<std::array<int, 3>> coords;
  std::vector<int> count;
  CubeTable table(std::min<std::size_t>(pts.size(), 1u << 22));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto ix = static_cast<std::int64_t>((pts[i].x - lo[0]) / side);
    const auto iy = static_cast<std::int64_t>((pts[i].y - lo[1]) / side);
    const auto iz = static_cast<std::int64_t>((pts[i].z - lo[2]) / side);
    const int id = table.insert(key_of(ix, iy, iz), static_cast<int>(coords.size()));
    if (id == static_cast<int>(coords.size())) {
      coords.push_back({static_cast<int>(ix), static_cast<int>(iy), static_cast<int>(iz)});
      count.push_back(0);
    }
    cube_of[i] = id;
    ++count[static_cast<std::size_t>(id)];
  }
  const std::size_t nc = coords.size();
  std::vector<int> start(nc + 1, 0);
  for (std::size_t c = 0; c < nc; ++c) start[c + 1] = start[c] + count[c];
  std::vector<Point3> sorted(pts.size());
  std::vector<Box3> box(nc);
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const auto c = static_cast<std::size_t>(cube_of[i]);
      const Point3& p = pts[i];
      sorted[static_cast<std::size_t>(fill[c]++)] = p;
      Box3& b = box[c];
      b.lo[0] = std::min(b.lo[0], p.x), b.hi[0] = std::max(b.hi[0], p.x);
      b.lo[1] = std::min(b.lo[1], p.y), b.hi[1] = std::max(b.hi[1], p.y);
      b.lo[2] = std::min(b.lo[2], p.z), b.hi[2] = std::max(b.hi[2], p.z);
    }
  }
  // 2. Union-find over cubes.
  std::vector<int> parent(nc);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int i) {
    while (parent[static_cast<std::size_t>(i)] != i) {
      parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
      i = parent[static_cast<std::size_t>(i)];
    }
    return i;
  };
  const double tol2 = tolerance * tolerance;
  std::vector<Point3> near_a, near_b;
  auto touching = [&](std::size_t a, std::size_t b) {
    double near2 = 0, far2 = 0;
    box_range2(box[a], box[b], near2, far2);
    if (near2 > tol2) return false;
    if (far2 <= tol2) return true;
    near_a.clear();
    near_b.clear();
    for (int i = start[a]; i < start[a + 1]; ++i)
      if (dist2_to(box[b], sorted[static_cast<std::size_t>(i)]) <= tol2) near_a.push_back(sorted[static_cast<std::size_t>(i)]);
    for (int i = start[b]; i < start[b + 1]; ++i)
      if (dist2_to(box[a], sorted[static_cast<std::size_t>(i)]) <= tol2) near_b.push_back(sorted[static_cast<std::size_t>(i)]);
    for (const auto& p : near_a)
      for (const auto& q : near_b)
        if (dist2(p, q) <= tol2) return true;
    return false;
  };
  // Half of the neighbourhood (the other half is seen from the other cube),
  // the 13 adjacent cubes first: most joins happen there, and a pair already
  // joined needs no test.
  std::vector<std::array<int, 3>> offsets;
  for (int reach : {1, 2})
    for (int dz = -reach; dz <= reach; ++dz)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx) {
          const int m = std::max({std::abs(dx), std::abs(dy), std::abs(dz)});
          const bool forward = dz > 0 || (dz == 0 && (dy > 0 || (dy == 0 && dx > 0)));
          if (m == reach && forward) offsets.push_back({dx, dy, dz});
        }
  for (const auto& o : offsets) {
    for (std::size_t a = 0; a < nc; ++a) {
      const auto& c = coords[a];
      const int bx = c[0] + o[0], by = c[1] + o[1], bz = c[2] + o[2];
      if (bx < 0 || by < 0 || bz < 0) continue;
      const int b = table.find(key_of(bx, by, bz));
      if (b < 0) continue;
      const int ra = find(static_cast<int>(a)), rb = find(b);
      if (ra == rb || !touching(a, static_cast<std::size_t>(b))) continue;
      parent[static_cast<std::size_t>(std::max(ra, rb))] = std::min(ra, rb);
    }
  }
  // 3. Labels: components numbered in order of their first cube.
  std::vector<int> label_of(nc, -1);
  int n = 0;
  for (std::size_t c = 0; c < nc; ++c) {
    const auto r = static_cast<std::size_t>(find(static_cast<int>(c)));
    if (label_of[r] < 0) label_of[r] = n++;
    label_of[c] = label_of[r];
  }
  for (std::size_t i = 0; i < pts.size(); ++i) labels[i] = label_of[static_cast<std::size_t>(cube_of[i])];
  return n;
}

}  // namespace hestia::perception::detail
