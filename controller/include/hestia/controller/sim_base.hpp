// A simulated kinematic robot base that follows a list of waypoints.
//
// Contract
// - Units: metres, radians, seconds; map frame (REP-103: yaw
//   counter-clockwise from +x). Poses are where the base's centre is.
// - Kinematics: the base turns in place at `turn_rate` towards the next
//   waypoint, then drives straight to it at `speed`; there is no
//   acceleration, so a step of dt seconds is exact and a run is repeatable
//   to the bit. At the last waypoint it turns to that waypoint's own yaw
//   (the one the caretaker chose); at earlier ones it only passes through.
// - Thread safety: none (one controller owns one base).
// - Throws std::invalid_argument from the constructor for a speed or turn
//   rate that is not a finite number > 0, and from step() for a negative
//   or non-finite dt.
#pragma once

#include <string>
#include <vector>

namespace hestia::controller {

struct Pose {
  double x = 0, y = 0, yaw = 0;
};

struct Target {
  std::string node;  // the route node this waypoint belongs to
  Pose pose;
};

struct BaseConfig {
  double speed = 0.5;      // m/s
  double turn_rate = 1.0;  // rad/s
};

class SimBase {
 public:
  SimBase(Pose start, BaseConfig config);

  // Replaces the waypoints still to be reached (an empty list stops).
  void follow(std::vector<Target> targets);
  void stop() { follow({}); }

  // Moves for dt seconds; returns the waypoints reached meanwhile, in order.
  std::vector<Target> step(double dt);

  const Pose& pose() const { return pose_; }
  bool idle() const { return targets_.empty(); }
  const std::vector<Target>& remaining() const { return targets_; }
  double odometer() const { return odometer_; }  // metres driven so far
  const BaseConfig& config() const { return config_; }

 private:
  Pose pose_;
  BaseConfig config_;
  std::vector<Target> targets_;
  double odometer_ = 0;
};

// An angle in (-pi, pi].
double wrap_angle(double a);

}  // namespace hestia::controller
