// hestia query: a read-only Prolog goal over the knowledge base, within limits.
#include <CLI/CLI.hpp>
#include <iostream>
#include <string>

#include "command.hpp"
#include "json_value.hpp"
#include "subcommand.hpp"

namespace hestia::controller::commands::query {
namespace {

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
    throw LimitedGoalError(pe, limits);  // its report names the limits that stopped it
  }
  if (truncated) err << "hestia: stopped after " << a.max_solutions << " solutions (--max-solutions)\n";
  if (c.json_mode()) out << answers.dump() << "\n";
  if (count == 0) {
    if (!c.json_mode()) out << "false.\n";
    return kNoAnswer;
  }
  return kOk;
}

}  // namespace

Registered add(CLI::App& cmd) {
  auto a = std::make_shared<QueryArgs>();
  cmd.add_option("GOAL", a->goal, "a Prolog goal, e.g. 'route(kitchen, bedroom, R)'")->required();
  cmd.add_option("--time-limit", a->time_limit, "seconds the goal may run")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_option("--inferences", a->inferences, "inferences the goal may use")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_option("--max-solutions", a->max_solutions, "stop after this many solutions")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  add_kb_options(&cmd, a->kb);
  cmd.footer("Example: hestia query 'reachable(kitchen, Nodes)' --json");
  return {[a](std::ostream& out, std::ostream& err) { return cmd_query(*a, out, err); }, {}, a};
}

}  // namespace hestia::controller::commands::query
