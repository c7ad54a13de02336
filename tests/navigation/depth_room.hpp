// Synthetic depth frames of furnished rooms, for the OctoMap agreement test
// and bench/nav_bench.cpp (both insert them; nothing else uses them).
//
// A room is an axis-aligned box (the inside of its walls, floor and
// ceiling) with axis-aligned boxes of furniture in it, in the map frame
// (metres, z up). render() casts one ray per pixel of a pinhole camera
// (fx = fy = 525 at 640 px wide, the principal point at the centre) and
// returns the hit points in the camera's optical frame (z forward, x right,
// y down), organized row by row, about 1 % NaN (no return) and, if asked,
// Kinect-like depth noise (sigma = 1.2 mm + 1.9 mm * (z - 0.4 m)^2, along
// the ray). Deterministic for a given seed.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "hestia/navigation/octomap.hpp"

namespace hestia::navigation::test {

struct Box {
  std::array<double, 3> lo{}, hi{};  // metres, map frame
};

struct Room {
  Box inside;                  // walls, floor and ceiling
  std::vector<Box> furniture;  // solid boxes inside the room
};

struct DepthFrame {
  std::vector<Point3> points;  // width * height, optical frame
  SensorPose pose;             // of the optical frame in the map frame
  int width = 0, height = 0;
};

// 6 m x 5 m x 2.5 m (x in [-3, 3], y in [-2.5, 2.5]) with one 1 m box:
// the scene of nav_bench's single-frame rows.
Room one_box_room();
// The same room furnished: a table on four legs, a sofa, a shelf against a
// wall, a cupboard, a chair and a box on the floor.
Room living_room();

// The pose of an optical frame at (x, y, z) looking along yaw (radians from
// map x, counter-clockwise) and pitched down by `down` radians.
SensorPose camera_pose(double x, double y, double z, double yaw, double down);

DepthFrame render(const Room& room, const SensorPose& pose, int width, int height, bool noise,
                  std::uint32_t seed = 12345);

// A robot's walk through living_room() at 1.1 m camera height, 15 degrees
// down: `frames` poses along an arc, 4 cm and 1.5 degrees apart (a robot at
// 0.8 m/s turning 30 degrees/s, seen at 20 frames per second).
std::vector<SensorPose> living_room_walk(int frames);

}  // namespace hestia::navigation::test
