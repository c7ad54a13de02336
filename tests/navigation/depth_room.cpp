#include "depth_room.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hestia::navigation::test {

Room one_box_room() { return {{{-3, -2.5, 0}, {3, 2.5, 2.5}}, {{{0.5, 0.0, 0}, {1.5, 1.0, 0.8}}}}; }

Room living_room() {
  Room r = one_box_room();
  r.furniture = {
      {{1.0, 0.2, 0.70}, {2.2, 1.0, 0.75}},     // table top
      {{1.0, 0.2, 0.0}, {1.06, 0.26, 0.70}},    // its four legs
      {{2.14, 0.2, 0.0}, {2.2, 0.26, 0.70}},
      {{1.0, 0.94, 0.0}, {1.06, 1.0, 0.70}},
      {{2.14, 0.94, 0.0}, {2.2, 1.0, 0.70}},
      {{-1.5, 1.6, 0.0}, {0.5, 2.5, 0.45}},     // sofa seat
      {{-1.5, 2.2, 0.45}, {0.5, 2.5, 0.9}},     // sofa back
      {{2.6, -2.0, 0.0}, {3.0, 0.0, 1.8}},      // shelf against the east wall
      {{-3.0, -2.5, 0.0}, {-2.4, -1.9, 0.9}},   // cupboard in the south-west corner
      {{0.2, -1.0, 0.0}, {0.65, -0.55, 0.45}},  // chair seat
      {{0.2, -1.0, 0.45}, {0.25, -0.55, 0.95}}, // chair back
      {{-0.8, -0.6, 0.0}, {-0.4, -0.2, 0.3}},   // a box on the floor
  };
  return r;
}

SensorPose camera_pose(double x, double y, double z, double yaw, double down) {
  // R = Rz(yaw) Ry(pitch) Rx(roll); an optical frame looking along map x is
  // roll -pi/2, yaw -pi/2; tilting it down turns about its own x axis.
  return {x, y, z, -M_PI / 2 - down, 0, -M_PI / 2 + yaw};
}

DepthFrame render(const Room& room, const SensorPose& pose, int width, int height, bool noise, std::uint32_t seed) {
  DepthFrame f;
  f.pose = pose;
  f.width = width;
  f.height = height;
  const double fx = 525.0 * width / 640.0, cx = width / 2.0, cy = height / 2.0;
  const double cr = std::cos(pose.roll), sr = std::sin(pose.roll), cp = std::cos(pose.pitch),
               sp = std::sin(pose.pitch), cyw = std::cos(pose.yaw), syw = std::sin(pose.yaw);
  const double R[3][3] = {{cyw * cp, cyw * sp * sr - syw * cr, cyw * sp * cr + syw * sr},
                          {syw * cp, syw * sp * sr + cyw * cr, syw * sp * cr - cyw * sr},
                          {-sp, cp * sr, cp * cr}};
  const double o[3] = {pose.x, pose.y, pose.z};
  f.points.reserve(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  std::uint32_t rng = seed;
  const auto next = [&rng] {
    rng = rng * 1664525u + 1013904223u;
    return rng;
  };
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      if ((next() >> 24) < 3) {
        const float nan = std::numeric_limits<float>::quiet_NaN();
        f.points.push_back({nan, nan, nan});
        continue;
      }
      const double dc[3] = {(u - cx) / fx, (v - cy) / fx, 1.0};  // optical frame, z = 1
      double d[3];
      for (int i = 0; i < 3; ++i) d[i] = R[i][0] * dc[0] + R[i][1] * dc[1] + R[i][2] * dc[2];
      // The walls: the nearest exit of the room along the ray.
      double t = std::numeric_limits<double>::infinity();
      for (int i = 0; i < 3; ++i)
        if (d[i] != 0) t = std::min(t, std::max((room.inside.lo[i] - o[i]) / d[i], (room.inside.hi[i] - o[i]) / d[i]));
      // The furniture (slab tests).
      for (const Box& b : room.furniture) {
        double t0 = 0, t1 = t;
        for (int i = 0; i < 3 && t0 <= t1; ++i) {
          if (d[i] == 0) {
            if (o[i] < b.lo[i] || o[i] > b.hi[i]) t0 = t1 + 1;
            continue;
          }
          double a = (b.lo[i] - o[i]) / d[i], c = (b.hi[i] - o[i]) / d[i];
          if (a > c) std::swap(a, c);
          t0 = std::max(t0, a);
          t1 = std::min(t1, c);
        }
        if (t0 <= t1 && t0 > 0) t = t0;
      }
      if (noise) {
        // Two uniforms summed: a cheap bell around 0 with unit variance.
        const double g = ((next() >> 8) / 16777216.0 + (next() >> 8) / 16777216.0 - 1.0) * std::sqrt(6.0);
        t += g * (0.0012 + 0.0019 * (t - 0.4) * (t - 0.4));  // t is the depth: the ray's z is 1
      }
      f.points.push_back({static_cast<float>(dc[0] * t), static_cast<float>(dc[1] * t), static_cast<float>(t)});
    }
  return f;
}

std::vector<SensorPose> living_room_walk(int frames) {
  std::vector<SensorPose> out;
  double x = -2.4, y = -1.8, yaw = 0.6;
  for (int i = 0; i < frames; ++i) {
    out.push_back(camera_pose(x, y, 1.1, yaw, 0.26));
    x += 0.04 * std::cos(yaw);
    y += 0.04 * std::sin(yaw);
    yaw += 1.5 * M_PI / 180;
  }
  return out;
}

}  // namespace hestia::navigation::test
