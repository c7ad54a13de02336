// hestia query: a read-only Prolog goal over the knowledge base, within limits.
#include <CLI/CLI.hpp>
#include <iostream>
#include <string>

#include "command.hpp"
#include "answers.hpp"
#include "subcommand.hpp"

namespace hestia::controller::commands::query {
namespace {

struct QueryArgs {
  KbOptions kb;
  std::string goal;
  double time_limit = kQuerySeconds;
  std::int64_t inferences = kQueryInferences;
  std::size_t max_solutions = kQueryMaxSolutions;
};

int cmd_query(const QueryArgs& a, std::ostream& out, std::ostream& err) {
  Command c(a.kb, out, err);
  kb::Engine& e = c.kb().engine();
  const kb::QueryLimits limits{a.time_limit, a.inferences, true};
  const QuerySolutions sols = run_query(e, a.goal, limits, a.max_solutions);
  if (c.json_mode()) {
    out << sols.to_json().dump() << "\n";
  } else {
    for (const auto& row : sols.rows) {
      std::string line;
      for (const auto& [name, value] : row) line += (line.empty() ? "" : ",\n") + name + " = " + value.to_prolog();
      out << (line.empty() ? "true" : line) << ".\n";
    }
  }
  if (sols.truncated) err << "hestia: stopped after " << a.max_solutions << " solutions (--max-solutions)\n";
  const std::size_t count = sols.rows.size();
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
