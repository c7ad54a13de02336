// Playing a task script on the simulated base: see play_script.hpp.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>

#include "hestia/controller/script.hpp"
#include "play_script.hpp"
#include "temp_dir.hpp"
#include "text_width.hpp"
#include "time_text.hpp"

namespace hestia::controller {

namespace fs = std::filesystem;

void TextTimeline::entry(const TimelineEntry& e) {
  out_ << clock_text(e.time, e.utc_offset) << "  " << pad(e.kind, 9) << "  " << e.message << "\n";
}

json entry_json(const TimelineEntry& e) {
  json j{{"time", iso_time(e.time, e.utc_offset)}, {"time_epoch", e.time}, {"kind", e.kind}, {"subject", e.subject}, {"message", e.message}};
  for (auto& [k, v] : e.detail.items())
    if (!j.contains(k)) j[k] = v;
  return j;
}

void JsonTimeline::entry(const TimelineEntry& e) { out_ << entry_json(e).dump() << "\n"; }

void play_script(const KbOptions& kbo, const std::string& script, std::ostream& out, std::ostream& err,
                 TimelineSink& sink, const std::function<void(Command&, const RunSummary&)>& after) {
  std::optional<TempDir> tmp;
  KbOptions o = kbo;
  if (o.state.empty()) {
    tmp.emplace("hestia-run", "for the run's state file", "; pass --state FILE");
    o.state = (tmp->path() / "state.db").string();
  }
  Command c(o, out, err);
  kb::KnowledgeBase& kb = c.kb(/*writes=*/true);
  Script s = load_script(kb.engine(), script);  // a ScriptError is reported at the boundary (errors.hpp)
  for (const auto& w : s.warnings) err << w.to_string() << "\n";
  SimClock clock(s.start);
  RunSummary summary;
  try {
    Controller ctl(kb, clock, std::move(s), sink);
    summary = ctl.run();
  } catch (const std::invalid_argument& ia) {
    throw InputError("input", ia.what());
  }
  after(c, summary);
}

}  // namespace hestia::controller
