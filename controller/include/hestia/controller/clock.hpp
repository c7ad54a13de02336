// The controller's clock: the real one, or a simulated one that jumps to
// whatever time it is asked to wait for.
//
// Contract
// - Times are seconds since the Unix epoch (UTC), as doubles.
// - SimClock never sleeps: sleep_until(t) sets now() to t (or leaves it if
//   t is earlier), so a simulated run is as fast as its computations and
//   gives the same answers every time. RealClock::sleep_until blocks the
//   calling thread.
// - ScaledClock is the real clock run `speed` times faster from a chosen
//   start (hestia serve --sim --speed): its sleep_until blocks for the
//   wall time that takes, and interrupt() ends every wait at once.
// - Thread safety: a Clock is used by one thread at a time, except
//   ScaledClock, whose now(), interrupt() and interrupted() may be called
//   from any thread.
// - Nothing here throws but std::bad_alloc.
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace hestia::controller {

// A time (seconds since the Unix epoch) as ISO 8601 UTC: the one form of a
// time in every JSON Hestia prints (docs/json.md).
// Whole seconds read 2026-12-16T09:00:00Z; a time with a fraction of a
// second (a simulated run's ticks) gets it to the millisecond, trailing
// zeros dropped: 2026-12-16T09:00:00.5Z, ...:00.125Z. A time that is not
// finite is "?". Pure: safe from any thread.
std::string iso_time(double t);
// The same time in a zone `utc_offset` seconds east of UTC (the house's
// local time, kb/time_zone.hpp): 2026-12-16T10:00:00+01:00; offset 0 is
// iso_time(t), with its Z. Pure: safe from any thread.
std::string iso_time(double t, long utc_offset);

class Clock {
 public:
  virtual ~Clock() = default;
  virtual double now() const = 0;
  virtual void sleep_until(double t) = 0;
};

class SimClock final : public Clock {
 public:
  explicit SimClock(double start) : t_(start) {}
  double now() const override { return t_; }
  void sleep_until(double t) override {
    if (t > t_) t_ = t;
  }

 private:
  double t_;
};

class RealClock final : public Clock {
 public:
  double now() const override {
    using namespace std::chrono;
    return duration<double>(system_clock::now().time_since_epoch()).count();
  }
  void sleep_until(double t) override {
    const double wait = t - now();
    if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
  }
};

// now() = start + speed * (wall seconds since construction), on the
// system clock: with speed 1 and start = the time now, it is the real
// clock (and follows its adjustments). sleep_until(t) waits the wall time
// until now() reaches t, or until interrupt(); a time already passed
// returns at once.
class ScaledClock final : public Clock {
 public:
  // Throws std::invalid_argument for a speed that is not a finite number > 0.
  ScaledClock(double start, double speed);
  double now() const override;
  void sleep_until(double t) override;
  // Ends the current wait and every later one at once (for a stop).
  void interrupt();
  bool interrupted() const;
  double speed() const { return speed_; }

 private:
  using Wall = std::chrono::system_clock;
  double start_, speed_;
  Wall::time_point wall0_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  bool interrupted_ = false;
};

}  // namespace hestia::controller
