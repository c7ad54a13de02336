#include "hestia/navigation/octomap.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <unordered_set>

namespace hestia::navigation {

namespace {

// OctoMap's OcTree with a way to create the root: the one-pass update of
// insert_ray_cache() walks the tree itself (OctoMap's updateNode() descends
// from the root once per voxel). Same data, same .bt type ("OcTree").
class Tree final : public octomap::OcTree {
 public:
  explicit Tree(double metres) : octomap::OcTree(metres) {}
  // The root, created when the tree is empty (created is then true).
  octomap::OcTreeNode* root_for_update(bool& created) {
    created = false;
    if (!root) {
      root = new octomap::OcTreeNode();
      ++tree_size;
      size_changed = true;
      created = true;
    }
    return root;
  }
};

std::unique_ptr<octomap::OcTree> make_tree(double resolution) {
  if (!(resolution > 0 && resolution <= 10) || !std::isfinite(resolution))
    throw std::invalid_argument("octomap resolution must be in (0, 10] metres, e.g. 0.05");
  return std::make_unique<Tree>(resolution);
}

// The 16 bits of v spread to every third bit (bit i to bit 3i).
std::uint64_t spread3(std::uint64_t v) {
  v &= 0xFFFF;
  v = (v | v << 16) & 0x0000FF0000FFull;
  v = (v | v << 8) & 0x00F00F00F00Full;
  v = (v | v << 4) & 0x0C30C30C30C3ull;
  v = (v | v << 2) & 0x249249249249ull;
  return v;
}

// Morton code of a key: bits 3l, 3l + 1, 3l + 2 are bit l of x, y, z, so
// (code >> 3l) & 7 is OctoMap's child index at level l (computeChildIdx:
// x 1, y 2, z 4), and sorting codes sorts the voxels depth first.
std::uint64_t morton(const octomap::OcTreeKey& k) {
  return spread3(k[0]) | spread3(k[1]) << 1 | spread3(k[2]) << 2;
}

// Sorts 64-bit values (LSD radix, 11 bits a pass; passes where every value
// has the same digit are skipped): several times faster than std::sort on
// the 10^5 Morton codes of a frame.
void radix_sort(std::vector<std::uint64_t>& v) {
  std::vector<std::uint64_t> tmp(v.size());
  constexpr unsigned kBits = 11, kBuckets = 1u << kBits;
  for (unsigned shift = 0; shift < 64; shift += kBits) {
    std::array<std::size_t, kBuckets> count{};
    for (const std::uint64_t x : v) ++count[(x >> shift) & (kBuckets - 1)];
    if (std::any_of(count.begin(), count.end(), [&](std::size_t c) { return c == v.size(); })) continue;
    std::size_t sum = 0;
    for (auto& c : count) {
      const std::size_t here = c;
      c = sum;
      sum += here;
    }
    for (const std::uint64_t x : v) tmp[count[(x >> shift) & (kBuckets - 1)]++] = x;
    v.swap(tmp);
  }
}

// Applies sorted updates (Morton code << 1 | occupied) to the subtree of
// node at depth: the children are visited once each, in order, then the
// node is pruned or takes its children's maximum, as OctoMap's
// updateNodeRecurs() does without lazy evaluation.
void apply_updates(Tree& t, octomap::OcTreeNode* node, bool just_created, unsigned depth, const std::uint64_t* b,
                   const std::uint64_t* e) {
  const unsigned tree_depth = t.getTreeDepth();
  if (depth == tree_depth) {
    t.updateNodeLogOdds(node, (*b & 1) ? t.getProbHitLog() : t.getProbMissLog());
    return;
  }
  if (!just_created && !t.nodeHasChildren(node)) {
    // A pruned node: it stands for all its voxels. Clamped, with every
    // update pushing the same way, nothing changes (OctoMap's updateNode()
    // aborts early for the same reason); otherwise split it.
    const bool all_hit = std::all_of(b, e, [](std::uint64_t c) { return (c & 1) != 0; });
    const bool all_miss = std::none_of(b, e, [](std::uint64_t c) { return (c & 1) != 0; });
    if ((all_hit && node->getLogOdds() >= t.getClampingThresMaxLog()) ||
        (all_miss && node->getLogOdds() <= t.getClampingThresMinLog()))
      return;
    t.expandNode(node);
  }
  const unsigned shift = 3 * (tree_depth - 1 - depth) + 1;
  for (const std::uint64_t* p = b; p != e;) {
    const unsigned child = static_cast<unsigned>(*p >> shift) & 7;
    const std::uint64_t* q = p + 1;
    while (q != e && (static_cast<unsigned>(*q >> shift) & 7) == child) ++q;
    bool created = false;
    if (!t.nodeChildExists(node, child)) {
      t.createNodeChild(node, child);
      created = true;
    }
    apply_updates(t, t.getNodeChild(node, child), created, depth + 1, p, q);
    p = q;
  }
  if (!t.pruneNode(node)) node->updateOccupancyChildren();
}

// A box of voxels (keys lo..lo + n - 1 on each axis) with one bit each.
class VoxelBits {
 public:
  VoxelBits(const octomap::OcTreeKey& lo, const std::array<std::uint32_t, 3>& n)
      : lo_(lo), n_(n), bits_((static_cast<std::size_t>(n[0]) * n[1] * n[2] + 63) / 64, 0) {}
  // The bit's index, or npos when the key lies outside the box.
  std::size_t index(const octomap::OcTreeKey& k) const {
    const std::uint32_t x = static_cast<std::uint32_t>(k[0] - lo_[0]), y = static_cast<std::uint32_t>(k[1] - lo_[1]),
                        z = static_cast<std::uint32_t>(k[2] - lo_[2]);
    if (x >= n_[0] || y >= n_[1] || z >= n_[2]) return npos;
    return x + static_cast<std::size_t>(n_[0]) * (y + static_cast<std::size_t>(n_[1]) * z);
  }
  bool test(std::size_t i) const { return (bits_[i >> 6] >> (i & 63) & 1) != 0; }
  // Sets the bit; true when it was clear.
  bool set(std::size_t i) {
    std::uint64_t& w = bits_[i >> 6];
    const std::uint64_t m = std::uint64_t{1} << (i & 63);
    if (w & m) return false;
    w |= m;
    return true;
  }
  static constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();

 private:
  octomap::OcTreeKey lo_;
  std::array<std::uint32_t, 3> n_;
  std::vector<std::uint64_t> bits_;
};

bool finite(double v) { return std::isfinite(v); }

}  // namespace

OctoMap3D::OctoMap3D(double resolution) : tree_(make_tree(resolution)) {}
OctoMap3D::OctoMap3D(std::unique_ptr<octomap::OcTree> tree) : tree_(std::move(tree)) {}
OctoMap3D::OctoMap3D(OctoMap3D&&) noexcept = default;
OctoMap3D& OctoMap3D::operator=(OctoMap3D&&) noexcept = default;
OctoMap3D::~OctoMap3D() = default;

OctoMap3D OctoMap3D::load(const std::filesystem::path& bt) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(bt, ec))
    throw MapError(bt, "no such OctoMap file: check the path (a .bt file written by hestia map octomap --out)");
  // readBinary prints to stderr and returns false on a bad file; it does
  // not throw. A 1 cm tree is replaced by the file's own resolution.
  auto tree = std::make_unique<Tree>(0.01);
  if (!tree->readBinary(bt.string()))
    throw MapError(bt, "not a binary OctoMap (.bt): write one with hestia map octomap --out FILE.bt");
  return OctoMap3D(std::move(tree));
}

void OctoMap3D::save(const std::filesystem::path& bt) const {
  // writeBinary prunes a copy's worth of structure in place: it is const in
  // spirit (the same occupancy), so cast away const for it.
  if (!const_cast<octomap::OcTree&>(*tree_).writeBinary(bt.string()))
    throw MapError(bt, "cannot write the OctoMap: check that the folder exists and is writable");
}

InsertStats OctoMap3D::insert(const std::vector<Point3>& points, const SensorPose& pose, const InsertOptions& o) {
  for (double v : {pose.x, pose.y, pose.z, pose.roll, pose.pitch, pose.yaw})
    if (!finite(v)) throw std::invalid_argument("sensor pose must be six finite numbers (x, y, z, roll, pitch, yaw)");
  if (!finite(o.max_range)) throw std::invalid_argument("max range must be a finite number (metres; <= 0: none)");
  if (!(o.downsample >= 0) || !finite(o.downsample))
    throw std::invalid_argument("downsample must be a finite number >= 0 (metres)");
  if (o.ray_cache_stop < 0)
    throw std::invalid_argument("ray cache stop must be >= 0 (voxels in a row; 0: trace every beam whole)");
  const auto t0 = std::chrono::steady_clock::now();
  InsertStats st;
  st.points = points.size();
  octomap::Pointcloud cloud;
  cloud.reserve(points.size());
  if (o.downsample > 0) {
    // One point per cube, keyed by the cube's integer coordinates.
    const double inv = 1.0 / o.downsample;
    std::unordered_set<std::uint64_t> seen;
    seen.reserve(points.size() / 4 + 16);
    for (const auto& p : points) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
      const auto k = [&](float v) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v * inv)) & 0x1FFFFF); };
      const std::uint64_t key = k(p.x) | (k(p.y) << 21) | (k(p.z) << 42);
      if (seen.insert(key).second) cloud.push_back(p.x, p.y, p.z);
    }
  } else {
    for (const auto& p : points)
      if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) cloud.push_back(p.x, p.y, p.z);
  }
  st.inserted = cloud.size();
  const octomap::pose6d frame(pose.x, pose.y, pose.z, pose.roll, pose.pitch, pose.yaw);
  if (o.method == InsertMethod::RayCache && insert_ray_cache(cloud, frame, o)) {
    // done
  } else if (o.discretize && o.free_ray_cube > tree_->getResolution()) {
    insert_coarse_rays(cloud, frame, o);
  } else {
    // lazy_eval: inner nodes are updated once at the end instead of after
    // every voxel (same leaves, measured faster: docs/benchmarks.md).
    tree_->insertPointCloud(cloud, octomap::point3d(0, 0, 0), frame, o.max_range > 0 ? o.max_range : -1.0, true,
                            o.discretize);
    tree_->updateInnerOccupancy();
  }
  st.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

void OctoMap3D::insert_coarse_rays(const octomap::Pointcloud& cloud, const octomath::Pose6D& frame,
                                   const InsertOptions& o) {
  octomap::OcTree& t = *tree_;
  const octomap::point3d origin = frame.trans();
  const double max_range = o.max_range > 0 ? o.max_range : std::numeric_limits<double>::infinity();
  octomap::KeySet occupied, free_cells, cubes;
  const double inv = 1.0 / o.free_ray_cube;
  octomap::KeyRay ray;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const octomap::point3d p = frame.transform(cloud[i]);
    const octomap::point3d d = p - origin;
    const double range = d.norm();
    octomap::point3d end = p;
    if (range > max_range) {
      end = origin + d * static_cast<float>(max_range / range);
    } else {
      octomap::OcTreeKey k;
      if (t.coordToKeyChecked(p, k)) occupied.insert(k);
    }
    // One beam per coarse cube of beam ends (cube keys reuse OcTreeKey's
    // three 16-bit fields, offset so that negative cubes fit).
    const auto cube = [&](float v) { return static_cast<octomap::key_type>(static_cast<int>(std::floor(v * inv)) + 32768); };
    if (!cubes.insert(octomap::OcTreeKey(cube(end.x()), cube(end.y()), cube(end.z()))).second) continue;
    if (t.computeRayKeys(origin, end, ray)) free_cells.insert(ray.begin(), ray.end());
    if (range > max_range) {
      octomap::OcTreeKey k;
      if (t.coordToKeyChecked(end, k)) free_cells.insert(k);
    }
  }
  for (const auto& k : free_cells)
    if (!occupied.count(k)) t.updateNode(k, false, true);
  for (const auto& k : occupied) t.updateNode(k, true, true);
  t.updateInnerOccupancy();
}

bool OctoMap3D::insert_ray_cache(const octomap::Pointcloud& cloud, const octomath::Pose6D& frame,
                                 const InsertOptions& o) {
  Tree& t = static_cast<Tree&>(*tree_);
  const double res = t.getResolution();
  // The same arithmetic as OctoMap's insertPointCloud + computeUpdate: the
  // points moved into the map frame (float), the range test on the float
  // norm, cut beams ending at origin + direction * max_range.
  const octomap::point3d origin = frame.transform(octomap::point3d(0, 0, 0));
  octomap::OcTreeKey key_origin;
  if (!t.coordToKeyChecked(origin, key_origin)) return false;
  std::vector<octomap::point3d> ends;
  std::vector<char> hit;
  ends.reserve(cloud.size());
  hit.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const octomap::point3d p = frame.transform(cloud[i]);
    if (o.max_range <= 0.0 || (p - origin).norm() <= o.max_range) {
      ends.push_back(p);
      hit.push_back(1);
    } else {
      ends.push_back(origin + (p - origin).normalized() * static_cast<float>(o.max_range));
      hit.push_back(0);
    }
  }
  // The box of keys the beams can touch: the sensor +- the range, or (whole
  // beams) the box of every end.
  std::array<long, 3> lo{}, hi{};
  for (unsigned a = 0; a < 3; ++a) lo[a] = hi[a] = key_origin[a];
  if (o.max_range > 0) {
    const long r = static_cast<long>(std::ceil(o.max_range / res)) + 2;
    for (unsigned a = 0; a < 3; ++a) {
      lo[a] -= r;
      hi[a] += r;
    }
  } else {
    for (const auto& p : ends)
      for (unsigned a = 0; a < 3; ++a) {
        const long k = static_cast<long>(std::floor(p(a) / res)) + 32768;
        lo[a] = std::min(lo[a], k - 2);
        hi[a] = std::max(hi[a], k + 2);
      }
  }
  std::array<std::uint32_t, 3> n{};
  double volume = 1;
  for (unsigned a = 0; a < 3; ++a) {
    // At the edge of the tree's key range the box would be cut and beams
    // could leave it: let OctoMap do those (it checks every key).
    if (lo[a] < 0 || hi[a] > 65535) return false;
    n[a] = static_cast<std::uint32_t>(hi[a] - lo[a] + 1);
    volume *= n[a];
  }
  if (volume > static_cast<double>(1u << 28)) return false;  // a bit grid over 32 MB: let OctoMap do it
  const octomap::OcTreeKey key_lo(static_cast<octomap::key_type>(lo[0]), static_cast<octomap::key_type>(lo[1]),
                                  static_cast<octomap::key_type>(lo[2]));
  VoxelBits carved(key_lo, n), occupied(key_lo, n);
  std::vector<std::uint64_t> updates;  // Morton code << 1 | occupied
  updates.reserve(ends.size() / 2 + 1024);

  // Occupied ends first, so that a free voxel can be told from an occupied
  // one when the updates are listed.
  for (std::size_t i = 0; i < ends.size(); ++i) {
    if (!hit[i]) continue;
    octomap::OcTreeKey k;
    if (!t.coordToKeyChecked(ends[i], k)) continue;
    const std::size_t idx = occupied.index(k);
    if (idx != VoxelBits::npos && occupied.set(idx)) updates.push_back(morton(k) << 1 | 1);
  }

  // Each beam traced from its end back to the sensor (Amanatides & Woo, as
  // OctoMap's computeRayKeys but reversed): the voxels after the end voxel
  // up to the sensor's voxel are carved, unless the beam first runs into
  // ray_cache_stop voxels in a row that this frame has carved already. The
  // box holds every beam (with a margin for rounding), so the bit index
  // moves by a stride per step.
  const int stop = o.ray_cache_stop;
  const std::ptrdiff_t stride[3] = {1, static_cast<std::ptrdiff_t>(n[0]),
                                    static_cast<std::ptrdiff_t>(n[0]) * static_cast<std::ptrdiff_t>(n[1])};
  const std::size_t idx_origin = carved.index(key_origin);
  const auto carve = [&](std::size_t idx, const octomap::OcTreeKey& k) {
    if (!carved.set(idx)) return true;
    if (!occupied.test(idx)) updates.push_back(morton(k) << 1);
    return false;
  };
  for (const auto& end : ends) {
    octomap::OcTreeKey key_end;
    if (!t.coordToKeyChecked(end, key_end) || key_end == key_origin) continue;
    std::size_t idx = carved.index(key_end);
    if (idx == VoxelBits::npos) continue;
    octomap::point3d direction = origin - end;
    const float length = static_cast<float>(direction.norm());
    direction /= length;
    int step[3];
    double t_max[3], t_delta[3];
    for (unsigned ax = 0; ax < 3; ++ax) {
      step[ax] = direction(ax) > 0 ? 1 : direction(ax) < 0 ? -1 : 0;
      if (step[ax] != 0) {
        double border = t.keyToCoord(key_end[ax]);
        border += static_cast<float>(step[ax] * res * 0.5);
        t_max[ax] = (border - end(ax)) / direction(ax);
        t_delta[ax] = res / std::fabs(direction(ax));
      } else {
        t_max[ax] = t_delta[ax] = std::numeric_limits<double>::max();
      }
    }
    // The walk in scalars (the hot loop: arrays indexed by the axis went
    // through memory), choosing the axis exactly as computeRayKeys does.
    double tx = t_max[0], ty = t_max[1], tz = t_max[2];
    const double dx = t_delta[0], dy = t_delta[1], dz = t_delta[2];
    const std::ptrdiff_t ix = step[0] * stride[0], iy = step[1] * stride[1], iz = step[2] * stride[2];
    int kx = key_end[0], ky = key_end[1], kz = key_end[2];
    int run = 0;
    for (;;) {
      if (tx < ty ? tx < tz : false) {
        kx += step[0];
        idx = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(idx) + ix);
        tx += dx;
      } else if (!(tx < ty) && ty < tz) {
        ky += step[1];
        idx = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(idx) + iy);
        ty += dy;
      } else {
        kz += step[2];
        idx = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(idx) + iz);
        tz += dz;
      }
      if (idx == idx_origin) break;
      // Rounding can step past the sensor's voxel: stop there.
      if (std::min(std::min(tx, ty), tz) > length) break;
      const octomap::OcTreeKey k(static_cast<octomap::key_type>(kx), static_cast<octomap::key_type>(ky),
                                 static_cast<octomap::key_type>(kz));
      if (carve(idx, k)) {
        if (stop > 0 && ++run >= stop) break;
      } else {
        run = 0;
      }
    }
    carve(idx_origin, key_origin);  // OctoMap's beams include the sensor's voxel
  }
  radix_sort(updates);
  if (!updates.empty()) {
    bool created = false;
    octomap::OcTreeNode* root = t.root_for_update(created);
    apply_updates(t, root, created, 0, updates.data(), updates.data() + updates.size());
  }
  return true;
}

VoxelAgreement compare_voxels(const OctoMap3D& reference, const OctoMap3D& other) {
  const octomap::OcTree& a = reference.tree();
  const octomap::OcTree& b = other.tree();
  if (std::abs(a.getResolution() - b.getResolution()) > 1e-12)
    throw std::invalid_argument("compare_voxels needs two maps of the same resolution");
  const double res = a.getResolution();
  VoxelAgreement v;
  // Every voxel of every known leaf of `from`, with its state in `to`.
  const auto walk = [res](const octomap::OcTree& from, const octomap::OcTree& to, auto&& visit) {
    for (auto it = from.begin_leafs(), end = from.end_leafs(); it != end; ++it) {
      const bool occ = from.isNodeOccupied(*it);
      const double size = it.getSize();
      const int n = std::max(1, static_cast<int>(std::lround(size / res)));
      const octomap::point3d c = it.getCoordinate();
      const double x0 = c.x() - size / 2 + res / 2, y0 = c.y() - size / 2 + res / 2, z0 = c.z() - size / 2 + res / 2;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          for (int k = 0; k < n; ++k) {
            const octomap::OcTreeNode* m = to.search(x0 + i * res, y0 + j * res, z0 + k * res);
            visit(occ, m ? std::optional<bool>(to.isNodeOccupied(m)) : std::nullopt);
          }
    }
  };
  walk(a, b, [&](bool occ, std::optional<bool> there) {
    ++v.reference_known;
    if (!there)
      ++v.reference_only;
    else if (*there == occ)
      ++v.same;
    else
      ++v.flipped;
  });
  walk(b, a, [&](bool, std::optional<bool> there) {
    ++v.other_known;
    if (!there) ++v.other_only;
  });
  v.union_known = v.reference_known + v.other_only;
  return v;
}

double OctoMap3D::free_volume() const {
  double v = 0;
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it)
    if (!tree_->isNodeOccupied(*it)) v += std::pow(it.getSize(), 3);
  return v;
}

double OctoMap3D::occupied_volume() const {
  double v = 0;
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it)
    if (tree_->isNodeOccupied(*it)) v += std::pow(it.getSize(), 3);
  return v;
}

double OctoMap3D::resolution() const { return tree_->getResolution(); }
std::size_t OctoMap3D::leaf_count() const { return tree_->getNumLeafNodes(); }
std::size_t OctoMap3D::memory_bytes() const { return tree_->memoryUsage(); }

bool OctoMap3D::bounds(Point3& min, Point3& max) const {
  if (tree_->size() == 0) return false;
  double x0 = 0, y0 = 0, z0 = 0, x1 = 0, y1 = 0, z1 = 0;
  tree_->getMetricMin(x0, y0, z0);
  tree_->getMetricMax(x1, y1, z1);
  min = {static_cast<float>(x0), static_cast<float>(y0), static_cast<float>(z0)};
  max = {static_cast<float>(x1), static_cast<float>(y1), static_cast<float>(z1)};
  return true;
}

CellState OctoMap3D::state(double x, double y, double z) const {
  const octomap::OcTreeNode* n = tree_->search(x, y, z);
  if (!n) return CellState::Unknown;
  return tree_->isNodeOccupied(n) ? CellState::Occupied : CellState::Free;
}

OccupancyMap OctoMap3D::project(double z_min, double z_max) const {
  if (!finite(z_min) || !finite(z_max) || !(z_min < z_max))
    throw std::invalid_argument("height band must be two finite numbers z_min < z_max (metres)");
  const double res = tree_->getResolution();
  MapMetadata meta;
  meta.resolution = res;
  Point3 lo, hi;
  if (!bounds(lo, hi)) return OccupancyMap(cv::Mat(1, 1, CV_8SC1, cv::Scalar(-1)), meta);
  // The grid's cells are the octree's voxel columns: align the origin with
  // a voxel boundary (OctoMap voxels are [k * res, (k + 1) * res)).
  const double ox = std::floor(lo.x / res + 1e-6) * res, oy = std::floor(lo.y / res + 1e-6) * res;
  const int cols = std::max(1, static_cast<int>(std::lround((hi.x - ox) / res + 0.49)));
  const int rows = std::max(1, static_cast<int>(std::lround((hi.y - oy) / res + 0.49)));
  meta.origin = {ox, oy, 0};
  cv::Mat v(rows, cols, CV_8SC1, cv::Scalar(-1));
  const octomap::point3d bmin(static_cast<float>(lo.x + res / 4), static_cast<float>(lo.y + res / 4),
                              static_cast<float>(std::max(static_cast<double>(lo.z), z_min)));
  const octomap::point3d bmax(static_cast<float>(hi.x - res / 4), static_cast<float>(hi.y - res / 4),
                              static_cast<float>(std::min(static_cast<double>(hi.z), z_max)));
  if (bmin.z() > bmax.z()) return OccupancyMap(v, meta);
  for (auto it = tree_->begin_leafs_bbx(bmin, bmax), end = tree_->end_leafs_bbx(); it != end; ++it) {
    const double half = it.getSize() / 2;
    const double cz = it.getZ();
    if (cz + half <= z_min || cz - half >= z_max) continue;
    const bool occ = tree_->isNodeOccupied(*it);
    const int c0 = static_cast<int>(std::floor((it.getX() - half - ox) / res + 1e-6));
    const int c1 = static_cast<int>(std::floor((it.getX() + half - ox) / res - 1e-6));
    const int r0 = static_cast<int>(std::floor((it.getY() - half - oy) / res + 1e-6));
    const int r1 = static_cast<int>(std::floor((it.getY() + half - oy) / res - 1e-6));
    for (int r = std::max(0, r0); r <= std::min(rows - 1, r1); ++r)
      for (int c = std::max(0, c0); c <= std::min(cols - 1, c1); ++c) {
        std::int8_t& cell = v.at<std::int8_t>(rows - 1 - r, c);  // row 0 at the top (largest y)
        if (occ)
          cell = 100;
        else if (cell == -1)
          cell = 0;
      }
  }
  return OccupancyMap(v, meta);
}

}  // namespace hestia::navigation
