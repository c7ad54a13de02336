// Prolog values as JSON, for --json output.
//
// atoms and strings -> JSON strings; integers and floats -> numbers (a big
// integer -> its digits as a string, non-finite floats -> null); lists ->
// arrays; unbound variables -> null; other compound terms ->
// {"functor": name, "args": [...]}.
#pragma once

#include <nlohmann/json.hpp>

#include "hestia/kb/value.hpp"

namespace hestia::controller {

nlohmann::ordered_json to_json(const kb::Value& v);

}  // namespace hestia::controller
