// Superficial Object Detector (SOD, thesis 4.3.2.2): hazard spheres for
// small dangerous things a 2D detector finds in the colour image (knives,
// sockets, an oven) that are too small or flat for the OGT.
//
// For each detection, the finite points of the registered organized cloud
// inside its pixel box are taken (in the map frame); their median centroid
// (the per-axis median: robust to the background points a box always
// holds) is the sphere's centre; points farther than `gate` from it are
// dropped as background; the radius is the largest extent of the rest
// (max - min over x, y, z) divided by 2 times `scale`, at least min_radius.
//
// Contract: pixel boxes are [x0, x1) x [y0, y1) in the image the cloud is
// registered with (column, row), clipped to it; the cloud must be organized.
// Units metres, map frame. Never throws for bad data: a detection with too
// few points is skipped and listed in `skipped` with a reason.
// std::invalid_argument for invalid parameters or an unorganized cloud.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "hestia/perception/cloud.hpp"
#include "hestia/perception/zones.hpp"

namespace hestia::perception {

struct Detection {
  std::string label;  // semantic class: knife, socket, oven, ...
  double score = 1.0;  // the detector's confidence, [0, 1]
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // pixels
};

// Where detections come from: a JSON file (the CLI), or a network behind
// this interface. The frame is the registered organized cloud.
class Detector {
 public:
  virtual ~Detector() = default;
  virtual std::vector<Detection> detect(const Cloud& frame) = 0;
};

struct SodParams {
  double scale = 1.2;          // thesis: "how much surrounding of the object is included"
  double gate = 0.5;           // m from the median centroid
  double min_radius = 0.05;    // m
  std::size_t min_points = 10;
  double min_score = 0.0;      // detections scoring less are skipped
};

struct SodResult {
  std::vector<Zone> zones;  // spheres; kind = label, confidence = score
  std::vector<std::string> skipped;
};

SodResult detect_superficial(const Cloud& cloud, const SensorPose& pose, const std::vector<Detection>& detections,
                             const SodParams& params = {});

}  // namespace hestia::perception
