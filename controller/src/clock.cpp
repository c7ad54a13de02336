// Times as ISO 8601 text: see clock.hpp.
#include "hestia/controller/clock.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <stdexcept>

namespace hestia::controller {

std::string iso_time(double t) {
  if (!std::isfinite(t)) return "?";
  // Whole milliseconds first, so that 09:00:00.9996 reads 09:00:01, never
  // 09:00:00.1000.
  const double ms_total = std::round(t * 1000.0);
  const double secs_d = std::floor(ms_total / 1000.0);
  const long ms = static_cast<long>(ms_total - secs_d * 1000.0);
  const std::time_t secs = static_cast<std::time_t>(secs_d);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  std::string out = buf;
  if (ms > 0) {
    std::string frac = std::to_string(1000 + ms).substr(1);  // three digits
    while (frac.back() == '0') frac.pop_back();
    out += "." + frac;
  }
  return out + "Z";
}

std::string iso_time(double t, long utc_offset) {
  if (utc_offset == 0 || !std::isfinite(t)) return iso_time(t);
  std::string out = iso_time(t + static_cast<double>(utc_offset));
  out.pop_back();  // the Z: this is local time
  const long a = std::labs(utc_offset);
  char buf[48];  // zones are within 18 h of UTC; the size is for the compiler's range
  std::snprintf(buf, sizeof buf, "%c%02ld:%02ld", utc_offset < 0 ? '-' : '+', a / 3600 % 100, a / 60 % 60);
  return out + buf;
}

ScaledClock::ScaledClock(double start, double speed) : start_(start), speed_(speed), wall0_(Wall::now()) {
  if (!(std::isfinite(speed) && speed > 0))
    throw std::invalid_argument("the clock's speed must be a number greater than 0 (1: real time)");
}

double ScaledClock::now() const {
  return start_ + speed_ * std::chrono::duration<double>(Wall::now() - wall0_).count();
}

void ScaledClock::sleep_until(double t) {
  std::unique_lock lock(mu_);
  while (!interrupted_) {
    const double wait = (t - now()) / speed_;  // wall seconds
    if (!(wait > 0)) return;
    // At most a second at a time: the system clock may be set meanwhile.
    cv_.wait_for(lock, std::chrono::duration<double>(std::min(wait, 1.0)));
  }
}

void ScaledClock::interrupt() {
  {
    std::lock_guard lock(mu_);
    interrupted_ = true;
  }
  cv_.notify_all();
}

bool ScaledClock::interrupted() const {
  std::lock_guard lock(mu_);
  return interrupted_;
}

}  // namespace hestia::controller
