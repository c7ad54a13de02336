// Hazard shapes between the knowledge base (Prolog terms), perception
// (hestia::perception::Zone) and JSON (internal to the `hestia` application).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "hestia/kb/knowledge_base.hpp"
#include "hestia/kb/state_store.hpp"
#include "hestia/kb/value.hpp"

namespace hestia::controller {

// JSON of a shape term: kb::shape_to_json (hazard_shape_json.hpp) of a valid
// shape; anything else {"shape":"other","term"} (only a marked hazard can
// have one: the facts' hazard/4 shapes are not checked when they load).
json shape_json(const kb::Value& shape);

// The one JSON object of a hazard, in every command that prints one
// (docs/json.md):
//   {"id","kind","room","origin","source", the shape's fields
//    ("shape":"circle","center":[x,y],"radius":r, ...), "confidence","time"}
// Marked (house facts): origin "marked", source "facts", confidence 1,
// time null. Observed: origin "observed", the record's source (null if
// empty: not known where it was asked) and time as iso_time() (null if 0).
// Commands add their own fields after these (hazards: "age_s", "status").
json marked_hazard_json(const std::string& id, const std::string& kind, const std::string& room,
                        const kb::Value& shape);
json observed_hazard_json(const kb::HazardRecord& h);

// The observed hazards the engine holds (kb::api::observed_hazards: the
// ones the facts support, without source and time), each given the source
// and time of its state-store record (left as they are without one).
std::vector<kb::HazardRecord> with_store_records(const kb::KnowledgeBase& kb, std::vector<kb::HazardRecord> observed);


}  // namespace hestia::controller
