// Times as users give them and read them: see time_text.hpp.
#include "time_text.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <sstream>
#include <exception>
#include <stdexcept>

namespace hestia::controller {

nlohmann::ordered_json time_json(double t) {
  return t > 0 ? nlohmann::ordered_json(iso_time(t)) : nlohmann::ordered_json(nullptr);
}

double parse_time(const std::string& text, double now) {
  auto bad = [&] {
    return std::invalid_argument("'" + text +
                                 "' is not a time: give seconds since the epoch, an ISO date "
                                 "such as 2026-12-13T09:00 (UTC), or an age such as 15m, 2h, 3d");
  };
  if (text.empty()) throw bad();
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == text.size() && std::isfinite(v)) return v;
  if (used > 0 && used + 1 == text.size() && v >= 0) {
    switch (text.back()) {
      case 's': return now - v;
      case 'm': return now - v * 60;
      case 'h': return now - v * 3600;
      case 'd': return now - v * 86400;
      default: break;
    }
  }
  std::tm tm{};
  std::string t = text;
  if (!t.empty() && (t.back() == 'Z' || t.back() == 'z')) t.pop_back();
  // A fraction of a second after the seconds (iso_time() writes one for a
  // simulated run's ticks): ".5", ".125".
  double fraction = 0;
  if (const auto dot = t.rfind('.'); dot != std::string::npos && dot + 1 < t.size() &&
                                     std::count(t.begin(), t.end(), ':') == 2 && t.rfind(':') < dot &&
                                     t.find_first_not_of("0123456789", dot + 1) == std::string::npos) {
    fraction = std::stod("0" + t.substr(dot));
    t.erase(dot);
  }
  const char* end = nullptr;
  for (const char* fmt : {"%Y-%m-%dT%H:%M:%S", "%Y-%m-%dT%H:%M", "%Y-%m-%d %H:%M:%S", "%Y-%m-%d %H:%M", "%Y-%m-%d"}) {
    tm = std::tm{};
    end = strptime(t.c_str(), fmt, &tm);
    if (end && *end == '\0') return static_cast<double>(timegm(&tm)) + fraction;
  }
  throw bad();
}

std::string age_text(double s) {
  std::ostringstream o;
  if (!std::isfinite(s)) return "-";
  if (s < 0) s = 0;
  if (s < 120)
    o << static_cast<long long>(s) << " s";
  else if (s < 7200)
    o << static_cast<long long>(s / 60) << " min";
  else if (s < 172800)
    o << static_cast<long long>(s / 3600) << " h";
  else
    o << static_cast<long long>(s / 86400) << " d";
  return o.str();
}

}  // namespace hestia::controller
