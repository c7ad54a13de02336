#include "hestia/controller/cli.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "command.hpp"
#include "hestia/kb/engine.hpp"
#include "json_value.hpp"
#include "console.hpp"
#include "heavy.hpp"
#include "nav_commands.hpp"
#include "people_cli.hpp"
#include "hazards_cli.hpp"
#include "perceive_cli.hpp"
#include "run_cli.hpp"

namespace hestia::controller {
namespace {

using kb::Value;
using json = nlohmann::ordered_json;

Value atom_list(const std::vector<std::string>& xs) {
  std::vector<Value> items;
  for (const auto& x : xs) items.push_back(Value::atom(x));
  return Value::list(std::move(items));
}

// --- hestia route -----------------------------------------------------------

struct RouteArgs {
  KbOptions kb;
  std::string from, to;
  std::vector<std::string> closed, avoid;
  std::string unknown_doors = "allow";
  std::optional<double> unknown_penalty;
};

int cmd_route(const RouteArgs& a, std::ostream& out, std::ostream& err) {
  Command c(a.kb, out, err);
  kb::Engine& e = c.kb().engine();
  std::vector<Value> opts{Value::compound("closed", {atom_list(a.closed)}),
                          Value::compound("unknown_doors", {Value::atom(a.unknown_doors)})};
  if (a.unknown_penalty) opts.push_back(Value::compound("unknown_door_penalty", {Value::real(*a.unknown_penalty)}));
  if (!a.avoid.empty()) opts.push_back(Value::compound("avoid", {atom_list(a.avoid)}));
  try {
    const RouteAnswer r = find_route(e, a.from, a.to, Value::list(opts));
    if (c.json_mode()) out << r.to_json().dump() << "\n";
    if (!r.found) {
      if (r.blocked_by.empty() && !a.avoid.empty() &&
          e.holds("once(route(F, T, _, [closed(C)]))",
                  {{"F", Value::atom(a.from)}, {"T", Value::atom(a.to)}, {"C", atom_list(a.closed)}})) {
        std::string nodes;
        for (const auto& n : a.avoid) nodes += (nodes.empty() ? "" : ", ") + n;
        err << "hestia: no route from " << a.from << " to " << a.to << " avoids " << nodes
            << ": every way passes through it; route without --avoid to see it\n";
        return kNoAnswer;
      }
      err << "hestia: "
          << r.no_route_message(r.blocked_by.size() > 1 ? "; opening them gives a route" : "; opening it gives a route")
          << "\n";
      return kNoAnswer;
    }
    if (!c.json_mode()) r.print_steps(out);
    return kOk;
  } catch (const kb::PrologError& pe) {
    c.fail(pe);
  }
}

// --- hestia query -----------------------------------------------------------

struct QueryArgs {
  KbOptions kb;
  std::string goal;
  double time_limit = 2.0;
  std::int64_t inferences = 10'000'000;
  std::size_t max_solutions = 1000;
};

int cmd_query(const QueryArgs& a, std::ostream& out, std::ostream& err) {
  Command c(a.kb, out, err);
  kb::Engine& e = c.kb().engine();
  kb::QueryLimits limits{a.time_limit, a.inferences, true};
  json answers = json::array();
  std::size_t count = 0;
  bool truncated = false;
  try {
    kb::Query q = e.query(a.goal, {}, limits);
    while (auto sol = q.next()) {
      ++count;
      json obj = json::object();
      std::string line;
      for (const auto& [name, value] : sol->bindings()) {
        obj[name] = to_json(value);
        line += (line.empty() ? "" : ",\n") + name + " = " + value.to_prolog();
      }
      if (c.json_mode())
        answers.push_back(std::move(obj));
      else
        out << (line.empty() ? "true" : line) << ".\n";
      if (count >= a.max_solutions) {
        truncated = true;
        break;
      }
    }
  } catch (const kb::PrologError& pe) {
    if (pe.formal_name() == "time_limit_exceeded" || pe.formal_name() == "resource_error" ||
        pe.formal_name() == "permission_error") {
      err << "hestia: error: " << pe.what() << "\n";
      if (pe.formal_name() == "permission_error")
        err << "hestia: queries may only read the knowledge base; change doors and facts through "
               "their commands\n";
      else
        err << "hestia: the query was stopped by its limits; see --time-limit and --inferences\n";
      if (c.json_mode())
        out << json{{"error", pe.formal_name()}, {"message", pe.what()}}.dump() << "\n";
      return kInputError;
    }
    c.fail(pe);
  }
  if (truncated) err << "hestia: stopped after " << a.max_solutions << " solutions (--max-solutions)\n";
  if (c.json_mode()) out << answers.dump() << "\n";
  if (count == 0) {
    if (!c.json_mode()) out << "false.\n";
    return kNoAnswer;
  }
  return kOk;
}

// --- hestia check -----------------------------------------------------------

struct CheckArgs {
  std::vector<std::string> paths;
  bool json = false;
};

int cmd_check(const CheckArgs& a, std::ostream& out, std::ostream& err) {
  std::vector<std::filesystem::path> paths(a.paths.begin(), a.paths.end());
  if (paths.empty()) paths.push_back(kb::Engine::default_house());
  std::vector<std::filesystem::path> files;
  try {
    files = kb::Engine::expand_facts_paths(paths);
  } catch (const kb::Error& e) {
    err << "hestia: error: " << e.what() << "\n";
    if (a.json) out << json{{"error", "no_such_path"}, {"message", e.what()}}.dump() << "\n";
    return kInputError;
  }
  const auto diags = kb::Engine::instance().check_facts(files);
  std::size_t errors = 0;
  json list = json::array();
  for (const auto& d : diags) {
    if (d.severity == kb::Diagnostic::Severity::Error) ++errors;
    if (a.json)
      list.push_back(diagnostic_json(d));
    else
      out << d.to_string() << "\n";
  }
  if (a.json) out << list.dump() << "\n";
  const std::size_t warnings = diags.size() - errors;
  err << files.size() << (files.size() == 1 ? " file" : " files") << " checked: " << errors
      << (errors == 1 ? " error" : " errors") << ", " << warnings << (warnings == 1 ? " warning" : " warnings")
      << "\n";
  return errors ? kInputError : kOk;
}

}  // namespace

namespace {
std::vector<const char*> saved_command_line;
}

const std::vector<const char*>& command_line() { return saved_command_line; }

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  saved_command_line.assign(argv, argv + argc);
  CLI::App app{"Hestia: the knowledge base and controller of an assistive home robot.\n"
               "Facts about the house live in an embedded SWI-Prolog engine; routes come\n"
               "from its rules. Exit codes: 0 success, 1 usage or input error, 2 no answer.",
               "hestia"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "hestia 0.1.0");

  RouteArgs ra;
  auto* route = app.add_subcommand("route", "Minimum-cost route between two nodes of the house");
  route->add_option("FROM", ra.from, "start node, e.g. kitchen")->required();
  route->add_option("TO", ra.to, "goal node, e.g. bedroom")->required();
  route->add_option("--closed", ra.closed, "treat these doors as closed for this query")->delimiter(',');
  route->add_option("--avoid", ra.avoid, "never pass through these nodes (e.g. a room with a hazard)")
      ->delimiter(',');
  route->add_option("--unknown-doors", ra.unknown_doors,
                    "route through doors in state unknown (allow, at a penalty) or not (forbid)")
      ->check(CLI::IsMember({"allow", "forbid"}))
      ->capture_default_str();
  route->add_option("--unknown-door-penalty", ra.unknown_penalty,
                    "cost added per unknown door passed (default 100)")
      ->check(CLI::NonNegativeNumber);
  add_kb_options(route, ra.kb);
  route->footer("Example: hestia route kitchen bedroom --closed door_two --json");

  QueryArgs qa;
  auto* query = app.add_subcommand("query", "Run a read-only Prolog goal over the knowledge base");
  query->add_option("GOAL", qa.goal, "a Prolog goal, e.g. 'route(kitchen, bedroom, R)'")->required();
  query->add_option("--time-limit", qa.time_limit, "seconds the goal may run")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  query->add_option("--inferences", qa.inferences, "inferences the goal may use")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  query->add_option("--max-solutions", qa.max_solutions, "stop after this many solutions")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  add_kb_options(query, qa.kb);
  query->footer("Example: hestia query 'reachable(kitchen, Nodes)' --json");

  CheckArgs ca;
  auto* check = app.add_subcommand("check", "Check facts files: schema, names, contradictions, reachability");
  check->add_option("PATH", ca.paths, "facts files or folders of .pl files (default: the thesis house)");
  check->add_flag("--json", ca.json, "print the diagnostics as a JSON list");
  check->footer("Exit code 0: clean or warnings only; 1: errors.\nExample: hestia check facts/ --json");

  HouseTestArgs hta;
  auto* test = app.add_subcommand("test", "Run a house's own rule unit tests (.plt files beside its facts)");
  test->add_option("PATH", hta.paths, "house test files or folders of .plt files (default: the .plt files "
                                      "beside the facts)");
  test->add_option("--facts", hta.kb.facts,
                   "facts file or folder the tests run against (repeatable; default: the folder of each "
                   "test file, or the thesis house)")
      ->allow_extra_args(false);  // one value each, so `--facts DIR FILE.plt` leaves FILE.plt a PATH
  test->add_flag("--json", hta.kb.json, "print one JSON document: tests, passed, failed, diagnostics");
  test->add_option("--only", hta.only, "run only this unit, or this test as UNIT:TEST (repeatable)")
      ->allow_extra_args(false);
  test->add_option("--time-limit", hta.time_limit, "seconds each test (each case of a forall) may run")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  test->add_option("--inferences", hta.inferences, "inferences each test (each case of a forall) may use")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  test->footer("Each test starts from the facts alone (no robot-set door states, hazards or sightings); the\n"
               "state file is never opened. Exit code 0: all passed; 1: a test failed or a file could not\n"
               "be loaded. Writing tests: docs/house-tests.md.\n"
               "Example: hestia test examples/aws_small_house/house.plt --json");

  DoorArgs da;
  auto* door = app.add_subcommand("door", "Set a door's state, durably (written to the state file first)");
  door->add_option("ACTION", da.action, "open, close or unknown")
      ->required()
      ->check(CLI::IsMember({"open", "close", "unknown"}));
  door->add_option("DOOR", da.door, "the door, e.g. door_one")->required();
  door->add_option("--source", da.source, "who says so, recorded in the log")->capture_default_str();
  add_kb_options(door, da.kb);
  door->footer("Example: hestia door close door_one --state /tmp/state.db");

  KbOptions sa;
  auto* state = app.add_subcommand("state", "The robot's current dynamic state: doors, hazards, people seen");
  add_kb_options(state, sa);

  LogArgs la;
  auto* log = app.add_subcommand("log", "The history of every change to the dynamic state");
  log->add_option("--since", la.since, "only changes at or after this time: epoch seconds, "
                                       "2026-12-13T09:00 (UTC), or an age such as 2h");
  log->add_option("--limit", la.limit, "at most this many entries")->capture_default_str();
  add_kb_options(log, la.kb);

  WaypointArgs wa;
  auto* wp = app.add_subcommand("waypoints", "A route as metric poses for a robot base (Nav2-style YAML, or JSON)");
  wp->add_option("FROM", wa.from, "start node")->required();
  wp->add_option("TO", wa.to, "goal node")->required();
  wp->add_option("--format", wa.format, "yaml (Nav2 waypoint-follower style) or json")
      ->check(CLI::IsMember({"yaml", "json"}))
      ->capture_default_str();
  add_kb_options(wp, wa.kb);
  wp->footer("Each pose faces the next; the last keeps its node's yaw. Units: metres, radians, frame map.\n"
             "Example: hestia waypoints kitchen bedroom --format json");

  ConsoleArgs coa;
  auto* console = app.add_subcommand("console", "Interactive query console: friendly commands and read-only Prolog goals");
  console->add_option("--time-limit", coa.time_limit, "seconds each goal may run")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  console->add_option("--inferences", coa.inferences, "inferences each goal may use")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  console->add_option("--max-solutions", coa.max_solutions,
                      "when reading a script: print at most this many solutions of a goal")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  console->add_option("--history", coa.history_file,
                      "history file (default: $XDG_DATA_HOME/hestia/console_history)");
  add_kb_options(console, coa.kb);
  console->footer("Type `help` in the console for its commands. When stdin is not a terminal, commands are\n"
                  "read from it with no prompt; exit code 1 if any failed.\n"
                  "Example: printf 'route kitchen bedroom\\ndoors\\n' | hestia console --json");

  PlanArgs pa;
  auto* plan = add_plan_subcommand(app, pa);
  MapArgs ma;
  auto* map = add_map_subcommand(app, ma);
  PeopleArgs pea;
  auto* people = add_people_subcommand(app, pea);
  PerceiveArgs pca;
  auto* perceive = add_perceive_subcommand(app, pca);
  HazardsArgs ha;
  auto* hazards = add_hazards_subcommand(app, ha);
  RunArgs rna;
  auto* run = add_run_subcommand(app, rna);
  DemoArgs dma;
  auto* demo = add_demo_subcommand(app, dma);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    std::ostringstream o, r;
    int rc = app.exit(e, o, r);
    out << o.str();
    err << r.str();
    return rc == 0 ? kOk : kInputError;
  }

  try {
    if (route->parsed()) return cmd_route(ra, out, err);
    if (query->parsed()) return cmd_query(qa, out, err);
    if (check->parsed()) return cmd_check(ca, out, err);
    if (test->parsed()) return cmd_test(hta, out, err);
    if (door->parsed()) return cmd_door(da, out, err);
    if (state->parsed()) return cmd_state(sa, out, err);
    if (log->parsed()) return cmd_log(la, out, err);
    if (wp->parsed()) return cmd_waypoints(wa, out, err);
    if (plan->parsed()) return cmd_plan(pa, out, err);
    if (console->parsed()) return cmd_console(coa, std::cin, out, err);
    if (map->parsed()) return cmd_map(ma, out, err);
    if (people->parsed()) return cmd_people(pea, out, err);
    if (perceive->parsed()) return cmd_perceive(pca, out, err);
    if (hazards->parsed()) return cmd_hazards(ha, out, err);
    if (run->parsed()) return cmd_run(rna, out, err);
    if (demo->parsed()) return cmd_demo(dma, out, err);
  } catch (const Reported& r) {
    return r.code;
  } catch (const kb::Error& e) {
    err << "hestia: error: " << e.what() << "\n";
    return kInputError;
  } catch (const std::exception& e) {
    err << "hestia: internal error: " << e.what() << "\n";
    return kInputError;
  }
  return kInputError;
}

}  // namespace hestia::controller
