// Times as ISO 8601 text: see clock.hpp.
#include "hestia/controller/clock.hpp"

#include <cmath>
#include <ctime>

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

}  // namespace hestia::controller
