// `hestia console`: an interactive query console over the knowledge base.
//
// Contract
// - Input is read line by line. A line whose first word is a console
//   command (help, route, why, doors, open, close, hazards, people, check,
//   reload, test, quit) runs that command. Any other line that looks like Prolog
//   (it ends with `.` or holds one of ()[]{},=:;|\'"<>) starts a raw goal,
//   which may go on over several lines until one ends with `.`; anything
//   else is an unknown command.
// - Raw goals run through Engine::query with QueryLimits{time_limit,
//   inferences, sandboxed}: read-only, in a Prolog thread of their own with
//   a stack limit (hestia_host:limited_call/2), so no goal can escape its
//   limits, change the knowledge base or end the process. Answers print as
//   the swipl toplevel does: `X = a, Y = b ;` between solutions, `.` after
//   the last, `true.` / `false.`.
// - Non-interactive (stdin not a terminal): no prompt or banner; every
//   solution of a goal is printed, up to max_solutions; with --json one JSON
//   object per command on stdout ({"command", "ok", ...}; errors as
//   {"ok": false, "error", "message"}). Messages go to stderr. Exit code 1 if
//   any command failed (an error, a limit, an unknown command), else 0; a
//   goal without solutions or a missing route is an answer, not a failure.
// - Interactive (stdin and stdout terminals): libedit line editing with the
//   prompt `hestia> ` (`|    ` for goal continuation lines), persistent
//   history (history_file, default $XDG_DATA_HOME/hestia/console_history; a
//   goal typed over several lines is one entry), tab completion of commands,
//   of the predicates a goal can call (`name(`) and of node, door and person
//   names, `;` for the next solution and Enter to stop, colour unless
//   NO_COLOR is set. Ctrl-C stops a running goal ("interrupted", the prompt
//   comes back), clears the line at the prompt and never ends the session;
//   `quit` or end of input (Ctrl-D) leaves with exit code 0, whatever
//   failed before (each error was shown as it came).
// - `help` shows its examples in the loaded house's names; an unknown
//   predicate in a goal gets the house tests' "did you mean route/3?".
// - `open D` / `close D` go through KnowledgeBase::set_door_state (store
//   first, engine second) with source "console"; the state file is created
//   if absent. `reload` re-reads the facts files: a bad edit is reported
//   and the facts (and the state) in force stay.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>

#include "command.hpp"

namespace hestia::controller {

struct ConsoleArgs {
  KbOptions kb;
  double time_limit = 2.0;
  std::int64_t inferences = 10'000'000;
  std::string history_file;  // empty: $XDG_DATA_HOME/hestia/console_history
  std::size_t max_solutions = 100;
};

// Runs the console until `quit` or the end of input. Interactive mode is
// used only when `in` is std::cin and both stdin and stdout are terminals.
int cmd_console(const ConsoleArgs& a, std::istream& in, std::ostream& out, std::ostream& err);

}  // namespace hestia::controller
