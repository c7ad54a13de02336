// hestia state: the robot's current dynamic state (doors, hazards, people
// seen, objects), and --prune: drop the stored records the facts no longer
// support.
#include <CLI/CLI.hpp>
#include <iomanip>
#include <iostream>

#include "command.hpp"
#include "hazard_shapes.hpp"
#include "state_json.hpp"
#include "hestia/kb/api.hpp"
#include "text_width.hpp"
#include "time_text.hpp"
#include "subcommand.hpp"

namespace hestia::controller::commands::state {
namespace {

struct StateArgs {
  KbOptions kb;
  bool prune = false;    // remove the records the facts no longer support
  bool dry_run = false;  // with --prune: say what would go, change nothing
};

int cmd_prune(const StateArgs& a, Command& c) {
  kb::KnowledgeBase& kb = c.kb(/*writes=*/!a.dry_run);
  const std::vector<kb::KnowledgeBase::Pruned> gone = kb.prune(a.dry_run, "cli", kb::KnowledgeBase::now());
  const std::string file = kb.store() ? kb.store()->path().string() : std::string();
  if (c.json_mode()) {
    json list = json::array();
    for (const auto& p : gone) list.push_back({{"kind", p.kind}, {"id", p.id}, {"why", p.why}});
    c.out() << json{{"state", file.empty() ? json(nullptr) : json(file)}, {"dry_run", a.dry_run}, {"pruned", list}}
                   .dump()
            << "\n";
    return kOk;
  }
  if (gone.empty()) {
    c.out() << "nothing to prune: the facts support every record" << (file.empty() ? "" : " in " + file) << "\n";
    return kOk;
  }
  c.out() << (a.dry_run ? "would remove " : "removed ") << gone.size() << (gone.size() == 1 ? " record" : " records")
          << " the facts no longer support from " << file << (a.dry_run ? " (--dry-run: nothing changed)" : "")
          << ":\n";
  for (const auto& p : gone) c.out() << "  " << p.kind << " " << p.id << ": " << p.why << "\n";
  return kOk;
}

int cmd_state(const StateArgs& a, std::ostream& out, std::ostream& err) {
  Command c(a.kb, out, err);
  if (a.prune) return cmd_prune(a, c);
  kb::KnowledgeBase& kb = c.kb();
  kb::api::StateListing l = kb::api::state_listing(kb.engine());
  l.hazards = with_store_records(kb, std::move(l.hazards));  // for the text's shapes
  const json all = state_json(kb);
  const json &doors = all["doors"], &hazards = all["hazards"], &people = all["people"], &objects = all["objects"];
  if (c.json_mode()) {
    out << all.dump() << "\n";
    return kOk;
  }
  auto when = [](const json& j) { return j["time"].is_null() ? std::string("-") : j["time"].get<std::string>(); };
  out << "doors:\n";
  for (const auto& d : doors)
    out << "  " << pad(d["door"].get<std::string>(), 24) << pad(d["state"].get<std::string>(), 8)
        << pad(d["source"].get<std::string>(), 12) << when(d) << "\n";
  out << "observed hazards:" << (hazards.empty() ? " none" : "") << "\n";
  for (std::size_t i = 0; i < hazards.size(); ++i) {
    const json& h = hazards[i];
    out << "  " << h["id"].get<std::string>() << " (" << h["kind"].get<std::string>() << ") in "
        << h["room"].get<std::string>() << ", " << kb::to_term(l.hazards[i].shape).to_prolog() << ", confidence "
        << h["confidence"].get<double>() << "\n";
  }
  out << "people seen:" << (people.empty() ? " none" : "") << "\n";
  for (const auto& p : people)
    out << "  " << p["person"].get<std::string>() << " in " << p["room"].get<std::string>() << " at "
        << when(p) << "\n";
  out << "objects mapped:" << (objects.empty() ? " none" : "") << "\n";
  for (const auto& o : objects)
    out << "  " << o["id"].get<std::string>() << " (" << o["label"].get<std::string>() << ") in "
        << o["room"].get<std::string>() << "\n";
  return kOk;
}

}  // namespace

Registered add(CLI::App& cmd) {
  auto a = std::make_shared<StateArgs>();
  cmd.add_flag("--prune", a->prune,
               "remove the stored records the facts no longer support (door states of doors that are gone, "
               "hazards, sightings and objects in rooms that are gone), each logged");
  cmd.add_flag("--dry-run", a->dry_run, "with --prune: list what would be removed, change nothing")
      ->needs(cmd.get_option("--prune"));
  add_kb_options(&cmd, a->kb);
  cmd.footer("--json: {\"doors\",\"hazards\",\"people\",\"objects\"}; a hazard is the object of `hestia hazards\n"
             "--json`, times are ISO 8601 UTC (docs/json.md). With --prune:\n"
             "{\"state\",\"dry_run\",\"pruned\":[{\"kind\",\"id\",\"why\"}]}.\n"
             "Example: hestia state --prune --dry-run");
  return {[a](std::ostream& out, std::ostream& err) { return cmd_state(*a, out, err); }, {}, a};
}

}  // namespace hestia::controller::commands::state
