#include <CLI/CLI.hpp>
#include "command.hpp"

#include "json_value.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <ctime>
#include <iostream>
#include <stdexcept>

namespace hestia::controller {

using kb::Value;

void add_kb_options(CLI::App* cmd, KbOptions& o) {
  // One value per --facts, so that positionals after it stay positionals
  // (`people identify --facts F IMAGE`); repeat it for several.
  cmd->add_option("--facts", o.facts,
                  "facts file, or folder of .pl files; repeatable (default: the thesis house)")
      ->allow_extra_args(false);
  cmd->add_option("--state", o.state,
                  "state file of the robot's door states, hazards and sightings "
                  "(default: the house's own, $XDG_DATA_HOME/hestia/houses/<folder>-<hash>/state.db)");
  cmd->add_flag("--json", o.json, "print the answer as one JSON value");
}

void add_run_kb_options(CLI::App* cmd, KbOptions& o) {
  add_kb_options(cmd, o);
  cmd->get_option("--state")->description(
      "keep the run's state (door changes, hazards, sightings, every decision) in this file; "
      "default: a temporary one, removed afterwards");
  cmd->get_option("--json")->description("print one JSON object per line");
}

kb::KnowledgeBase& Command::kb(bool writes) {
  if (kb_) return *kb_;
  kb::KnowledgeBase::Options opt;
  opt.facts.assign(o_.facts.begin(), o_.facts.end());
  opt.read_only = !writes;
  opt.state = o_.state;
  opt.default_state = true;  // without --state: the house's own state file
  kb_ = std::make_unique<kb::KnowledgeBase>(opt);
  for (const auto& d : kb_->warnings()) err_ << d.to_string() << "\n";
  return *kb_;
}

std::optional<std::vector<double>> parse_number_list(const std::string& text, std::size_t n) {
  std::vector<double> v;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      return std::nullopt;
    }
    while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
    if (used != item.size() || !std::isfinite(x)) return std::nullopt;
    v.push_back(x);
  }
  if (v.size() != n) return std::nullopt;
  return v;
}

}  // namespace hestia::controller
