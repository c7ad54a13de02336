// The simulated base: turn in place, then drive straight (see sim_base.hpp).
#include "hestia/controller/sim_base.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace hestia::controller {

namespace {
// Closer than this (metres, radians) is there: keeps float residue from
// making the base creep or spin.
constexpr double kEps = 1e-9;

bool positive(double v) { return std::isfinite(v) && v > 0; }
}  // namespace

double wrap_angle(double a) {
  a = std::remainder(a, 2 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2 * std::numbers::pi : a;
}

SimBase::SimBase(Pose start, BaseConfig config) : pose_(start), config_(config) {
  if (!positive(config.speed))
    throw std::invalid_argument("the base's speed must be a number of m/s greater than 0");
  if (!positive(config.turn_rate))
    throw std::invalid_argument("the base's turn rate must be a number of rad/s greater than 0");
}

void SimBase::follow(std::vector<Target> targets) { targets_ = std::move(targets); }

std::vector<Target> SimBase::step(double dt) {
  if (!(std::isfinite(dt) && dt >= 0)) throw std::invalid_argument("a time step must be a number of seconds >= 0");
  std::vector<Target> reached;
  double budget = dt;
  // Turns towards `heading` with the time left; true when it faces it.
  auto turn_to = [&](double heading) {
    const double err = wrap_angle(heading - pose_.yaw);
    if (std::abs(err) <= kEps) return true;
    const double need = std::abs(err) / config_.turn_rate;
    if (need > budget) {
      pose_.yaw = wrap_angle(pose_.yaw + std::copysign(config_.turn_rate * budget, err));
      budget = 0;
      return false;
    }
    pose_.yaw = wrap_angle(heading);
    budget -= need;
    return true;
  };
  while (!targets_.empty() && budget > 0) {
    const Target& t = targets_.front();
    const double dx = t.pose.x - pose_.x, dy = t.pose.y - pose_.y;
    const double dist = std::hypot(dx, dy);
    if (dist > kEps) {
      if (!turn_to(std::atan2(dy, dx))) break;
      const double need = dist / config_.speed;
      if (need > budget) {
        const double d = config_.speed * budget;
        pose_.x += dx / dist * d;
        pose_.y += dy / dist * d;
        odometer_ += d;
        budget = 0;
        break;
      }
      pose_.x = t.pose.x;
      pose_.y = t.pose.y;
      odometer_ += dist;
      budget -= need;
    }
    if (targets_.size() == 1 && !turn_to(t.pose.yaw)) break;
    reached.push_back(t);
    targets_.erase(targets_.begin());
  }
  return reached;
}

}  // namespace hestia::controller
