// Hazard shapes between the knowledge base (Prolog terms), perception
// (hestia::perception::Zone) and JSON (internal to the `hestia` application).
#pragma once

#include <optional>
#include <string>

#include "command.hpp"
#include "hestia/kb/value.hpp"

namespace hestia::controller {

// JSON of a shape term: {"shape":"box","center":[x,y,z],"size":[sx,sy,sz],"yaw"},
// {"shape":"sphere","center","radius"}, {"shape":"circle","center":[x,y],"radius"},
// {"shape":"polygon","points":[[x,y],...]}; anything else {"shape":"other","term"}.
json shape_json(const kb::Value& shape);

// Parses stored shape text into a term (through the engine's reader); nullopt
// if it does not parse.
std::optional<kb::Value> parse_shape(kb::Engine& e, const std::string& text);


}  // namespace hestia::controller
