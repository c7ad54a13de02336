// Time zones for the rules: a house's tasks are written in its own local
// time (a timezone/1 fact, an IANA name such as 'Europe/Berlin'), the
// engine counts seconds since the Unix epoch (UTC).
//
// Contract
// - The zone rules are the system's tz database (/usr/share/zoneinfo, the
//   Debian package tzdata) read through Howard Hinnant's date library
//   (libhowardhinnant-date-dev, built to use the OS database). No
//   setenv("TZ") and no localtime(): safe from any thread.
// - Times are seconds since the Unix epoch; offsets are seconds east of
//   UTC (Europe/Berlin: 3600 in winter, 7200 in summer).
// - A wall time ("local seconds": a local date and clock time counted as
//   if it were UTC) that a change skips (02:30 on the March change in
//   Berlin) is taken as the same time of the offset before the gap
//   (03:30 local); one that happens twice (02:30 on the October change)
//   is the first of the two.
// - Throws std::invalid_argument naming the zone for a name the database
//   does not have.
#pragma once

#include <string>

namespace hestia::kb {

// True if `zone` names a zone of the tz database.
bool valid_time_zone(const std::string& zone);
// The offset from UTC in `zone` at `utc` (seconds since the epoch).
long utc_offset(const std::string& zone, double utc);
// The UTC time of a wall time in `zone` (see the contract for gaps and folds).
double local_to_utc(const std::string& zone, double local);
// The machine's zone: TZ if it is set and names a zone (":Europe/Berlin"
// or "Europe/Berlin"), else /etc/localtime's, else "UTC". Read once.
const std::string& machine_time_zone();

}  // namespace hestia::kb
