// Task scripts, read by task_script:read_script/3 (see script.hpp).
#include "hestia/controller/script.hpp"

#include <algorithm>

#include "hestia/kb/api.hpp"

namespace hestia::controller {

using kb::Value;

namespace {

std::string summary(const std::vector<kb::Diagnostic>& ds) {
  std::size_t errors = 0;
  for (const auto& d : ds) errors += d.severity == kb::Diagnostic::Severity::Error;
  return "the task script has " + std::to_string(errors) + (errors == 1 ? " error" : " errors") +
         (ds.empty() ? "" : "; the first: " + ds.front().to_string());
}

}  // namespace

ScriptError::ScriptError(std::vector<kb::Diagnostic> diagnostics)
    : kb::Error(summary(diagnostics)), diagnostics_(std::move(diagnostics)) {}

Script load_script(kb::Engine& engine, const std::filesystem::path& file) {
  kb::api::ScriptRead read = kb::api::read_script(engine, file.string());
  std::vector<kb::Diagnostic> diags = std::move(read.diagnostics);
  const bool error = std::any_of(diags.begin(), diags.end(), [](const kb::Diagnostic& d) {
    return d.severity == kb::Diagnostic::Severity::Error;
  });
  if (error) throw ScriptError(std::move(diags));
  // script(Start, Robot, Speed, TurnRate, End, Tasks, Events, Policies, Title)
  const auto& a = read.script.args();
  Script s;
  s.file = file;
  s.warnings = std::move(diags);
  s.start = a.at(0).as_double();
  const Value& robot = a.at(1);
  if (robot.functor() == "node") {
    s.robot_node = robot.args().at(0).as_atom();
  } else {
    s.robot_pose = {robot.args().at(0).as_double(), robot.args().at(1).as_double(), robot.args().at(2).as_double()};
  }
  s.speed = a.at(2).as_double();
  s.turn_rate = a.at(3).as_double();
  s.end = a.at(4).as_double();
  s.house_tasks = a.at(5).is_atom();
  if (!s.house_tasks) s.task_facts = a.at(5).as_list();
  for (const Value& e : a.at(6).as_list()) {
    ScriptEvent ev;
    ev.time = e.args().at(0).as_double();
    ev.term = e.args().at(1);
    ev.kind = ev.term.functor();
    ev.line = static_cast<int>(e.args().at(2).as_int());
    s.events.push_back(std::move(ev));
  }
  s.policies = a.at(7);
  s.title = a.at(8).text();
  return s;
}

}  // namespace hestia::controller
