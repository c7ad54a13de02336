// Times as users give them and read them (internal to the `hestia`
// application).
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>

// iso_time(t): the one formatter of a time in JSON and text, e.g.
// 2026-12-13T16:50:00Z (with a fraction, ...:00.5Z, only when it has one).
// It lives in the controller library, whose run events need it too.
#include "hestia/controller/clock.hpp"

namespace hestia::controller {

// A time in JSON: iso_time(t), or null for t <= 0, which the rules and the
// store use for "never" (a door nobody set).
nlohmann::ordered_json time_json(double t);

// The widest text iso_time() writes (to the millisecond,
// 2026-12-13T16:50:00.125Z): a table column of times is this wide, so that
// the columns after it line up whether a time has a fraction or not.
inline constexpr std::size_t kIsoTimeWidth = 24;

// Parses a time given by a user: seconds since the epoch ("1765650000"),
// ISO 8601 in UTC ("2026-12-13", "2026-12-13T16:50", "...:30Z", with a
// fraction "...:30.5Z", as iso_time() writes it), or an age
// ("90s", "15m", "2h", "3d": that long before now). Throws
// std::invalid_argument naming the text.
double parse_time(const std::string& text, double now);

// An age as people read it: "12 s", "5 min", "3 h", "2 d".
std::string age_text(double seconds);

}  // namespace hestia::controller
