#include "retention.hpp"

#include <cctype>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "command.hpp"
#include "time_text.hpp"

namespace hestia::controller {

std::uint64_t parse_size(const std::string& text, const std::string& option) {
  const std::string hint = "give a size such as 256MiB, 100MB or 1G (bytes without a unit; 0: no limit)";
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    throw UsageError(option + " '" + text + "' is not a size", hint);
  }
  std::string unit;
  for (char ch : text.substr(used))
    if (!std::isspace(static_cast<unsigned char>(ch))) unit += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  double scale = 0;
  if (unit.empty() || unit == "b") scale = 1;
  else if (unit == "kb" || unit == "k") scale = 1e3;
  else if (unit == "mb" || unit == "m") scale = 1e6;
  else if (unit == "gb" || unit == "g") scale = 1e9;
  else if (unit == "kib") scale = 1024.0;
  else if (unit == "mib") scale = 1024.0 * 1024;
  else if (unit == "gib") scale = 1024.0 * 1024 * 1024;
  else throw UsageError(option + " '" + text + "': unknown unit '" + unit + "'", hint);
  const double bytes = v * scale;
  if (!std::isfinite(bytes) || bytes < 0 || bytes > 1e18)
    throw UsageError(option + " '" + text + "' is not a size from 0 to 1e18 bytes", hint);
  return static_cast<std::uint64_t>(std::llround(bytes));
}

kb::Retention retention_from(const std::string& older_than, const std::string& older_than_option,
                             const std::string& max_size, const std::string& max_size_option, double now) {
  kb::Retention r;
  if (older_than == "none") {
    r.max_age_s = std::numeric_limits<double>::infinity();
  } else {
    double before = 0;
    try {
      before = parse_time(older_than, now);
    } catch (const std::invalid_argument& e) {
      throw UsageError(older_than_option + ": " + e.what(),
                       "give an age such as 90d or 12h, a time such as 2026-12-01, or none");
    }
    r.max_age_s = now - before;
    if (!(r.max_age_s > 0))
      throw UsageError(older_than_option + " '" + older_than + "' is not in the past",
                       "give an age such as 90d, or a time before now");
  }
  r.max_bytes = max_size == "none" ? 0 : parse_size(max_size, max_size_option);
  return r;
}

nlohmann::ordered_json pruned_json(const kb::PrunedEvents& p) {
  return {{"by_age", p.by_age},           {"by_size", p.by_size},         {"through", p.through},
          {"oldest_kept", p.oldest_kept}, {"bytes_before", p.bytes_before}, {"bytes_after", p.bytes_after},
          {"seq", p.seq}};
}

std::string pruned_text(const kb::PrunedEvents& p) {
  const auto kb_text = [](std::uint64_t b) { return std::to_string((b + 512) / 1024) + " kB"; };
  std::string s = "pruned " + std::to_string(p.by_age + p.by_size) + " events (" + std::to_string(p.by_age) +
                  " too old, " + std::to_string(p.by_size) + " over the size limit); the log is " +
                  kb_text(p.bytes_after);
  s += p.oldest_kept > 0 ? ", from seq " + std::to_string(p.oldest_kept) : ", empty";
  return s;
}

}  // namespace hestia::controller
