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

json diagnostic_json(const kb::Diagnostic& d) {
  return {{"file", d.file},
          {"line", d.line},
          {"col", d.column},
          {"severity", d.severity == kb::Diagnostic::Severity::Error ? "error" : "warning"},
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
  const char* goal = kind == "door" ? "findall(D, house:door(D), Ds), topology:closest_names(N, Ds, 3, C)"
                     : kind == "node" ? "closest_nodes(N, 3, C)"
                                      : nullptr;
  if (!goal) return s;
  try {
    if (auto sol = kb::Engine::instance().first(goal, {{"N", Value::atom(name)}}))
      for (const auto& c : (*sol)["C"].as_atoms()) s.push_back(c);
  } catch (const kb::Error&) {
  }
  return s;
}

std::string number_text(const Value& v) {
  if (v.kind() == Value::Kind::Integer) return std::to_string(v.as_int());
  std::ostringstream s;
  s << v.as_double();
  return s.str();
}

std::string action_phrase(const std::string& a) {
  if (a == "cd") return "cross the door";
  if (a == "fc") return "follow the corridor";
  return a;
}

RouteAnswer find_route(kb::Engine& e, const std::string& from, const std::string& to, const Value& options) {
  RouteAnswer r;
  r.from = from;
  r.to = to;
  const kb::Bindings b{{"F", Value::atom(from)}, {"T", Value::atom(to)}, {"O", options}};
  if (auto sol = e.first("route(F, T, route(P, A, D, C), O)", b)) {
    r.found = true;
    r.path = (*sol)["P"].as_atoms();
    r.actions = (*sol)["A"].as_atoms();
    r.directions = (*sol)["D"].as_atoms();
    r.cost = (*sol)["C"];
  } else if (auto bl = e.first("route_blockers(F, T, B, O)", b)) {
    r.blocked_by = (*bl)["B"].as_atoms();
  }
  return r;
}

json RouteAnswer::to_json() const {
  if (!found) return {{"error", "no_route"}, {"from", from}, {"to", to}, {"blocked_by", blocked_by}};
  return {{"from", from},       {"to", to},           {"path", path},
          {"actions", actions}, {"directions", directions}, {"cost", controller::to_json(cost)}};
}

std::string RouteAnswer::no_route_message(const std::string& advice) const {
  std::string m = "no route from " + from + " to " + to;
  if (blocked_by.empty()) return m + ": they are not connected, even with every door open";
  m += blocked_by.size() > 1 ? ": blocked by doors " : ": blocked by door ";
  for (std::size_t i = 0; i < blocked_by.size(); ++i) m += (i ? ", " : "") + blocked_by[i];
  return m + advice;
}

void RouteAnswer::print_steps(std::ostream& out) const {
  out << from << " -> " << to << ": cost " << number_text(cost) << ", " << actions.size()
      << (actions.size() == 1 ? " step" : " steps") << "\n";
  std::size_t w = 4;
  for (const auto& n : path) w = std::max(w, n.size());
  for (std::size_t i = 0; i < actions.size(); ++i)
    out << "  " << std::setw(2) << i + 1 << ". " << std::left << std::setw(static_cast<int>(w)) << path[i] << "  "
        << std::setw(5) << directions[i] << "  " << std::setw(19) << action_phrase(actions[i]) << "  -> "
        << path[i + 1] << std::right << "\n";
}

std::string iso_time(double t) {
  if (!std::isfinite(t)) return "?";
  std::time_t secs = static_cast<std::time_t>(std::floor(t));
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

double parse_time(const std::string& text, double now) {
  auto bad = [&] {
    return std::invalid_argument("'" + text +
                                 "' is not a time: give seconds since the epoch, an ISO date "
                                 "such as 2026-12-13T09:00 (UTC), or an age such as 15m, 2h, 3d");
  };
  if (text.empty()) throw bad();
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == text.size() && std::isfinite(v)) return v;
  if (used > 0 && used + 1 == text.size() && v >= 0) {
    switch (text.back()) {
      case 's': return now - v;
      case 'm': return now - v * 60;
      case 'h': return now - v * 3600;
      case 'd': return now - v * 86400;
      default: break;
    }
  }
  std::tm tm{};
  std::string t = text;
  if (!t.empty() && (t.back() == 'Z' || t.back() == 'z')) t.pop_back();
  const char* end = nullptr;
  for (const char* fmt : {"%Y-%m-%dT%H:%M:%S", "%Y-%m-%dT%H:%M", "%Y-%m-%d %H:%M:%S", "%Y-%m-%d %H:%M", "%Y-%m-%d"}) {
    tm = std::tm{};
    end = strptime(t.c_str(), fmt, &tm);
    if (end && *end == '\0') return static_cast<double>(timegm(&tm));
  }
  throw bad();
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
