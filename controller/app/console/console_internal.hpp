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

// Ctrl-C during a goal (interactive mode). The goal runs in a worker
// thread under limited_call/2 (QueryLimits) while this (the main) thread
// waits for it inside Prolog; a signal handler can do nothing there, so a
// watcher thread (SIGINT blocked) waits for notify() and then throws
// an interrupt into the main thread (kb::Engine::interrupt()). The
// main thread's limited_call then stops the worker as it does on a time
// limit (abort, reaped in the background), and the goal ends with that
// exception. Only the main thread's waiting is interrupted, never the
// worker, so no catch/3 in the goal can swallow it.
// Thread safety: arm/disarm on the thread that runs goals; notify() is
// async-signal-safe.
class Interrupter {
 public:
  Interrupter();  // starts the watcher; the caller is the goal thread
  ~Interrupter();
  Interrupter(const Interrupter&) = delete;
  Interrupter& operator=(const Interrupter&) = delete;

  // Between arm() and disarm(), notify() interrupts the goal thread's
  // Prolog work once.
  void arm();
  // True if an interrupt was sent since arm(); one still pending in Prolog
  // is taken there, so it cannot hit a later query.
  bool disarm();
  // From a SIGINT handler.
  static void notify();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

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
  // Predicates a goal can call by name, as `name(` (`name` for arity 0),
  // for completion.
  std::vector<std::string> predicates();

  // Interactive mode: asked after each solution of a goal while more may
  // come; true for the next solution.
  std::function<bool()> want_more;
  // Interactive mode: lets Ctrl-C stop a running goal ("interrupted").
  Interrupter* interrupter = nullptr;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  bool failed_ = false;
};

// The libedit front end (console_edit.cpp). Returns the exit code.
int run_interactive(Session& s, const ConsoleArgs& a, std::ostream& out);

}  // namespace hestia::controller::console
