// hestia hazards: every hazard, marked or observed, with source, room, age
// and whether it has expired (the time to live is hazards:hazard_status/5).
#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "answers.hpp"
#include "command.hpp"
#include "hestia/kb/api.hpp"
#include "subcommand.hpp"
#include "hazard_shapes.hpp"
#include "hestia/kb/hazard_shape_json.hpp"
#include "text_width.hpp"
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

int cmd_hazards(const HazardsArgs& a, std::ostream& out, std::ostream& err) {
  Command c(a.kb, out, err);
  kb::KnowledgeBase& kb = c.kb(/*writes=*/a.expire);
  const json list = hazards_json(kb, kb::KnowledgeBase::now(), a.ttl >= 0 ? std::optional<double>(a.ttl) : std::nullopt,
                                 a.expire);
  if (c.json_mode()) {
    out << list.dump() << "\n";
    return kOk;
  }
  if (list.empty()) {
    out << "no hazards\n";
    return kOk;
  }
  out << pad("id", 16) << pad("kind", 12) << pad("room", 14) << pad("origin", 10) << pad("source", 12)
      << pad("age", 8) << pad("status", 18) << "shape\n";
  for (const auto& j : list) {
    std::string status = j["status"].get<std::string>();
    if (status == "live") status += " (" + age_text(j["expires_in_s"].get<double>()) + " left)";
    std::ostringstream shape;
    shape << j["shape"].get<std::string>();
    if (j.contains("center")) {
      shape << " at";
      for (const auto& v : j["center"]) shape << " " << std::fixed << std::setprecision(2) << v.get<double>();
    }
    out << pad(j["id"].get<std::string>(), 16) << pad(j["kind"].get<std::string>(), 12)
        << pad(j["room"].get<std::string>(), 14) << pad(j["origin"].get<std::string>(), 10)
        << pad(j["source"].is_null() ? std::string("-") : j["source"].get<std::string>(), 12)
        << pad(j["age_s"].is_null() ? std::string("-") : age_text(j["age_s"].get<double>()), 8) << pad(status, 18)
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
