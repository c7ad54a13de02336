// Splitting a text at a separator (internal to the `hestia` application):
// CLI11's messages (dispatch.cpp) and the service's list parameters
// (closed=D1,D2) share it.
#pragma once

#include <string>
#include <vector>

namespace hestia::controller {

// The parts of `text` between `sep`s, in order; "" gives none, and a
// trailing separator no empty last part. `skip_empty` also drops the empty
// parts between two separators ("a,,b" -> a, b).
std::vector<std::string> split(const std::string& text, char sep, bool skip_empty = false);

}  // namespace hestia::controller
