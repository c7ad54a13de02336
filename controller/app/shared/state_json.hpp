// The JSON of the robot's dynamic state, one shape for `hestia state --json`
// and the service's GET /api/v1/state and /api/v1/doors, and of an event
// log record, one shape for `hestia log --json` and the service's event
// stream (docs/json.md).
#pragma once

#include <nlohmann/json.hpp>

#include "hestia/kb/api.hpp"
#include "hestia/kb/knowledge_base.hpp"

namespace hestia::controller {

// {"door","state","source","time"}; time is ISO 8601 UTC or null.
nlohmann::ordered_json door_json(const kb::api::DoorStatus& d);
// {"doors","hazards","people","objects"}: what `hestia state --json` prints.
// Reads the engine (and the store, for who saw each hazard); thread-safe as
// KnowledgeBase is.
nlohmann::ordered_json state_json(kb::KnowledgeBase& kb);
// {"seq","time","kind","subject","detail"}: one record of `hestia log
// --json`; detail is the record's JSON object (its text as a string if it
// is not JSON), time ISO 8601 UTC.
nlohmann::ordered_json event_json(const kb::Event& ev);

}  // namespace hestia::controller
