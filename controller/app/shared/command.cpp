#include <CLI/CLI.hpp>
#include "command.hpp"
#include "hestia/kb/api.hpp"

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

json diagnostic_json(const kb::Diagnostic& d) {
  return {{"file", d.file},
          {"line", d.line},
          {"col", d.column},
          {"severity", kb::Diagnostic::severity_name(d.severity)},
          {"code", d.code},
          {"message", d.message}};
}

kb::KnowledgeBase& Command::kb(bool writes) {
  if (kb_) return *kb_;
  kb::KnowledgeBase::Options opt;
  opt.facts.assign(o_.facts.begin(), o_.facts.end());
  opt.read_only = !writes;
  try {
    opt.state = o_.state;
    opt.default_state = true;  // without --state: the house's own state file
    kb_ = std::make_unique<kb::KnowledgeBase>(opt);
  } catch (const kb::FactsError& fe) {
    json diags = json::array();
    for (const auto& d : fe.diagnostics()) {
      err_ << d.to_string() << "\n";
      diags.push_back(diagnostic_json(d));
    }
    err_ << "hestia: the facts have errors; fix them and run again (`hestia check` lists them)\n";
    if (o_.json) out_ << json{{"error", "invalid_facts"}, {"diagnostics", diags}}.dump() << "\n";
    throw Reported{kInputError};
  } catch (const kb::StateError& se) {
    fail(se);
  } catch (const kb::PrologError& pe) {
    fail(pe);
  } catch (const kb::Error& e) {
    fail("input", e.what(), kInputError);
  }
  for (const auto& d : kb_->warnings()) err_ << d.to_string() << "\n";
  return *kb_;
}

void Command::fail(const kb::StateError& e) {
  fail(std::string("state_") + kb::to_string(e.code()), e.what(), kInputError);
}

void Command::fail(const std::string& code, const std::string& message, int exit_code) {
  err_ << "hestia: error: " << message << "\n";
  if (o_.json) out_ << json{{"error", code}, {"message", message}}.dump() << "\n";
  throw Reported{exit_code};
}

void Command::fail(const kb::PrologError& e) {
  const Value& f = e.formal();
  json j{{"error", e.formal_name().empty() ? "prolog_error" : e.formal_name()}, {"message", e.what()}};
  std::string human = e.what();
  if (e.formal_name() == "existence_error" && f.args().size() == 2 && f.args()[0].is_atom()) {
    const std::string& kind = f.args()[0].as_atom();
    const std::string name = f.args()[1].is_atom() ? f.args()[1].as_atom() : f.args()[1].to_prolog();
    j["error"] = "unknown_" + kind;
    j[kind] = name;
    j["suggestions"] = suggestions(kind, name);
    human = "unknown " + kind + " '" + name + "'";
    const auto& s = j["suggestions"];
    if (!s.empty()) {
      human += "; did you mean ";
      for (std::size_t i = 0; i < s.size(); ++i) human += (i ? ", " : "") + s[i].get<std::string>();
      human += "?";
    } else if (kind == "node" || kind == "door") {
      human += std::string("; `hestia query '") + (kind == "door" ? "door(D)" : "node(N)") +
               "'` lists the known ones";
    }
  }
  err_ << "hestia: error: " << human << "\n";
  if (o_.json) out_ << j.dump() << "\n";
  throw Reported{kInputError};
}

json Command::suggestions(const std::string& kind, const std::string& name) {
  json s = json::array();
  for (const auto& c : kb::api::suggestions(kb::Engine::instance(), kind, name)) s.push_back(c);
  return s;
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
