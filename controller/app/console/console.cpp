#include "console.hpp"
#include "house_test_run.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "console_internal.hpp"
#include "errors.hpp"
#include "hestia/kb/api.hpp"
#include "hestia/kb/engine.hpp"
#include "hestia/kb/knowledge_base.hpp"
#include "hazard_shapes.hpp"
#include "json_value.hpp"
#include "route_answer.hpp"
#include "text_width.hpp"
#include "time_text.hpp"

namespace hestia::controller {
namespace console {

using kb::Value;

namespace {

// Goal text larger than this is refused before it reaches Prolog (whose
// reader caps goals at 64 KiB anyway).
constexpr std::size_t kMaxGoalText = 65536;

std::vector<std::string> words(const std::string& line) {
  std::istringstream s(line);
  std::vector<std::string> w;
  for (std::string x; s >> x;) w.push_back(x);
  return w;
}

const CommandInfo* find_command(const std::string& name) {
  for (const auto& c : commands())
    if (name == c.name) return &c;
  return nullptr;
}

}  // namespace

const std::vector<CommandInfo>& commands() {
  static const std::vector<CommandInfo> list = {
      {"help", "help", "list the commands, with an example of each", "help"},
      {"route", "route FROM TO", "the minimum-cost route between two nodes", "route kitchen bedroom"},
      {"why", "why FROM TO", "why a node cannot be reached: the closed doors that block it, and which to open",
       "why living_room kitchen"},
      {"doors", "doors", "every door with its state, who set it and when", "doors"},
      {"open", "open DOOR", "open a door (written to the state file first)", "open door_one"},
      {"close", "close DOOR", "close a door (written to the state file first)", "close door_one"},
      {"hazards", "hazards", "hazards marked by caretakers and observed by the robot", "hazards"},
      {"people", "people", "the people the robot serves and where they are thought to be", "people"},
      {"check", "check", "check the facts files (syntax, names, contradictions, reachability)", "check"},
      {"reload", "reload", "re-read the facts files; a bad edit is reported and the old facts stay", "reload"},
      {"test", "test [FILE.plt...]", "run the house's rule tests (the .plt files beside the facts) on the facts in force",
       "test"},
      {"quit", "quit", "leave the console (also: end of input, Ctrl-D)", "quit"},
      {"GOAL.", "GOAL.", "a read-only Prolog goal ending with `.`, possibly over several lines",
       "route(kitchen, bathroom, R)."},
  };
  return list;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n\f\v");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n\f\v");
  return s.substr(b, e - b + 1);
}

bool goal_complete(const std::string& text) {
  const std::string t = trim(text);
  return !t.empty() && t.back() == '.';
}

LineKind classify(const std::string& line) {
  const std::string t = trim(line);
  if (t.empty() || t[0] == '%') return LineKind::Blank;
  const auto w = words(t);
  std::string first = w[0];
  if (first != "GOAL." && find_command(first)) return LineKind::Command;
  if (w.size() == 1 && !first.empty() && first.back() == '.' &&
      find_command(first.substr(0, first.size() - 1)) &&
      (first == "quit." || first == "help."))
    return LineKind::Command;
  if (t.back() == '.' || t.find_first_of("()[]{},=:;|\\'\"<>") != std::string::npos) return LineKind::Goal;
  return LineKind::Unknown;
}

// --- the session --------------------------------------------------------------

struct Session::Impl {
  const ConsoleArgs& a;
  std::ostream& out;
  std::ostream& err;
  bool interactive;
  bool colour;
  std::unique_ptr<kb::KnowledgeBase> kb;

  Impl(const ConsoleArgs& args, std::ostream& o, std::ostream& e, bool i, bool c)
      : a(args), out(o), err(e), interactive(i), colour(c) {}

  bool json_mode() const { return a.kb.json; }
  kb::Engine& engine() { return kb->engine(); }

  std::string paint(const std::string& text, const char* code) const {
    if (!colour) return text;
    return std::string("\033[") + code + "m" + text + "\033[0m";
  }
  std::string state_text(const std::string& s) const {
    return paint(s, s == "open" ? "32" : s == "closed" ? "31" : "33");
  }

  kb::KnowledgeBase::Options options() const {
    kb::KnowledgeBase::Options opt;
    opt.facts.assign(a.kb.facts.begin(), a.kb.facts.end());
    opt.state = a.kb.state;
    opt.default_state = true;  // without --state: the house's own state file
    opt.read_only = false;
    return opt;
  }

  std::vector<std::filesystem::path> facts_files() const {
    std::vector<std::filesystem::path> paths(a.kb.facts.begin(), a.kb.facts.end());
    if (paths.empty()) paths.push_back(kb::Engine::default_house());
    return kb::Engine::expand_facts_paths(paths);
  }

  // Reporting. Every command ends with exactly one of ok() / fail(); with
  // --json each object also gets "seconds", the time the command took.
  bool* failed = nullptr;
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  }
  void ok(json j) {
    j["seconds"] = seconds();
    if (json_mode()) out << j.dump() << "\n" << std::flush;
  }
  // The failure of `command`, as the one error mapping words it
  // (errors.hpp): its lines on stderr, and with --json the report's object
  // with the command, "ok": false and "seconds".
  void fail(const std::string& command, const ErrorReport& r) {
    *failed = true;
    print_error(r, /*as_json=*/false, out, err);
    if (json_mode()) {
      json j{{"command", command}, {"ok", false}};
      j.update(r.body);
      j["seconds"] = seconds();
      out << j.dump() << "\n" << std::flush;
    }
  }
  // A failure the console finds itself.
  void fail(const std::string& command, const std::string& code, const std::string& message, json extra = nullptr) {
    fail(command, report_error(std::make_exception_ptr(InputError(code, message, {}, std::move(extra)))));
  }
  // The exception being handled; `limits`: those the failing goal ran under.
  void fail_current(const std::string& command, std::optional<kb::QueryLimits> limits = std::nullopt) {
    ErrorContext ctx = engine_error_context(Surface::Console);
    ctx.limits = limits;
    fail(command, report_error(std::current_exception(), ctx));
  }

  // --- commands ---------------------------------------------------------------

  // The examples of `help` (and of usage errors) in the names of the house in
  // force: routes from its first room to its last and to its third, `why`
  // from the last but one to the first, its first door. Without rooms (or
  // doors) the example stays as written for the bundled house.
  std::string example_of(const CommandInfo& c) {
    const std::string name = c.name;
    if (name != "route" && name != "why" && name != "open" && name != "close" && name != "GOAL.") return c.example;
    try {
      if (name == "open" || name == "close") {
        const auto doors = kb::api::doors(engine());
        return doors.empty() ? c.example : name + " " + doors.front();
      }
      const std::vector<std::string> rooms = kb::api::rooms(engine());
      const std::size_t n = rooms.size();
      if (n < 2) return c.example;
      if (name == "route") return "route " + rooms[0] + " " + rooms[n - 1];
      if (name == "why") return "why " + rooms[n >= 3 ? n - 2 : 1] + " " + rooms[0];
      const std::string to = rooms[std::min<std::size_t>(2, n - 1)];
      return "route(" + Value::atom(rooms[0]).to_prolog() + ", " + Value::atom(to).to_prolog() + ", R).";
    } catch (const kb::Error&) {
      return c.example;
    }
  }

  void help() {
    json list = json::array();
    std::size_t w = 0;
    for (const auto& c : commands()) w = std::max(w, display_width(c.usage));
    if (!json_mode()) {
      out << "Commands (a line starting with one of these words):\n";
      for (const auto& c : commands()) {
        out << "  " << pad(c.usage, w) << "  " << c.summary << "\n"
            << "  " << std::string(w, ' ') << "  e.g. " << paint(example_of(c), "1") << "\n";
      }
      out << "Goals run read-only, under a time limit of " << a.time_limit << " s and " << a.inferences
          << " inferences.\n";
    }
    for (const auto& c : commands())
      list.push_back({{"name", c.name}, {"usage", c.usage}, {"summary", c.summary}, {"example", example_of(c)}});
    ok({{"command", "help"}, {"ok", true}, {"commands", list}});
  }

  bool args_ok(const std::string& cmd, const std::vector<std::string>& w, std::size_t n) {
    if (w.size() == n + 1) return true;
    const CommandInfo* c = find_command(cmd);
    fail(cmd, "usage", std::string("usage: ") + c->usage + "   e.g. " + example_of(*c));
    return false;
  }

  void route(const std::vector<std::string>& w) {
    if (!args_ok("route", w, 2)) return;
    try {
      const RouteAnswer r = find_route(engine(), w[1], w[2]);
      if (!r.found) {
        if (!json_mode())
          out << r.no_route_message(" (`why " + w[1] + " " + w[2] + "` explains)") << "\n";
        json j{{"command", "route"}, {"ok", true}, {"from", w[1]}, {"to", w[2]}, {"found", false},
               {"blocked_by", r.blocked_by}};
        if (!r.hazards.empty()) j["hazards"] = r.to_json()["hazards"];
        ok(std::move(j));
        return;
      }
      if (!json_mode()) r.print_steps(out);
      json j{{"command", "route"}, {"ok", true}, {"found", true}};
      j.update(r.to_json());  // route_json(): the same route object as `hestia route --json`
      ok(std::move(j));
    } catch (const kb::PrologError&) {
      fail_current("route");
    }
  }

  void why(const std::vector<std::string>& w) {
    if (!args_ok("why", w, 2)) return;
    try {
      if (auto route = kb::api::route(engine(), w[1], w[2])) {
        // A route that costs more than its distance: say what for, and how
        // an unknown door's penalty goes away.
        if (!json_mode() && route->penalties.empty())
          out << w[2] << " can be reached from " << w[1] << " (cost " << cost_number_text(route->cost)
              << "): nothing blocks it\n";
        if (!json_mode() && !route->penalties.empty()) {
          out << w[2] << " can be reached from " << w[1] << ": " << route_cost_text(w[1], *route);
          for (const auto& p : route->penalties)
            if (p.kind == kb::api::RoutePenalty::Kind::UnknownDoor)
              out << "; `open " << p.node << "` if it is open";
          out << "\n";
        }
        const json rj = route_json(w[1], w[2], *route);
        ok({{"command", "why"}, {"ok", true}, {"from", w[1]}, {"to", w[2]}, {"reachable", true},
            {"cost", rj["cost"]}, {"distance", rj["distance"]}, {"penalties", rj["penalties"]},
            {"blocking", json::array()}, {"fixes", json::array()}});
        return;
      }
      if (const RouteAnswer r = find_route(engine(), w[1], w[2]); !r.hazards.empty()) {
        // No door would help: observed hazards to avoid are in the way.
        if (!json_mode()) out << r.no_route_message("") << "\n";
        ok({{"command", "why"}, {"ok", true}, {"from", w[1]}, {"to", w[2]}, {"reachable", false},
            {"connected", true}, {"hazards", r.to_json()["hazards"]}, {"blocking", json::array()},
            {"fixes", json::array()}});
        return;
      }
      const auto sets = kb::api::all_route_blockers(engine(), w[1], w[2], Value::list({}), 5);
      if (sets.empty()) {
        if (!json_mode())
          out << w[2] << " cannot be reached from " << w[1]
              << ": they are not connected, even with every door open (check the connection facts)\n";
        ok({{"command", "why"}, {"ok", true}, {"from", w[1]}, {"to", w[2]}, {"reachable", false},
            {"connected", false}, {"blocking", json::array()}, {"fixes", json::array()}});
        return;
      }
      // The doors of every set, with their state.
      std::vector<std::string> doors;
      for (const auto& s : sets) doors.insert(doors.end(), s.begin(), s.end());
      std::sort(doors.begin(), doors.end());
      doors.erase(std::unique(doors.begin(), doors.end()), doors.end());
      json blocking = json::array();
      if (!json_mode()) out << w[2] << " cannot be reached from " << w[1] << ". Blocking doors:\n";
      std::size_t dw = 4;
      for (const auto& d : doors) dw = std::max(dw, display_width(d));
      for (const auto& d : doors) {
        const kb::api::DoorStatus st = kb::api::door_state(engine(), d);
        const std::string& state = st.state;
        const std::string& source = st.source;
        const double t = st.time;
        if (!json_mode())
          out << "  " << pad(d, dw) << "  " << state_text(state) << " (set by " << source << (t > 0 ? ", " + iso_time(t) : std::string())
              << ")\n";
        blocking.push_back({{"door", d}, {"state", state}, {"source", source},
                            {"time", time_json(t)}});
      }
      json fixes = json::array();
      for (const auto& s : sets) {
        std::vector<Value> open;
        for (const auto& d : s) open.push_back(Value::atom(d));
        const auto r = kb::api::route(engine(), w[1], w[2], Value::list({Value::compound("open", {Value::list(open)})}));
        std::string list;
        for (std::size_t i = 0; i < s.size(); ++i) list += (i ? (i + 1 == s.size() ? " and " : ", ") : "") + s[i];
        if (!json_mode()) {
          out << "  fix: open " << paint(list, "1");
          if (r) out << " -> a route of cost " << cost_number_text(r->cost);
          out << "   (e.g. `open " << s[0] << "`)\n";
        }
        json fx{{"open", s}};
        if (r) fx.update(route_json(w[1], w[2], *r));  // the one route object, as `hestia route --json`
        fixes.push_back(fx);
      }
      ok({{"command", "why"}, {"ok", true}, {"from", w[1]}, {"to", w[2]}, {"reachable", false},
          {"connected", true}, {"blocking", blocking}, {"fixes", fixes}});
    } catch (const kb::PrologError&) {
      fail_current("why");
    }
  }

  void doors(const std::vector<std::string>& w) {
    if (!args_ok("doors", w, 0)) return;
    try {
      struct Row {
        std::string door, state, source;
        double time;
      };
      std::vector<Row> rows;
      for (const auto& d : kb::api::door_states(engine())) rows.push_back({d.door, d.state, d.source, d.time});
      std::size_t dw = 4, sw = 6;
      for (const auto& r : rows) {
        dw = std::max(dw, display_width(r.door));
        sw = std::max(sw, display_width(r.source));
      }
      json list = json::array();
      if (!json_mode()) {
        out << pad("door", dw) << "  " << pad("state", 7) << "  " << pad("source", sw) << "  since\n";
      }
      for (const auto& r : rows) {
        if (!json_mode()) {
          std::string st = state_text(r.state);
          st += std::string(7 > r.state.size() ? 7 - r.state.size() : 0, ' ');
          out << pad(r.door, dw) << "  " << st << "  " << pad(r.source, sw) << "  "
              << (r.time > 0 ? iso_time(r.time) : "-") << "\n";
        }
        list.push_back({{"door", r.door}, {"state", r.state}, {"source", r.source},
                        {"time", time_json(r.time)}});
      }
      ok({{"command", "doors"}, {"ok", true}, {"doors", list}});
    } catch (const kb::PrologError&) {
      fail_current("doors");
    }
  }

  void set_door(const std::vector<std::string>& w, const std::string& cmd, const std::string& state) {
    if (!args_ok(cmd, w, 1)) return;
    try {
      const auto seq = kb->set_door_state(w[1], state, "console", kb::KnowledgeBase::now());
      if (!json_mode()) out << w[1] << " is now " << state_text(state) << "\n";
      ok({{"command", cmd}, {"ok", true}, {"door", w[1]}, {"state", state}, {"seq", seq}});
    } catch (const kb::Error&) {  // an unknown door, a state file that cannot be written
      fail_current(cmd);
    }
  }

  void hazards(const std::vector<std::string>& w) {
    if (!args_ok("hazards", w, 0)) return;
    try {
      std::vector<std::vector<std::string>> rows;
      json list = json::array();
      // The JSON is the hazard object of `hestia hazards --json` (hazard_shapes.hpp).
      const auto observed = with_store_records(*kb, kb::api::observed_hazards(engine()));
      for (const auto& z : kb::api::hazard_zones(engine())) {
        rows.push_back({Value::atom(z.id).to_prolog(), Value::atom(z.kind).to_prolog(), Value::atom(z.room).to_prolog(),
                        z.origin, z.shape.to_prolog()});
        const auto o = std::find_if(observed.begin(), observed.end(),
                                    [&](const kb::HazardRecord& h) { return h.id == z.id; });
        list.push_back(z.origin == "observed" && o != observed.end()
                           ? observed_hazard_json(*o)
                           : marked_hazard_json(z.id, z.kind, z.room, z.shape));
      }
      if (!json_mode()) table({"id", "kind", "room", "origin", "shape"}, rows, "no hazards");
      ok({{"command", "hazards"}, {"ok", true}, {"hazards", list}});
    } catch (const kb::PrologError&) {
      fail_current("hazards");
    }
  }

  void people(const std::vector<std::string>& w) {
    if (!args_ok("people", w, 0)) return;
    try {
      std::vector<std::vector<std::string>> rows;
      json list = json::array();
      for (const auto& [p, name] : kb::api::people(engine())) {
        std::string room = "-", how = "unknown";
        json jh = nullptr;
        if (auto l = kb::api::person_location(engine(), p)) {
          room = l->room;
          const Value& h = l->how;
          if (h.kind() == Value::Kind::Compound && !h.args().empty()) {
            how = "seen " + iso_time(h.args()[0].as_double());
            jh = {{"seen", iso_time(h.args()[0].as_double())}};
          } else {
            how = h.text();
            jh = how;
          }
        }
        rows.push_back({p, name, room, how});
        list.push_back({{"person", p}, {"name", name}, {"room", room == "-" ? json(nullptr) : json(room)},
                        {"how", jh}});
      }
      if (!json_mode()) table({"person", "name", "room", "how"}, rows, "no people");
      ok({{"command", "people"}, {"ok", true}, {"people", list}});
    } catch (const kb::PrologError&) {
      fail_current("people");
    }
  }

  void table(const std::vector<std::string>& head, const std::vector<std::vector<std::string>>& rows,
             const char* none) {
    if (rows.empty()) {
      out << none << "\n";
      return;
    }
    std::vector<std::size_t> w(head.size());
    for (std::size_t i = 0; i < head.size(); ++i) w[i] = display_width(head[i]);
    for (const auto& r : rows)
      for (std::size_t i = 0; i < r.size(); ++i) w[i] = std::max(w[i], display_width(r[i]));
    auto line = [&](const std::vector<std::string>& r) {
      for (std::size_t i = 0; i < r.size(); ++i) out << (i + 1 < r.size() ? pad(r[i], w[i] + 2) : r[i]);
      out << "\n";
    };
    line(head);
    for (const auto& r : rows) line(r);
  }

  void check(const std::vector<std::string>& w) {
    if (!args_ok("check", w, 0)) return;
    std::vector<std::filesystem::path> files;
    try {
      files = facts_files();
    } catch (const kb::Error& e) {
      fail("check", "no_such_path", e.what());
      return;
    }
    const auto diags = engine().check_facts(files);
    std::size_t errors = 0;
    json list = json::array();
    for (const auto& d : diags) {
      if (d.severity == kb::Diagnostic::Severity::Error) ++errors;
      list.push_back(diagnostic_json(d));
      if (!json_mode()) out << d.to_string() << "\n";
    }
    const std::size_t warnings = diags.size() - errors;
    if (!json_mode())
      out << files.size() << (files.size() == 1 ? " file" : " files") << " checked: " << errors
          << (errors == 1 ? " error" : " errors") << ", " << warnings << (warnings == 1 ? " warning" : " warnings")
          << "\n";
    if (errors) {
      fail("check", "invalid_facts", std::to_string(errors) + " errors in the facts files",
           json{{"diagnostics", list}});
      return;
    }
    ok({{"command", "check"}, {"ok", true}, {"diagnostics", list}});
  }

  // The house's own tests, on the facts in force (after an edit: reload,
  // then test). Each test undoes its set-up, so the console's door states
  // and sightings are as before.
  void test(const std::vector<std::string>& w) {
    std::vector<std::filesystem::path> files(w.begin() + 1, w.end());
    if (files.empty()) {
      std::vector<std::filesystem::path> paths(a.kb.facts.begin(), a.kb.facts.end());
      if (paths.empty()) paths.push_back(kb::Engine::default_house());
      files = house_test_files_beside(paths);
    }
    if (files.empty()) {
      fail("test", "no_tests", "no house test files (.plt) beside the facts; write one (docs/house-tests.md)");
      return;
    }
    for (const auto& f : files) {
      std::error_code ec;
      if (!std::filesystem::is_regular_file(f, ec)) {
        fail("test", "no_such_file", f.string() + ": no such file");
        return;
      }
    }
    HouseTestRun run(engine(), HouseTestArgs{}.time_limit, a.inferences, {}, json_mode());
    for (const auto& f : files) run.run_file(f, out, err);
    if (!json_mode()) run.print_summary(out);
    json j = run.to_json();
    if (run.failed || run.unloadable) {
      fail("test", "tests_failed",
           std::to_string(run.failed) + " failed, " + std::to_string(run.unloadable) + " files not loaded", j);
      return;
    }
    j["command"] = "test";
    j["ok"] = true;
    ok(j);
  }

  void reload(const std::vector<std::string>& w) {
    if (!args_ok("reload", w, 0)) return;
    try {
      auto fresh = std::make_unique<kb::KnowledgeBase>(options());
      kb = std::move(fresh);
      for (const auto& d : kb->warnings()) err << d.to_string() << "\n";
      if (!json_mode()) out << "reloaded the facts and the state\n";
      ok({{"command", "reload"}, {"ok", true}, {"warnings", kb->warnings().size()}});
    } catch (const kb::Error&) {
      ErrorReport r = report_error(std::current_exception(), engine_error_context(Surface::Console));
      r.message += "; the old facts stay in force";
      r.body["message"] = r.message;
      fail("reload", r);
    }
  }

  // --- goals ------------------------------------------------------------------

  static std::string answer_text(const kb::Solution& s) {
    std::string line;
    for (const auto& [name, value] : s.bindings()) line += (line.empty() ? "" : ",\n") + name + " = " + value.to_prolog();
    return line.empty() ? "true" : line;
  }

  // Ctrl-C (interactive): the goal was interrupted.
  struct Interrupted {};

  // The goal's next solution; with an interrupter, Ctrl-C meanwhile stops
  // the goal (throwing Interrupted), even if a solution came back first.
  static std::optional<kb::Solution> step(kb::Query& q, Interrupter* intr) {
    if (!intr) return q.next();
    intr->arm();
    std::optional<kb::Solution> s;
    try {
      s = q.next();
    } catch (...) {
      if (intr->disarm()) throw Interrupted{};
      throw;
    }
    if (intr->disarm()) throw Interrupted{};
    return s;
  }

  void run_goal(std::string text, const std::function<bool()>& ask_more, Interrupter* intr) {
    text = trim(text);
    if (!text.empty() && text.back() == '.') text.pop_back();
    if (text.size() > kMaxGoalText) {
      fail("query", "resource_error", "the goal is longer than 64 KiB");
      return;
    }
    const kb::QueryLimits limits{a.time_limit, a.inferences, true};
    json answers = json::array();
    bool truncated = false;
    std::size_t count = 0;
    try {
      // The goal as typed: a goal from a person, not one of the rules'
      // questions (kb::api), so it is text (api.hpp).
      kb::Query q = engine().query(text, {}, limits);
      std::optional<kb::Solution> cur = step(q, intr);
      if (!cur && !json_mode()) out << "false.\n";
      while (cur) {
        ++count;
        json obj = json::object();
        for (const auto& [name, value] : cur->bindings()) obj[name] = to_json(value);
        answers.push_back(std::move(obj));
        if (ask_more) {  // interactive: ask before computing the next one
          if (cur->last()) {  // known without asking for the next (as swipl's toplevel)
            out << answer_text(*cur) << ".\n";
            break;
          }
          out << answer_text(*cur) << " " << std::flush;
          if (!ask_more()) {
            out << ".\n";
            break;
          }
          out << ";\n" << std::flush;
          cur = step(q, intr);
          if (!cur) out << "false.\n";
          continue;
        }
        std::optional<kb::Solution> nxt;
        if (count < a.max_solutions) {
          try {
            nxt = step(q, intr);
          } catch (...) {
            if (!json_mode()) out << answer_text(*cur) << " ;\n";
            throw;
          }
        } else {
          truncated = true;
        }
        if (!json_mode()) out << answer_text(*cur) << (nxt || truncated ? " ;" : ".") << "\n";
        cur = std::move(nxt);
      }
    } catch (const Interrupted&) {
      // After the echoed ^C, on a line of its own.
      out << "\n" << std::flush;
      fail("query", "interrupted", "interrupted: the goal was stopped (Ctrl-C)");
      return;
    } catch (const kb::Error&) {
      out << std::flush;
      fail_current("query", limits);  // a limit's message names the limits that stopped it
      return;
    }
    if (truncated) err << "hestia: stopped after " << a.max_solutions << " solutions\n";
    ok({{"command", "query"}, {"ok", true}, {"goal", text}, {"solutions", answers}, {"truncated", truncated}});
    (void)count;
  }
};

Session::Session(const ConsoleArgs& a, std::ostream& out, std::ostream& err, bool interactive, bool colour)
    : impl_(std::make_unique<Impl>(a, out, err, interactive, colour)) {
  impl_->failed = &failed_;
}
Session::~Session() = default;

bool Session::start() {
  Impl& m = *impl_;
  try {
    m.kb = std::make_unique<kb::KnowledgeBase>(m.options());
    for (const auto& d : m.kb->warnings()) m.err << d.to_string() << "\n";
    return true;
  } catch (const std::exception&) {
    m.fail_current("start");
  }
  return false;
}

bool Session::command(const std::string& line) {
  Impl& m = *impl_;
  m.started = std::chrono::steady_clock::now();
  auto w = words(line);
  if (w.empty()) return true;
  if (w[0] == "quit." || w[0] == "help.") w[0].pop_back();
  const std::string& c = w[0];
  try {
    if (c == "quit") {
      m.ok({{"command", "quit"}, {"ok", true}});
      return false;
    }
    if (c == "help") m.help();
    else if (c == "route") m.route(w);
    else if (c == "why") m.why(w);
    else if (c == "doors") m.doors(w);
    else if (c == "open") m.set_door(w, "open", "open");
    else if (c == "close") m.set_door(w, "close", "closed");
    else if (c == "hazards") m.hazards(w);
    else if (c == "people") m.people(w);
    else if (c == "check") m.check(w);
    else if (c == "reload") m.reload(w);
    else if (c == "test") m.test(w);
    else input_error("unknown_command", "unknown command '" + c + "'; `help` lists the commands");
  } catch (const std::exception&) {
    m.fail_current(c);
  }
  return true;
}

void Session::goal(const std::string& text) {
  impl_->started = std::chrono::steady_clock::now();
  try {
    impl_->run_goal(text, want_more, interrupter);
  } catch (const std::exception&) {
    impl_->fail_current("query");
  }
}

void Session::input_error(const std::string& code, const std::string& message) {
  impl_->started = std::chrono::steady_clock::now();
  std::string msg = message;
  if (code == "unknown_command") {
    const auto w = words(message);
    std::string best;
    std::size_t bd = 3;
    const auto q1 = message.find('\''), q2 = message.find('\'', q1 + 1);
    const std::string name = q1 != std::string::npos && q2 != std::string::npos ? message.substr(q1 + 1, q2 - q1 - 1)
                                                                                : std::string();
    for (const auto& c : commands()) {
      if (std::string(c.name) == "GOAL.") continue;
      const std::size_t d = edit_distance(name, c.name);
      if (d < bd) {
        bd = d;
        best = c.name;
      }
    }
    if (!best.empty()) msg += "; did you mean " + best + "?";
    msg += " (Prolog goals end with `.`)";
    (void)w;
  }
  impl_->fail("input", code, msg);
}

std::vector<std::string> Session::names() {
  std::vector<std::string> out;
  try {
    kb::Engine& e = impl_->engine();
    out = kb::api::nodes(e);
    for (const auto& d : kb::api::doors(e)) out.push_back(d);
    for (const auto& p : kb::api::people(e)) out.push_back(p.first);
  } catch (const kb::Error&) {
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<std::string> Session::predicates() {
  std::vector<std::string> out;
  try {
    for (const auto& p : kb::api::visible_predicates(impl_->engine())) out.push_back(p.name + (p.arity > 0 ? "(" : ""));
  } catch (const kb::Error&) {
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// Reads commands from a stream: no prompt, no banner.
int run_stream(Session& s, std::istream& in) {
  std::string pending;  // a goal being read over several lines
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!pending.empty()) {
      pending += "\n" + line;
      if (goal_complete(pending)) {
        s.goal(pending);
        pending.clear();
      } else if (pending.size() > kMaxGoalText) {
        s.input_error("resource_error", "the goal is longer than 64 KiB without its closing `.`");
        pending.clear();
      }
      continue;
    }
    switch (classify(line)) {
      case LineKind::Blank:
        break;
      case LineKind::Command:
        if (!s.command(line)) return s.any_failed() ? kInputError : kOk;
        break;
      case LineKind::Goal:
        if (goal_complete(line))
          s.goal(line);
        else
          pending = line;
        break;
      case LineKind::Unknown:
        s.input_error("unknown_command", "unknown command '" + words(line)[0] + "'; `help` lists the commands");
        break;
    }
  }
  if (!pending.empty())
    s.input_error("syntax_error", "the input ended inside a goal; a goal ends with `.`");
  return s.any_failed() ? kInputError : kOk;
}

}  // namespace console

int cmd_console(const ConsoleArgs& a, std::istream& in, std::ostream& out, std::ostream& err) {
  const bool interactive = &in == &std::cin && &out == &std::cout && isatty(STDIN_FILENO) && isatty(STDOUT_FILENO);
  const char* no_colour = std::getenv("NO_COLOR");
  const bool colour = &out == &std::cout && isatty(STDOUT_FILENO) && !(no_colour && *no_colour);
  console::Session s(a, out, err, interactive, colour);
  if (!s.start()) return kInputError;
  if (interactive) return console::run_interactive(s, a, out);
  return console::run_stream(s, in);
}

}  // namespace hestia::controller
