// Hazard shapes as terms, text and JSON: see hazard_shapes.hpp.
#include "hazard_shapes.hpp"

#include "hestia/kb/hazard_shape_json.hpp"
#include "time_text.hpp"

#include <cmath>
#include <map>
#include <exception>
#include <sstream>

namespace hestia::controller {

using kb::Value;

json shape_json(const Value& s) {
  try {
    return kb::shape_to_json<json>(kb::shape_from_term(s));
  } catch (const kb::ShapeError&) {
    return {{"shape", "other"}, {"term", s.to_prolog()}};
  }
}

json marked_hazard_json(const std::string& id, const std::string& kind, const std::string& room,
                        const Value& shape) {
  json j{{"id", id}, {"kind", kind}, {"room", room}, {"origin", "marked"}, {"source", "facts"}};
  j.update(shape_json(shape));
  j["confidence"] = 1.0;
  j["time"] = nullptr;
  return j;
}

json observed_hazard_json(const kb::HazardRecord& h) {
  json j{{"id", h.id}, {"kind", h.kind}, {"room", h.room}, {"origin", "observed"},
         {"source", h.source.empty() ? json(nullptr) : json(h.source)}};
  j.update(kb::shape_to_json<json>(h.shape));
  j["confidence"] = h.confidence;
  j["time"] = time_json(h.time);
  return j;
}

std::vector<kb::HazardRecord> with_store_records(const kb::KnowledgeBase& kb, std::vector<kb::HazardRecord> out) {
  if (const kb::StateStore* store = kb.store()) {
    std::map<std::string, kb::HazardRecord> stored;
    for (auto& h : store->hazards()) stored.emplace(h.id, std::move(h));
    for (auto& h : out)
      if (auto it = stored.find(h.id); it != stored.end()) {
        h.source = it->second.source;
        h.time = it->second.time;
      }
  }
  return out;
}

}  // namespace hestia::controller
