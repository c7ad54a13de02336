// hestia door: a door's state, made durable in the state file before the
// knowledge base sees it.
#include <CLI/CLI.hpp>
#include <iostream>
#include <string>

#include "command.hpp"
#include "time_text.hpp"
#include "hestia/kb/api.hpp"
#include "subcommand.hpp"

namespace hestia::controller::commands::door {
namespace {

using kb::Value;

struct DoorArgs {
  KbOptions kb;
  std::string action, door, source = "cli";
};

int cmd_door(const DoorArgs& a, std::ostream& out, std::ostream& err) {
  Command c(a.kb, out, err);
  kb::KnowledgeBase& kb = c.kb(/*writes=*/true);
  const std::string state = a.action == "close" ? "closed" : a.action;
  const std::string previous = kb::api::door_state(kb.engine(), a.door).state;
  const double now = kb::KnowledgeBase::now();
  const std::int64_t seq = kb.set_door_state(a.door, state, a.source, now);
  if (c.json_mode()) {
    out << json{{"door", a.door}, {"state", state}, {"previous", previous}, {"source", a.source},
                {"time", iso_time(now)}, {"seq", seq}}
               .dump()
        << "\n";
  } else {
    out << a.door << ": " << previous << " -> " << state << " (event " << seq << ", saved in "
        << kb.store()->path().string() << ")\n";
  }
  return kOk;
}

}  // namespace

Registered add(CLI::App& cmd) {
  auto a = std::make_shared<DoorArgs>();
  cmd.add_option("ACTION", a->action, "open, close or unknown")
      ->required()
      ->check(CLI::IsMember({"open", "close", "unknown"}));
  cmd.add_option("DOOR", a->door, "the door, e.g. door_one")->required();
  cmd.add_option("--source", a->source, "who says so, recorded in the log")->capture_default_str();
  add_kb_options(&cmd, a->kb);
  cmd.footer("Example: hestia door close door_one --state /tmp/state.db");
  return {[a](std::ostream& out, std::ostream& err) { return cmd_door(*a, out, err); }, {}, a};
}

}  // namespace hestia::controller::commands::door
