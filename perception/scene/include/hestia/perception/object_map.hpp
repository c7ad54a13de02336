// The semantic object map of thesis 4.2.4 (Algorithms 2-4): objects located
// from per-frame label probabilities (a scene classifier's output) and
// registered point clouds, without a 2D detector's boxes.
//
// Per label, a hysteresis cycle: when the label's probability exceeds th1
// for more than max_n_det successive frames, the object is in view and the
// frames' clouds are accumulated into it; when it falls below th2 for more
// than max_n_cut frames, it has left the view, and the points of the
// accumulated cloud inside the current frame's bounding box (which no
// longer shows the object) are cut away; that box is first shrunk on the
// side the camera moves towards (Algorithm 2) so that a late detection of
// the disappearance does not cut the object itself. Instances of one class
// are told apart at activation (Algorithm 3): the current cloud's bounding
// box must intersect an instance's, and the nearest centroid wins; else a
// new instance starts.
//
// Differences from the thesis, on purpose: a label missing from a frame's
// label set counts as probability 0 (the thesis only visits labels present);
// Algorithm 2 uses each axis' own normalised score (the thesis prints
// norm_x for all three, a typo); accumulated clouds are thinned with a
// voxel grid (PCL VoxelGrid, `voxel` metres) to bound memory; the floor
// (below floor_z in the map frame) is left out of them.
//
// Contract: clouds in the sensor frame with their pose (map frame, metres).
// Not thread-safe (one ObjectMap per thread). std::invalid_argument for bad
// parameters or probabilities outside [0, 1].
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "hestia/perception/cloud.hpp"

namespace hestia::perception {

struct ObjectMapParams {
  double th1 = 0.6;    // activation threshold
  double th2 = 0.2;    // deactivation threshold (< th1)
  int max_n_det = 1;   // frames above th1 ignored before activation (false peaks)
  int max_n_cut = 1;   // frames below th2 ignored before the cut
  double coef = 4.0;   // Algorithm 2: the cut shrinks by norm x length / coef
  double voxel = 0.02; // m
  int stride = 2;      // every stride-th row and column of each frame is used
  // m: points of a frame below this map z (the floor) are not accumulated;
  // negative keeps them (the thesis accumulates whole frames, which leaves
  // the floor seen around an object in its box).
  double floor_z = 0.03;
};

struct MappedObject {
  std::string label;
  int instance = 0;  // 1, 2, ... per label
  Point3 min, max;   // axis-aligned bounding box, map frame
  std::size_t points = 0;
};

class ObjectMap {
 public:
  explicit ObjectMap(const ObjectMapParams& params = {});
  ~ObjectMap();
  ObjectMap(const ObjectMap&) = delete;
  ObjectMap& operator=(const ObjectMap&) = delete;

  // One frame: its cloud (sensor frame), pose, and label probabilities.
  void add_frame(const Cloud& cloud, const SensorPose& pose, const std::map<std::string, double>& labels);
  // Objects with points, by label then instance.
  std::vector<MappedObject> objects() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hestia::perception
