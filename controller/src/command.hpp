// Shared pieces of the CLI subcommands (internal to hestia::controller).
//
// Command opens the knowledge base for a subcommand and reports errors at
// the one boundary where exceptions become exit codes: everything a
// subcommand cannot handle becomes Reported{code} after it was explained on
// stderr (and as JSON on stdout with --json).
#pragma once

#include "cli_fwd.hpp"
#include <iosfwd>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hestia/controller/cli.hpp"
#include "hestia/kb/engine.hpp"
#include "hestia/kb/knowledge_base.hpp"

namespace hestia::controller {

using json = nlohmann::ordered_json;

// Options every knowledge-base command shares.
struct KbOptions {
  std::vector<std::string> facts;
  std::string state;  // empty: the default state file
  bool json = false;
};

void add_kb_options(CLI::App* cmd, KbOptions& o);

json diagnostic_json(const kb::Diagnostic& d);

// An error that has already been explained to the user.
struct Reported {
  int code;
};

class Command {
 public:
  Command(const KbOptions& o, std::ostream& out, std::ostream& err) : o_(o), out_(out), err_(err) {}

  // The house facts plus the stored state. `writes`: the command changes
  // state, so the state file is created if absent; otherwise an absent file
  // is an empty state. Warnings go to stderr; errors end the command.
  kb::KnowledgeBase& kb(bool writes = false);

  // Reports a Prolog error, as text and, with --json, as {"error": kind, ...}.
  [[noreturn]] void fail(const kb::PrologError& e);
  // A state file that cannot be used: {"error": "state_<code>"}, exit 1.
  [[noreturn]] void fail(const kb::StateError& e);
  [[noreturn]] void fail(const std::string& code, const std::string& message, int exit_code);

  std::ostream& out() { return out_; }
  std::ostream& err() { return err_; }
  bool json_mode() const { return o_.json; }

 private:
  json suggestions(const std::string& kind, const std::string& name);

  const KbOptions& o_;
  std::ostream& out_;
  std::ostream& err_;
  std::unique_ptr<kb::KnowledgeBase> kb_;
};

// The knowledge base's answer to "a route from `from` to `to`": the route,
// or, when there is none, the smallest set of doors whose opening would
// give one. One piece serves `hestia route`, `hestia plan` and the console.
struct RouteAnswer {
  std::string from, to;
  bool found = false;
  std::vector<std::string> path, actions, directions;  // when found
  kb::Value cost;                                      // when found
  std::vector<std::string> blocked_by;                 // when not found

  // {"from","to","path","actions","directions","cost"} (what `hestia route
  // --json` prints), or {"error":"no_route","from","to","blocked_by"}.
  json to_json() const;
  // "no route from A to B: blocked by door D" or "...: they are not
  // connected, even with every door open". `advice` follows a list of doors.
  std::string no_route_message(const std::string& advice) const;
  // "A -> B: cost C, N steps" and one numbered line per step.
  void print_steps(std::ostream& out) const;
};

// Asks route/4 (and route_blockers/4 when there is no route) with Options,
// a list of route options as Values. Throws kb::PrologError (unknown names).
RouteAnswer find_route(kb::Engine& engine, const std::string& from, const std::string& to,
                       const kb::Value& options = kb::Value::list({}));

// A cost as people read it: 700, or 700.5.
std::string number_text(const kb::Value& v);
// What the robot does for a Table 4.1 action: cd, fc.
std::string action_phrase(const std::string& action);

// Seconds since the Unix epoch as ISO 8601 UTC, e.g. 2026-12-13T16:50:00Z.
std::string iso_time(double t);
// Parses a time given by a user: seconds since the epoch ("1765650000"),
// ISO 8601 in UTC ("2026-12-13", "2026-12-13T16:50", "...:30Z"), or an age
// ("90s", "15m", "2h", "3d": that long before now). Throws
// std::invalid_argument naming the text.
double parse_time(const std::string& text, double now);

// "a,b,c" (option values such as --pose and --band) as exactly n finite
// numbers, spaces around each allowed; nullopt for anything else.
std::optional<std::vector<double>> parse_number_list(const std::string& text, std::size_t n);

// Subcommands on the dynamic state (state_commands.cpp).
struct DoorArgs {
  KbOptions kb;
  std::string action, door, source = "cli";
};
int cmd_door(const DoorArgs& a, std::ostream& out, std::ostream& err);
int cmd_state(const KbOptions& a, std::ostream& out, std::ostream& err);
struct LogArgs {
  KbOptions kb;
  std::string since;
  std::size_t limit = 1000;
};
int cmd_log(const LogArgs& a, std::ostream& out, std::ostream& err);

// hestia test (house_test_commands.cpp): the house's own rule unit tests.
// kb.facts empty: each test file tests the facts in its folder; no paths:
// the .plt files beside the facts (the default house if none given).
struct HouseTestArgs {
  KbOptions kb;  // facts and --json; the state store is never opened
  std::vector<std::string> paths;
  std::vector<std::string> only;      // "unit" or "unit:test"; empty: every test
  double time_limit = 5.0;            // seconds per run of a test's body
  std::int64_t inferences = 10'000'000;  // per run of a test's body
};
int cmd_test(const HouseTestArgs& a, std::ostream& out, std::ostream& err);

// waypoint_commands.cpp
struct WaypointArgs {
  KbOptions kb;
  std::string from, to;
  std::string format = "yaml";
};
int cmd_waypoints(const WaypointArgs& a, std::ostream& out, std::ostream& err);

}  // namespace hestia::controller
