// Internals of `hestia console` shared by console.cpp (commands, goals,
// the non-interactive loop) and console_edit.cpp (libedit front end).
#pragma once

#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "console.hpp"
#include "hestia/kb/knowledge_base.hpp"

namespace hestia::controller::console {

// The console commands, in `help` order.
struct CommandInfo {
  const char* name;
  const char* usage;
  const char* summary;
  const char* example;
};
const std::vector<CommandInfo>& commands();

// What a complete first line of input is.
enum class LineKind { Blank, Command, Goal, Unknown };
LineKind classify(const std::string& line);
// True when goal text (possibly several lines) is complete: it ends with `.`.
bool goal_complete(const std::string& text);
std::string trim(const std::string& s);

class Session {
 public:
  Session(const ConsoleArgs& a, std::ostream& out, std::ostream& err, bool interactive, bool colour);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  // Opens the knowledge base; false (after reporting why) if it cannot be.
  bool start();
  // Runs one command line; false after `quit`.
  bool command(const std::string& line);
  // Runs one complete raw goal (its text, ending with `.`).
  void goal(const std::string& text);
  // Reports an input error that is not a command (unknown command, an
  // unterminated goal at the end of input).
  void input_error(const std::string& code, const std::string& message);

  bool any_failed() const { return failed_; }
  // Node, door and person names, for completion.
  std::vector<std::string> names();

  // Interactive mode: asked after each solution of a goal while more may
  // come; true for the next solution.
  std::function<bool()> want_more;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  bool failed_ = false;
};

// The libedit front end (console_edit.cpp). Returns the exit code.
int run_interactive(Session& s, const ConsoleArgs& a, std::ostream& out);

}  // namespace hestia::controller::console
