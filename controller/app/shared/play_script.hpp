// Shared by hestia run and hestia demo (internal to the `hestia` application):
// the timeline printers and playing a script with a temporary state file.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>

#include "command.hpp"
#include "hestia/controller/scheduler.hpp"

namespace hestia::controller {

// "HH:MM:SS  kind       message", one line per entry, the time in the
// house's time zone (TimelineEntry::utc_offset), as the rules read tasks.
class TextTimeline : public TimelineSink {
 public:
  explicit TextTimeline(std::ostream& out) : out_(out) {}
  void entry(const TimelineEntry& e) override;

 protected:
  std::ostream& out_;
};

// One JSON object per line: {"time" (iso_time in the house's time zone,
// with its offset: 2026-12-13T08:50:00+01:00; ...Z in UTC), "time_epoch"
// (seconds since the epoch), "kind","subject","message",...detail}.
class JsonTimeline : public TimelineSink {
 public:
  explicit JsonTimeline(std::ostream& out) : out_(out) {}
  void entry(const TimelineEntry& e) override;

 private:
  std::ostream& out_;
};

json entry_json(const TimelineEntry& e);

// Opens the knowledge base (a temporary state file, removed afterwards,
// unless --state is given), reads `script` and plays it into `sink` on a
// simulated clock. `after` runs with the knowledge base still open. Errors
// are thrown, for the boundary to report (errors.hpp): a ScriptError for a
// bad script, the knowledge base's own, InputError for a bad run.
void play_script(const KbOptions& kb, const std::string& script, std::ostream& out, std::ostream& err,
                 TimelineSink& sink, const std::function<void(Command&, const RunSummary&)>& after);

}  // namespace hestia::controller
