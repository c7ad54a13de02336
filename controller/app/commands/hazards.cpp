// hestia hazards: every hazard, marked or observed, with source, room, age
// and whether it has expired (the time to live is hazards:hazard_status/5).
#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "subcommand.hpp"
#include "hazard_shapes.hpp"
#include "hestia/kb/hazard_shape_json.hpp"
#include "time_text.hpp"

#include <cmath>
#include <iomanip>
#include <iostream>

namespace hestia::controller::commands::hazards {
namespace {

struct HazardsArgs {
  KbOptions kb;
  bool expire = false;  // remove the expired observed hazards from the state file
  double ttl = -1;      // seconds; < 0: hazard_ttl/2
};

}  // namespace

using kb::Value;

int cmd_hazards(const HazardsArgs& a, std::ostream& out, std::ostream& err) {
  Command c(a.kb, out, err);
  kb::KnowledgeBase& kb = c.kb(/*writes=*/a.expire);
  kb::Engine& e = kb.engine();
  const double now = kb::KnowledgeBase::now();
  const Value opts = a.ttl >= 0 ? Value::list({Value::compound("ttl", {Value::real(a.ttl)})}) : Value::list({});
  json list = json::array();
  try {
    for (const auto& s : e.query("house:hazard(Id, K, R, Shape)")) {
      json j = marked_hazard_json(s["Id"].as_atom(), s["K"].as_atom(), s["R"].as_atom(), s["Shape"]);
      j["age_s"] = nullptr;
      j["status"] = "marked";
      j["expires_in_s"] = nullptr;
      list.push_back(j);
    }
    if (const kb::StateStore* store = kb.store()) {
      for (const kb::HazardRecord& h : store->hazards()) {
        json j = observed_hazard_json(h);
        j["age_s"] = now - h.time;
        std::string status = "not_loaded";  // kept in the store, refused by the facts (see warnings)
        json left = nullptr;
        if (auto st = e.first("catch(hazard_status(Id, T, Now, O, S), error(existence_error(hazard, _), _), fail)",
                              {{"Id", Value::atom(h.id)}, {"T", Value::real(h.time)}, {"Now", Value::real(now)},
                               {"O", opts}})) {
          const Value& v = (*st)["S"];
          if (v.is_atom()) {
            status = v.as_atom();
          } else {
            status = "live";
            left = v.args().at(0).as_double();
          }
        }
        if (status == "expired" && a.expire) {
          kb.remove_hazard(h.id, "expiry", now);
          status = "removed";
        }
        j["status"] = status;
        j["expires_in_s"] = left;
        list.push_back(j);
      }
    }
  } catch (const kb::PrologError& ex) {
    c.fail(ex);
  } catch (const kb::StateError& ex) {
    c.fail(ex);
  }
  if (c.json_mode()) {
    out << list.dump() << "\n";
    return kOk;
  }
  if (list.empty()) {
    out << "no hazards\n";
    return kOk;
  }
  out << std::left << std::setw(16) << "id" << std::setw(12) << "kind" << std::setw(14) << "room" << std::setw(10)
      << "origin" << std::setw(12) << "source" << std::setw(8) << "age" << std::setw(18) << "status"
      << "shape\n";
  for (const auto& j : list) {
    std::string status = j["status"].get<std::string>();
    if (status == "live") status += " (" + age_text(j["expires_in_s"].get<double>()) + " left)";
    std::ostringstream shape;
    shape << j["shape"].get<std::string>();
    if (j.contains("center")) {
      shape << " at";
      for (const auto& v : j["center"]) shape << " " << std::fixed << std::setprecision(2) << v.get<double>();
    }
    out << std::setw(16) << j["id"].get<std::string>() << std::setw(12) << j["kind"].get<std::string>()
        << std::setw(14) << j["room"].get<std::string>() << std::setw(10) << j["origin"].get<std::string>()
        << std::setw(12) << (j["source"].is_null() ? std::string("-") : j["source"].get<std::string>()) << std::setw(8)
        << (j["age_s"].is_null() ? std::string("-") : age_text(j["age_s"].get<double>())) << std::setw(18) << status
        << shape.str() << "\n";
  }
  return kOk;
}

Registered add(CLI::App& cmd) {
  auto a = std::make_shared<HazardsArgs>();

  cmd.add_flag("--expire", a->expire, "remove observed hazards past their time to live from the state file");
  cmd.add_option("--ttl", a->ttl, "seconds an observed hazard lives unless seen again (default: hazard_ttl/2)")
      ->check(CLI::NonNegativeNumber);
  add_kb_options(&cmd, a->kb);
  cmd.footer("Marked hazards never expire. --json: a list of {\"id\",\"kind\",\"room\",\"origin\",\"source\",\n"
              "\"shape\" and its fields,\"confidence\",\"time\" (ISO 8601 UTC),\"age_s\",\"status\",\"expires_in_s\"}\n"
              "(docs/json.md).\n"
              "Example: hestia hazards --json");
  return {[a](std::ostream& out, std::ostream& err) { return cmd_hazards(*a, out, err); }, {}, a};
}

}  // namespace hestia::controller::commands::hazards
