// The one mapping from exceptions to error reports: see errors.hpp.
#include "errors.hpp"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <sstream>

#include "hestia/controller/script.hpp"
#include "hestia/kb/api.hpp"
#include "hestia/kb/state_store.hpp"

namespace hestia::controller {

CommandError::CommandError(std::string code, const std::string& message, std::string hint, json extra,
                           int exit_code, int http_status, std::vector<std::string> details)
    : std::runtime_error(message),
      code_(std::move(code)),
      hint_(std::move(hint)),
      extra_(std::move(extra)),
      exit_code_(exit_code),
      http_status_(http_status),
      details_(std::move(details)) {}

json diagnostic_json(const kb::Diagnostic& d) {
  return {{"file", d.file},
          {"line", d.line},
          {"col", d.column},
          {"severity", kb::Diagnostic::severity_name(d.severity)},
          {"code", d.code},
          {"message", d.message}};
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t prev = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cur = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
      prev = cur;
    }
  }
  return row[b.size()];
}

namespace {

ErrorReport make(std::string code, std::string message, std::string hint, int exit_code, int http_status,
                 const json& extra = nullptr, std::vector<std::string> details = {}) {
  ErrorReport r;
  r.code = std::move(code);
  r.message = std::move(message);
  r.hint = std::move(hint);
  r.exit_code = exit_code;
  r.http_status = http_status;
  r.details = std::move(details);
  r.body = {{"error", r.code}, {"message", r.message}};
  if (!r.hint.empty()) r.body["hint"] = r.hint;
  if (extra.is_object())
    for (const auto& [k, v] : extra.items()) r.body[k] = v;
  return r;
}

ErrorReport with_diagnostics(std::string code, std::string message, std::string hint,
                             const std::vector<kb::Diagnostic>& diags) {
  json list = json::array();
  std::vector<std::string> lines;
  for (const auto& d : diags) {
    list.push_back(diagnostic_json(d));
    lines.push_back(d.to_string());
  }
  return make(std::move(code), std::move(message), std::move(hint), kInputError, 422, {{"diagnostics", list}},
              std::move(lines));
}

int state_http_status(kb::StateError::Code c) {
  using C = kb::StateError::Code;
  switch (c) {
    case C::NotFound: return 404;
    case C::Permission: return 403;
    case C::Locked: return 503;
    case C::ReadOnly:
    case C::TooNew:
    case C::NeedsMigration:
    case C::OtherHouse: return 409;
    case C::Io: return 500;
    case C::InvalidArgument:
    case C::NotAFile:
    case C::Corrupt: return 422;
  }
  return 500;
}

// 10000000 as "10,000,000", 2.0 as "2", 0.5 as "0.5".
std::string amount_text(double x) {
  std::ostringstream s;
  if (x == std::floor(x) && std::abs(x) < 1e15) {
    std::string digits = std::to_string(static_cast<long long>(x));
    for (int i = static_cast<int>(digits.size()) - 3; i > 0; i -= 3) digits.insert(static_cast<std::size_t>(i), ",");
    return digits;
  }
  s << x;
  return s.str();
}

std::string raise_hint(const ErrorContext& ctx, const char* option, const char* unit) {
  if (ctx.surface == Surface::Http) return "ask a narrower question (the service's limits are fixed: docs/serve.md)";
  const std::string how = ctx.surface == Surface::Console ? std::string("start the console with a higher ") + option
                                                          : std::string("raise the limit with ") + option + " " + unit;
  return "ask a narrower question, or " + how;
}

ErrorReport from_prolog(const kb::PrologError& e, const ErrorContext& ctx) {
  const std::string formal = e.formal_name();
  const kb::Value& f = e.formal();
  const bool console = ctx.surface == Surface::Console;

  if (formal == "existence_error" && f.args().size() == 2 && f.args()[0].is_atom()) {
    const std::string& kind = f.args()[0].as_atom();
    const kb::Value& what = f.args()[1];
    const std::string name = what.is_atom() ? what.as_atom() : what.to_prolog();
    if (kind == "procedure") {
      std::optional<std::string> text;
      try {
        if (ctx.unknown_predicate) text = ctx.unknown_predicate(what);
      } catch (const std::exception&) {  // the plain wording, then
      }
      return make("unknown_predicate", text ? *text : "unknown predicate " + name, {}, kInputError, 400,
                  {{"predicate", name}});
    }
    if (kind == "waypoint")
      return make("no_waypoint", "node '" + name + "' has no waypoint(Node, X, Y, Yaw) fact",
                  "add one to the house's facts", kInputError, 422, {{"node", name}});
    std::vector<std::string> close;
    try {
      if (ctx.suggest) close = ctx.suggest(kind, name);
    } catch (const std::exception&) {  // a suggestion is never worth failing for
    }
    std::string message = "unknown " + kind + " '" + name + "'";
    std::string hint;
    if (!close.empty()) {
      message += "; did you mean ";
      for (std::size_t i = 0; i < close.size(); ++i) message += (i ? ", " : "") + close[i];
      message += "?";
    } else if (kind == "node" || kind == "door") {
      const std::string goal = kind == "door" ? "door(D)" : "node(N)";
      hint = console                           ? "`" + goal + ".` lists the known ones"
             : ctx.surface == Surface::Http ? "POST /api/v1/query {\"goal\": \"" + goal + "\"} lists the known ones"
                                            : "`hestia query '" + goal + "'` lists the known ones";
    }
    const int status = ctx.surface == Surface::Http && kind == "node" ? 400 : 404;
    return make("unknown_" + kind, message, hint, kInputError, status, {{kind, name}, {"suggestions", close}});
  }
  if (formal == "time_limit_exceeded") {
    const std::string after =
        ctx.limits && ctx.limits->seconds > 0 ? "stopped after " + amount_text(ctx.limits->seconds) + " s" : "stopped";
    return make(formal, after + ": the goal ran too long (time limit)", raise_hint(ctx, "--time-limit", "SECONDS"),
                kInputError, 503, {{"limit", "time"}});
  }
  if (formal == "resource_error") {
    const std::string resource = f.args().size() == 1 && f.args()[0].is_atom() ? f.args()[0].as_atom() : "";
    if (resource == "inferences") {
      const std::string after = ctx.limits && ctx.limits->inferences > 0
                                    ? "stopped after " + amount_text(static_cast<double>(ctx.limits->inferences)) +
                                          " inferences"
                                    : "stopped";
      return make(formal, after + ": the goal did too much work (inference limit)",
                  raise_hint(ctx, "--inferences", "N"), kInputError, 503, {{"limit", "inferences"}});
    }
    const bool memory = resource == "memory" || resource.find("stack") != std::string::npos || resource == "trail";
    if (memory)
      return make(formal, "stopped: the goal ran out of memory (" + resource + " limit)", "ask a narrower question",
                  kInputError, 503, {{"limit", resource}});
    if (resource == "answer_size")
      return make(formal, "stopped: the answer is too large to copy out (answer size limit)",
                  "ask for less: count the solutions (aggregate_all(count, Goal, N)) or take a part of a list",
                  kInputError, 503, {{"limit", resource}});
    // Another resource (query_size, ...): Prolog's own words name it.
    return make(formal, e.what(), {}, kInputError, 503, {{"limit", resource}});
  }
  if (formal == "permission_error")
    return make(formal, e.what(),
                console ? "goals may only read the knowledge base; change doors through `open` and `close`"
                        : "queries may only read the knowledge base; change doors and facts through their commands",
                kInputError, 403);
  if (formal == "syntax_error") {
    // A goal's text: error(syntax_error(What), string(Text, CharPos)) names
    // the character where reading stopped (0-based).
    json extra = json::object();
    if (f.args().size() == 1 && f.args()[0].is_atom()) extra["syntax"] = f.args()[0].as_atom();
    const kb::Value& t = e.term();
    using K = kb::Value::Kind;
    if (t.kind() == K::Compound && t.args().size() == 2) {
      const kb::Value& where = t.args()[1];
      if (where.kind() == K::Compound && where.functor() == "string" && where.args().size() == 2 &&
          where.args()[1].kind() == K::Integer)
        extra["position"] = where.args()[1].as_int();
    }
    return make(formal, e.what(), {}, kInputError, 400, extra);
  }
  return make(formal.empty() ? "prolog_error" : formal, e.what(), {}, kInputError, 422);
}

}  // namespace

ErrorReport report_error(const std::exception_ptr& e, const ErrorContext& ctx) {
  try {
    std::rethrow_exception(e);
  } catch (const CommandError& c) {
    return make(c.code(), c.what(), c.hint(), c.exit_code(), c.http_status(), c.extra(), c.details());
  } catch (const kb::FactsError& fe) {
    return with_diagnostics("invalid_facts", "the facts have errors",
                            "fix them and run again (`hestia check` lists them)", fe.diagnostics());
  } catch (const ScriptError& se) {
    return with_diagnostics("invalid_script", "the task script has errors",
                            "fix them and run again (format: docs/controller.md)", se.diagnostics());
  } catch (const kb::StateError& se) {
    // what() already ends with the advice ("...; ADVICE").
    return make(std::string("state_") + kb::to_string(se.code()), se.what(), {}, kInputError,
                state_http_status(se.code()), {{"file", se.file().string()}});
  } catch (const LimitedGoalError& le) {
    ErrorContext limited = ctx;
    limited.limits = le.limits();
    return from_prolog(le, limited);
  } catch (const kb::PrologError& pe) {
    return from_prolog(pe, ctx);
  } catch (const kb::Error& ke) {
    return make("input", ke.what(), {}, kInputError, 422);
  } catch (const std::exception& se) {
    return make("internal", std::string("internal error: ") + se.what(),
                "this is a bug in hestia; please report it with the command that caused it", kInputError, 500);
  } catch (...) {
    return make("internal", "internal error: an unknown exception",
                "this is a bug in hestia; please report it with the command that caused it", kInputError, 500);
  }
}

ErrorContext engine_error_context(Surface surface) {
  ErrorContext ctx;
  ctx.surface = surface;
  ctx.suggest = [](const std::string& kind, const std::string& name) {
    return kb::api::suggestions(kb::Engine::instance(), kind, name);
  };
  ctx.unknown_predicate = [](const kb::Value& indicator) -> std::optional<std::string> {
    // The house tests' wording and suggestions ("did you mean route/3?").
    return kb::api::unknown_predicate_text(kb::Engine::instance(), indicator);
  };
  return ctx;
}

int print_error(const ErrorReport& r, bool as_json, std::ostream& out, std::ostream& err) {
  for (const auto& d : r.details) err << d << "\n";
  err << "hestia: error: " << r.message << "\n";
  if (!r.hint.empty()) err << "hestia: " << r.hint << "\n";
  err.flush();
  if (as_json) out << r.body.dump() << "\n" << std::flush;
  return r.exit_code;
}

}  // namespace hestia::controller
