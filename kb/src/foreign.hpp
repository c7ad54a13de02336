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

// The first number written with a quote in Prolog text (outside quotes
// and comments): a 0'c character code or a Radix'Digits number, which
// SWI-Prolog 9.0.4's reader can mishandle (limit_scan.cpp): its byte
// offset, a code (char_code, radix_number) and the message that refuses
// it. Thread-safe.
struct QuotedNumber {
  std::size_t offset;
  const char* code;
  const char* message;
};
std::optional<QuotedNumber> first_quoted_number(std::string_view text);
}  // namespace hestia::kb
