// The one error boundary of the `hestia` application (internal to it).
//
// Contract
// - Commands do not format errors. They throw: a CommandError (below) for
//   what they find wrong themselves, or let the knowledge base's exceptions
//   (kb::FactsError, kb::StateError, kb::PrologError, kb::Error) and the
//   controller's ScriptError propagate.
// - report_error() maps ANY exception to one ErrorReport: a stable code, a
//   message for people (what is wrong, naming it), a hint (what to do next;
//   may be empty), the exit code (cli.hpp: 1 usage or input error, 2 no
//   answer), an HTTP status for a future API, and the JSON error object
//   {"error": code, "message": message, "hint"?: ..., kind-specific keys
//   such as "diagnostics", "suggestions", "door"}.
// - The mapping is pure: it depends on neither CLI11 nor streams nor the
//   engine. What needs the engine (names close to an unknown one, the wording
//   of an unknown predicate) comes through ErrorContext's callbacks; a
//   callback that is empty or throws just leaves that part out.
// - Printing is the caller's: the CLI prints `hestia: error: MESSAGE` and
//   `hestia: HINT` on stderr and, with --json, the JSON object on stdout
//   (print_error); the console adds its own keys to the object.
// - Not thread-safe beyond what the callbacks are; the mapping itself keeps
//   no state.
#pragma once

#include <exception>
#include <functional>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli.hpp"
#include "hestia/kb/engine.hpp"

namespace hestia::controller {

using json = nlohmann::ordered_json;

// An error a command found itself. `extra` holds kind-specific JSON keys
// (an object, or null); `details` are lines shown before the message (e.g.
// the diagnostics of a file), in text output only.
class CommandError : public std::runtime_error {
 public:
  CommandError(std::string code, const std::string& message, std::string hint, json extra, int exit_code,
               int http_status, std::vector<std::string> details = {});
  const std::string& code() const { return code_; }
  const std::string& hint() const { return hint_; }
  const json& extra() const { return extra_; }
  int exit_code() const { return exit_code_; }
  int http_status() const { return http_status_; }
  const std::vector<std::string>& details() const { return details_; }

 private:
  std::string code_, hint_;
  json extra_;
  int exit_code_, http_status_;
  std::vector<std::string> details_;
};

// The command was asked wrongly: a missing, extra, conflicting or malformed
// option or argument. Exit 1, HTTP 400. Code "usage" unless given.
class UsageError : public CommandError {
 public:
  explicit UsageError(const std::string& message, std::string hint = {}, std::string code = "usage",
                      json extra = nullptr)
      : CommandError(std::move(code), message, std::move(hint), std::move(extra), kInputError, 400) {}
};

// The input given cannot be used: a file that does not exist or does not
// parse, a name the house does not have, a value out of range. Exit 1,
// HTTP 422 unless given (404 for something named that does not exist).
class InputError : public CommandError {
 public:
  InputError(std::string code, const std::string& message, std::string hint = {}, json extra = nullptr,
             int http_status = 422, std::vector<std::string> details = {})
      : CommandError(std::move(code), message, std::move(hint), std::move(extra), kInputError, http_status,
                     std::move(details)) {}
};

// The question was fine and has no answer (no route, nobody enrolled).
// Exit 2, HTTP 404.
class NoAnswer : public CommandError {
 public:
  NoAnswer(std::string code, const std::string& message, std::string hint = {}, json extra = nullptr)
      : CommandError(std::move(code), message, std::move(hint), std::move(extra), kNoAnswer, 404) {}
};

// A request the service (`hestia serve`) refuses itself, before or instead
// of an answer: 401 unauthorized, 403 forbidden, 404 not_found, 405
// method_not_allowed, 413 payload_too_large, a 400 of the HTTP layer. Its
// exit code means nothing (no process ends).
class RequestError : public CommandError {
 public:
  RequestError(int http_status, std::string code, const std::string& message, std::string hint = {},
               json extra = nullptr)
      : CommandError(std::move(code), message, std::move(hint), std::move(extra), kInputError, http_status) {}
};

// A Prolog error of a goal that ran under limits (a query, a console goal):
// rethrown as this, its report names the limits that stopped it.
class LimitedGoalError : public kb::PrologError {
 public:
  LimitedGoalError(const kb::PrologError& e, const kb::QueryLimits& limits)
      : kb::PrologError(e.what(), e.term()), limits_(limits) {}
  const kb::QueryLimits& limits() const { return limits_; }

 private:
  kb::QueryLimits limits_;
};

struct ErrorReport {
  std::string code;                  // stable, for scripts: "unknown_node", "usage", "state_locked", ...
  std::string message;               // for people: what is wrong, naming it
  std::string hint;                  // what to do next; empty: nothing to add
  std::vector<std::string> details;  // lines shown before the message (diagnostics); text only
  int exit_code = kInputError;       // cli.hpp
  int http_status = 500;
  json body;                         // {"error": code, "message": message, ["hint"], kind-specific keys}
};

// Where the report is shown: hints name what the user can do there, and
// statuses fit the surface. Http (`hestia serve`): a node named in a
// request's parameters that the house does not have (unknown_node) is the
// client's bad request, 400, not a missing resource (docs/serve.md).
enum class Surface { Cli, Console, Http };

struct ErrorContext {
  Surface surface = Surface::Cli;
  // Up to a few known names close to `name`, an unknown `kind` (node, door,
  // person, ...); empty when none is close. Unset: no suggestions.
  std::function<std::vector<std::string>(const std::string& kind, const std::string& name)> suggest;
  // The wording of an unknown predicate, given its indicator Name/Arity
  // (e.g. "unknown predicate rout/3; did you mean route/3?"). Unset or
  // nullopt: a plain wording.
  std::function<std::optional<std::string>(const kb::Value& indicator)> unknown_predicate;
  // The limits the failing goal ran under, for the limit messages; unset:
  // the message does not name the amount.
  std::optional<kb::QueryLimits> limits;
};

// What the mapping needs from the engine: "did you mean" names
// (kb::api::suggestions) and the house tests' wording of an unknown
// predicate, from the knowledge base loaded in this process (the engine
// singleton). The callbacks are called only while mapping an error.
ErrorContext engine_error_context(Surface surface);

// The report of an exception; never throws for any exception (an unknown
// one is an internal error, code "internal", HTTP 500).
ErrorReport report_error(const std::exception_ptr& e, const ErrorContext& ctx = {});

// Shows a report as the CLI does: the details, `hestia: error: MESSAGE` and
// `hestia: HINT` on `err`; with `as_json` also the JSON object on `out`.
// Returns the report's exit code.
int print_error(const ErrorReport& r, bool as_json, std::ostream& out, std::ostream& err);

// One diagnostic as JSON: file, line, col, severity, code, message.
json diagnostic_json(const kb::Diagnostic& d);

// Levenshtein distance (bytes), for "did you mean" over short name lists.
std::size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace hestia::controller
