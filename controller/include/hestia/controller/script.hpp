// Task scripts: a simulated run of the controller, read safely.
//
// A script is a file of Prolog terms read as data by the knowledge base's
// task_script module (kb/prolog/task_script.pl, format in
// docs/controller.md): nothing in it runs, and every problem is a
// kb::Diagnostic at its file:line:col, like a facts file's.
//
// Contract
// - Times are seconds since the Unix epoch (UTC); speed m/s, turn rate
//   rad/s, poses metres/radians in the map frame.
// - load_script() checks the script against the house loaded in the
//   engine (doors, rooms, people and tasks must exist) and throws
//   ScriptError with every diagnostic if any is an error; warnings are
//   returned in Script::warnings. It changes nothing in the engine.
// - Thread safety: as kb::Engine.
#pragma once

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "hestia/controller/sim_base.hpp"
#include "hestia/kb/engine.hpp"
#include "hestia/kb/value.hpp"

namespace hestia::controller {

struct ScriptEvent {
  double time = 0;
  int line = 0;      // where the script says it
  kb::Value term;    // door_closed(D), door_opened(D), person_seen(P, R),
                     // hazard(Id, Kind, Room, Shape), hazard_cleared(Id), task_done(T)
  std::string kind;  // the term's name, e.g. door_closed
};

struct Script {
  std::filesystem::path file;
  std::string title;
  double start = 0, end = 0;
  std::optional<std::string> robot_node;  // robot(Node); else robot_pose is given
  Pose robot_pose;                        // robot(pose(X, Y, Yaw)) (filled for a node by the controller)
  double speed = 0.5;
  double turn_rate = 1.0;
  bool house_tasks = true;           // tasks(house)
  std::vector<kb::Value> task_facts;  // else: task/5, task_duration/2, ... facts
  std::vector<ScriptEvent> events;    // by time, then file order
  kb::Value policies = kb::Value::list({});  // [hazard_policy(Kind, Response), ...]
  std::vector<kb::Diagnostic> warnings;
};

class ScriptError : public kb::Error {
 public:
  explicit ScriptError(std::vector<kb::Diagnostic> diagnostics);
  const std::vector<kb::Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<kb::Diagnostic> diagnostics_;
};

Script load_script(kb::Engine& engine, const std::filesystem::path& file);

}  // namespace hestia::controller
