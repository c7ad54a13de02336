// Times as users give them and read them (internal to the `hestia`
// application).
#pragma once

#include <string>

namespace hestia::controller {

// Seconds since the Unix epoch as ISO 8601 UTC, e.g. 2026-12-13T16:50:00Z.
std::string iso_time(double t);
// Parses a time given by a user: seconds since the epoch ("1765650000"),
// ISO 8601 in UTC ("2026-12-13", "2026-12-13T16:50", "...:30Z"), or an age
// ("90s", "15m", "2h", "3d": that long before now). Throws
// std::invalid_argument naming the text.
double parse_time(const std::string& text, double now);

// An age as people read it: "12 s", "5 min", "3 h", "2 d".
std::string age_text(double seconds);

}  // namespace hestia::controller
