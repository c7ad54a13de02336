// hestia log: the history of every change to the dynamic state.
#include <CLI/CLI.hpp>
#include <iomanip>
#include <iostream>
#include <limits>
#include <stdexcept>

#include "command.hpp"
#include "state_json.hpp"
#include "text_width.hpp"
#include "time_text.hpp"
#include "subcommand.hpp"

namespace hestia::controller::commands::log {
namespace {

struct LogArgs {
  KbOptions kb;
  std::string since;
  std::size_t limit = 1000;
};

int cmd_log(const LogArgs& a, std::ostream& out, std::ostream& err) {
  Command c(a.kb, out, err);
  double since = -std::numeric_limits<double>::infinity();
  if (!a.since.empty()) {
    try {
      since = parse_time(a.since, kb::KnowledgeBase::now());
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what(), "`hestia log --help` shows the forms of a time");
    }
  }
  const kb::StateStore* store = c.kb().store();
  json list = json::array();
  if (store) {
    for (const kb::Event& ev : store->events(since, a.limit)) {
      if (c.json_mode()) {
        list.push_back(event_json(ev));
      } else {
        out << pad(iso_time(ev.time), kIsoTimeWidth) << "  #" << pad(std::to_string(ev.seq), 5) << pad(ev.kind, 16) << pad(ev.subject, 20)
            << ev.detail << "\n";
      }
    }
  }
  if (c.json_mode()) out << list.dump() << "\n";
  return kOk;
}

}  // namespace

Registered add(CLI::App& cmd) {
  auto a = std::make_shared<LogArgs>();
  cmd.add_option("--since", a->since, "only changes at or after this time: epoch seconds, "
                                       "2026-12-13T09:00 (UTC), or an age such as 2h");
  cmd.add_option("--limit", a->limit, "at most this many entries")->capture_default_str();
  add_kb_options(&cmd, a->kb);
  return {[a](std::ostream& out, std::ostream& err) { return cmd_log(*a, out, err); }, {}, a};
}

}  // namespace hestia::controller::commands::log
