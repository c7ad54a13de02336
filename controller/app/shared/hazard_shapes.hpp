// Hazard shapes between the knowledge base (Prolog terms), perception
// (hestia::perception::Zone) and JSON (internal to the `hestia` application).
#pragma once

#include <optional>
#include <string>

#include "command.hpp"
#include "hestia/kb/value.hpp"

namespace hestia::controller {

// JSON of a shape term: kb::shape_to_json (hazard_shape_json.hpp) of a valid
// shape; anything else {"shape":"other","term"}.
json shape_json(const kb::Value& shape);


}  // namespace hestia::controller
