// Registration of the foreign predicates the rule modules call. Internal
// to hestia::kb; Engine calls these once, before PL_initialise.
#pragma once

#include <cstddef>
#include <optional>
#include <string_view>

namespace hestia::kb {
void register_graph_predicates();   // module hestia_graph (routing.pl)
void register_limit_predicates();   // module facts (facts.pl)
void register_zone_predicates();    // module zone (zone.pl)

// The byte offset of the first 0'c character code in Prolog text (outside
// quotes and comments), which SWI-Prolog 9.0.4's reader can mishandle
// (limit_scan.cpp), and the message that refuses it. Thread-safe.
std::optional<std::size_t> first_char_code(std::string_view text);
const char* char_code_message();
}  // namespace hestia::kb
