// Text tables aligned by what a terminal shows, not by bytes (internal to
// the `hestia` application). Names in the facts are UTF-8 (`salón`,
// "María", "José Núñez"): std::setw counts bytes, so a column after such a
// name would start one column early per accented letter.
//
// Contract
// - display_width(): the terminal columns `text` (UTF-8) takes, as
//   wcwidth(3) in a UTF-8 locale says: combining marks and zero-width
//   characters 0, East Asian wide and fullwidth characters (and emoji) 2,
//   others 1. A byte that does not start a valid UTF-8 sequence counts 1
//   (terminals draw one replacement glyph); control characters count 0.
// - pad() / pad_left(): `text` followed (preceded) by spaces up to `width`
//   columns; text already that wide or wider is returned unchanged, never
//   cut, as std::setw does.
// - Thread safety: all may run on several threads at once.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace hestia::controller {

std::size_t display_width(std::string_view text);

// Left-aligned in a column `width` terminal columns wide.
std::string pad(std::string_view text, std::size_t width);
// Right-aligned in a column `width` terminal columns wide.
std::string pad_left(std::string_view text, std::size_t width);

}  // namespace hestia::controller
