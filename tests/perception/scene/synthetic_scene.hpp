// Synthetic depth frames with known ground truth, for the tests and the
// benchmark of hestia::perception's scene part: a floor (z = 0), optional
// walls, and boxes standing on the floor, seen by a virtual pinhole camera
// at a known pose, with Gaussian depth noise and dropped returns.
// The cloud is organized and in the camera's optical frame (x right, y down,
// z forward); `pose` (optical = true) maps it to the map frame.
#pragma once

#include <cstdint>
#include <vector>

#include "hestia/perception/cloud.hpp"

namespace hestia::testing {

struct SynthBox {
  double cx, cy, sx, sy, sz, yaw;  // metres, radians; bottom on the floor
};

// A vertical wall plane: points p with nx*x + ny*y = d (|n| = 1), from the
// floor to `height`, with an optional opening (a doorway) where the
// coordinate along the wall (-ny*x + nx*y) is in [gap_from, gap_to] and z
// is below gap_height.
struct SynthWall {
  double nx, ny, d;
  double height = 2.5;
  double gap_from = 0, gap_to = 0, gap_height = 0;
};

struct SynthScene {
  std::uint32_t width = 640, height = 480;
  double fx = 525, fy = 525;  // pixels, for 640 x 480 (scaled for other sizes)
  perception::SensorPose pose{0, 0, 1.2, 0, 0.70, 0, true};  // camera 1.2 m up, 40 degrees down
  bool floor = true;
  std::vector<SynthBox> boxes;
  std::vector<SynthWall> walls;
  double noise = 0.005;     // m, standard deviation along the ray
  double dropout = 0.02;    // share of pixels without a return
  double max_depth = 10.0;  // m
  std::uint32_t seed = 1;
};

perception::Cloud render(const SynthScene& scene);

// A doorway at the origin facing +x (as door_one of the thesis house: its
// waypoint (0, 0, yaw 0), width 0.9 m) seen from 1.5 m before it.
enum class DoorCase { Closed, Open, Occluded };
SynthScene doorway(DoorCase c, std::uint32_t width = 320, std::uint32_t height = 240);

// Three boxes of different sizes and yaws in front of the camera.
SynthScene three_boxes(std::uint32_t width = 640, std::uint32_t height = 480);

}  // namespace hestia::testing
