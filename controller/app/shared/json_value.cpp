#include "json_value.hpp"

#include <cmath>

namespace hestia::controller {

nlohmann::ordered_json to_json(const kb::Value& v) {
  using K = kb::Value::Kind;
  switch (v.kind()) {
    case K::Variable: return nullptr;
    case K::Integer: return v.as_int();
    case K::BigInteger: return v.text();
    case K::Float: {
      double d = v.as_double();
      return std::isfinite(d) ? nlohmann::ordered_json(d) : nlohmann::ordered_json(nullptr);
    }
    case K::Atom: return v.as_atom();
    case K::String: return v.as_string();
    case K::List: {
      auto a = nlohmann::ordered_json::array();
      for (const auto& item : v.as_list()) a.push_back(to_json(item));
      return a;
    }
    case K::Compound: {
      auto args = nlohmann::ordered_json::array();
      for (const auto& a : v.args()) args.push_back(to_json(a));
      return {{"functor", v.functor()}, {"args", std::move(args)}};
    }
  }
  return nullptr;
}

}  // namespace hestia::controller
