// hestia log: the history of every change to the dynamic state.
#include <CLI/CLI.hpp>
#include <iomanip>
#include <iostream>
#include <limits>
#include <stdexcept>

#include "answers.hpp"
#include "command.hpp"
#include "retention.hpp"
#include "text_width.hpp"
#include "time_text.hpp"
#include "subcommand.hpp"

namespace hestia::controller::commands::log {
namespace {

struct PruneArgs {
  KbOptions kb;
  std::string older_than = "90d";
  std::string max_size = "256MiB";
};

struct LogArgs {
  KbOptions kb;
  std::string since;
  std::size_t limit = 1000;
  CLI::App* prune = nullptr;
  PruneArgs p;
};

// hestia log prune: the retention policy once (StateStore::prune_events).
int cmd_prune(const PruneArgs& a, std::ostream& out, std::ostream& err) {
  Command c(a.kb, out, err);
  const double now = kb::KnowledgeBase::now();
  const kb::Retention r = retention_from(a.older_than, "--older-than", a.max_size, "--max-size", now);
  const kb::PrunedEvents p = c.kb(/*writes=*/true).prune_events(r, now);
  if (c.json_mode())
    out << pruned_json(p).dump() << "\n";
  else
    out << pruned_text(p) << "\n";
  return kOk;
}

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
  if (c.json_mode()) {
    out << log_json(store, since, a.limit).dump() << "\n";
    return kOk;
  }
  if (store)
    for (const kb::Event& ev : store->events(since, a.limit))
      out << pad(iso_time(ev.time), kIsoTimeWidth) << "  #" << pad(std::to_string(ev.seq), 5) << pad(ev.kind, 16)
          << pad(ev.subject, 20) << ev.detail << "\n";
  return kOk;
}

}  // namespace

Registered add(CLI::App& cmd) {
  auto a = std::make_shared<LogArgs>();
  cmd.add_option("--since", a->since, "only changes at or after this time: epoch seconds, "
                                       "2026-12-13T09:00 (UTC), or an age such as 2h");
  cmd.add_option("--limit", a->limit, "at most this many entries")->capture_default_str();
  add_kb_options(&cmd, a->kb);
  a->prune = cmd.add_subcommand("prune", "Apply the retention policy once: delete events older than an age, "
                                         "then the oldest while the log is over a size");
  a->prune->add_option("--older-than", a->p.older_than,
                       "delete events older than this: an age (90d, 12h), a time (2026-12-01, UTC), or none")
      ->capture_default_str();
  a->prune->add_option("--max-size", a->p.max_size,
                       "then delete the oldest events while the log (its records' bytes) is over this: "
                       "256MiB, 100MB, 1G, or none")
      ->capture_default_str();
  add_kb_options(a->prune, a->p.kb);
  a->prune->footer(
      "Seqs are never reused; one log_pruned record says what went. `hestia serve` applies the same\n"
      "policy at start and every hour (--log-max-age, --log-max-size).\n"
      "Example: hestia log prune --older-than 30d --max-size 100MB --state /tmp/state.db --json");
  return {[a](std::ostream& out, std::ostream& err) {
            return a->prune->parsed() ? cmd_prune(a->p, out, err) : cmd_log(*a, out, err);
          },
          {}, a};
}

}  // namespace hestia::controller::commands::log
