// The event log's retention policy as users give it (hestia log prune,
// hestia serve): an age and a size in words, into a kb::Retention
// (state_store.hpp), and what a prune did, as JSON.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "hestia/kb/state_store.hpp"

namespace hestia::controller {

// A size in bytes: "1048576", "100MB" (10^6), "256MiB" (2^20), "2G", "1.5GiB";
// units B, kB/KB, MB, GB (powers of 1000) and KiB, MiB, GiB (of 1024), in
// any case. Throws UsageError naming `option` and the text.
std::uint64_t parse_size(const std::string& text, const std::string& option);

// The policy of an age ("90d", "12h", a time such as 2026-12-01: events
// before it; "none": no age limit) and a size (parse_size(); "0" or
// "none": no size limit), at `now` (seconds since the Unix epoch). Throws
// UsageError naming the option and what is wrong.
kb::Retention retention_from(const std::string& older_than, const std::string& older_than_option,
                             const std::string& max_size, const std::string& max_size_option, double now);

// {"by_age","by_size","through","oldest_kept","bytes_before","bytes_after","seq"}
// (seq: the log_pruned record, 0 if nothing was deleted).
nlohmann::ordered_json pruned_json(const kb::PrunedEvents& p);

// One line for people: "pruned 70 events (70 older than 30 d, 0 over the
// size limit); the log is 12 kB, from seq 71".
std::string pruned_text(const kb::PrunedEvents& p);

}  // namespace hestia::controller
