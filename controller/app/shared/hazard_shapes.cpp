// Hazard shapes as terms, text and JSON: see hazard_shapes.hpp.
#include "hazard_shapes.hpp"

#include "hestia/kb/hazard_shape_json.hpp"

#include <cmath>
#include <exception>
#include <sstream>

namespace hestia::controller {

using kb::Value;

json shape_json(const Value& s) {
  try {
    return kb::shape_to_json(kb::shape_from_term(s));
  } catch (const kb::ShapeError&) {
    return {{"shape", "other"}, {"term", s.to_prolog()}};
  }
}

}  // namespace hestia::controller
