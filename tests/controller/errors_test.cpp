// The one error mapping of the `hestia` application (controller/app/shared/
// errors.hpp): each kind of exception -> code, exit code, HTTP status, JSON.
// The engine-backed suggestions run on the real engine and the bundled house.
#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>

#include "command.hpp"
#include "errors.hpp"
#include "hestia/controller/script.hpp"
#include "hestia/kb/knowledge_base.hpp"
#include "hestia/kb/state_store.hpp"

namespace hc = hestia::controller;
namespace kb = hestia::kb;
using kb::Value;

namespace {

template <class E>
hc::ErrorReport report(const E& e, const hc::ErrorContext& ctx = {}) {
  return hc::report_error(std::make_exception_ptr(e), ctx);
}

kb::PrologError prolog(Value formal, const std::string& what = "prolog says no") {
  return kb::PrologError(what, Value::compound("error", {std::move(formal), Value::atom("context")}));
}

kb::Diagnostic diagnostic() {
  kb::Diagnostic d;
  d.file = "house.pl";
  d.line = 3;
  d.column = 7;
  d.code = "syntax";
  d.message = "syntax error";
  return d;
}

}  // namespace

TEST(ErrorReport, UsageErrorIsExitOneHttp400WithItsKeys) {
  const auto r = report(hc::UsageError("ACTION: 'shut' is not one of: open, close", "`hestia door --help` shows the options",
                                       "invalid_choice", {{"choices", {"open", "close"}}}));
  EXPECT_EQ(r.code, "invalid_choice");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.http_status, 400);
  EXPECT_EQ(r.body["error"], "invalid_choice");
  EXPECT_EQ(r.body["message"], "ACTION: 'shut' is not one of: open, close");
  EXPECT_EQ(r.body["hint"], "`hestia door --help` shows the options");
  EXPECT_EQ(r.body["choices"], hc::json::array({"open", "close"}));
}

TEST(ErrorReport, InputErrorAndNoAnswer) {
  const auto in = report(hc::InputError("map_error", "map.yaml: no such file", {}, {{"file", "map.yaml"}}));
  EXPECT_EQ(in.exit_code, 1);
  EXPECT_EQ(in.http_status, 422);
  EXPECT_EQ(in.body["file"], "map.yaml");
  EXPECT_FALSE(in.body.contains("hint"));  // no hint, no key
  const auto none = report(hc::NoAnswer("no_route", "no route from a to b", "`hestia route a b` tells why",
                                        {{"from", "a"}, {"to", "b"}}));
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_EQ(none.http_status, 404);
  EXPECT_EQ(none.body["error"], "no_route");
  EXPECT_EQ(none.body["from"], "a");
}

TEST(ErrorReport, FactsErrorCarriesItsDiagnostics) {
  const auto r = report(kb::FactsError({diagnostic()}));
  EXPECT_EQ(r.code, "invalid_facts");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.http_status, 422);
  ASSERT_EQ(r.body["diagnostics"].size(), 1u);
  EXPECT_EQ(r.body["diagnostics"][0]["line"], 3);
  EXPECT_EQ(r.body["diagnostics"][0]["col"], 7);
  ASSERT_EQ(r.details.size(), 1u);
  EXPECT_EQ(r.details[0], diagnostic().to_string());
  EXPECT_NE(r.hint.find("hestia check"), std::string::npos) << r.hint;
}

TEST(ErrorReport, ScriptErrorCarriesItsDiagnostics) {
  const auto r = report(hc::ScriptError({diagnostic()}));
  EXPECT_EQ(r.code, "invalid_script");
  EXPECT_EQ(r.body["diagnostics"].size(), 1u);
}

TEST(ErrorReport, StateErrorIsStateCode) {
  const auto locked = report(kb::StateError(kb::StateError::Code::Locked, "/tmp/s.db", "locked", "try again"));
  EXPECT_EQ(locked.code, "state_locked");
  EXPECT_EQ(locked.exit_code, 1);
  EXPECT_EQ(locked.http_status, 503);
  EXPECT_EQ(locked.body["file"], "/tmp/s.db");
  EXPECT_NE(locked.message.find("try again"), std::string::npos);
  EXPECT_EQ(report(kb::StateError(kb::StateError::Code::Corrupt, "x", "bad", "")).body["error"], "state_corrupt");
  EXPECT_EQ(report(kb::StateError(kb::StateError::Code::NotFound, "x", "absent", "")).http_status, 404);
}

TEST(ErrorReport, UnknownNameWithSuggestions) {
  hc::ErrorContext ctx;
  ctx.suggest = [](const std::string& kind, const std::string& name) {
    return kind == "node" && name == "kitchn" ? std::vector<std::string>{"kitchen"} : std::vector<std::string>{};
  };
  const auto r = report(prolog(Value::compound("existence_error", {Value::atom("node"), Value::atom("kitchn")})), ctx);
  EXPECT_EQ(r.code, "unknown_node");
  EXPECT_EQ(r.message, "unknown node 'kitchn'; did you mean kitchen?");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.http_status, 404);
  EXPECT_EQ(r.body["node"], "kitchn");
  EXPECT_EQ(r.body["suggestions"], hc::json::array({"kitchen"}));
}

// The service (Surface::Http): a node named in a request's parameters that
// the house lacks is the client's bad request, 400; other kinds stay 404
// (a door in the path, /doors/{door}, is a missing resource).
TEST(ErrorReport, UnknownNodeIs400OverHttpOtherKinds404) {
  hc::ErrorContext http;
  http.surface = hc::Surface::Http;
  const auto node = report(prolog(Value::compound("existence_error", {Value::atom("node"), Value::atom("x")})), http);
  EXPECT_EQ(node.code, "unknown_node");
  EXPECT_EQ(node.http_status, 400);
  EXPECT_EQ(node.hint, "POST /api/v1/query {\"goal\": \"node(N)\"} lists the known ones");
  EXPECT_EQ(report(prolog(Value::compound("existence_error", {Value::atom("door"), Value::atom("x")})), http).http_status,
            404);
  EXPECT_EQ(report(prolog(Value::compound("existence_error", {Value::atom("node"), Value::atom("x")}))).http_status, 404);
}

// A request the service refuses itself is one more typed error.
TEST(ErrorReport, RequestErrorKeepsItsStatus) {
  const auto r = report(hc::RequestError(405, "method_not_allowed", "DELETE is not allowed on /x", "it answers GET"));
  EXPECT_EQ(r.http_status, 405);
  EXPECT_EQ(r.body, hc::json::parse(R"({"error":"method_not_allowed","message":"DELETE is not allowed on /x",
                                        "hint":"it answers GET"})"));
}

// A goal's syntax error names where reading stopped.
TEST(ErrorReport, SyntaxErrorNamesItsPosition) {
  const kb::PrologError e("Syntax error: Operator expected",
                          Value::compound("error", {Value::compound("syntax_error", {Value::atom("operator_expected")}),
                                                    Value::compound("string", {Value::string("door(D . "),
                                                                               Value::integer(6)})}));
  const auto r = report(e);
  EXPECT_EQ(r.http_status, 400);
  EXPECT_EQ(r.body["syntax"], "operator_expected");
  EXPECT_EQ(r.body["position"], 6);
}

TEST(ErrorReport, UnknownNameWithoutSuggestionsSaysHowToList) {
  const auto cli = report(prolog(Value::compound("existence_error", {Value::atom("door"), Value::atom("zzz")})));
  EXPECT_EQ(cli.message, "unknown door 'zzz'");
  EXPECT_EQ(cli.hint, "`hestia query 'door(D)'` lists the known ones");
  EXPECT_EQ(cli.body["suggestions"], hc::json::array());
  hc::ErrorContext console;
  console.surface = hc::Surface::Console;
  EXPECT_EQ(report(prolog(Value::compound("existence_error", {Value::atom("door"), Value::atom("zzz")})), console).hint,
            "`door(D).` lists the known ones");
}

TEST(ErrorReport, ASuggestionThatFailsIsLeftOut) {
  hc::ErrorContext ctx;
  ctx.suggest = [](const std::string&, const std::string&) -> std::vector<std::string> {
    throw std::runtime_error("engine gone");
  };
  const auto r = report(prolog(Value::compound("existence_error", {Value::atom("node"), Value::atom("x")})), ctx);
  EXPECT_EQ(r.code, "unknown_node");
  EXPECT_EQ(r.body["suggestions"], hc::json::array());
}

TEST(ErrorReport, MissingWaypointIsNoWaypoint) {
  const auto r = report(prolog(Value::compound("existence_error", {Value::atom("waypoint"), Value::atom("b")})));
  EXPECT_EQ(r.code, "no_waypoint");
  EXPECT_EQ(r.message, "node 'b' has no waypoint(Node, X, Y, Yaw) fact");
  EXPECT_EQ(r.body["node"], "b");
}

TEST(ErrorReport, LimitsAreWordedForPeople) {
  const kb::QueryLimits limits{10.0, 5'000'000, true};
  const auto time = report(hc::LimitedGoalError(kb::PrologError("Time limit exceeded", Value::atom("time_limit_exceeded")),
                                                limits));
  EXPECT_EQ(time.code, "time_limit_exceeded");
  EXPECT_EQ(time.message, "stopped after 10 s: the goal ran too long (time limit)");
  EXPECT_NE(time.hint.find("--time-limit"), std::string::npos) << time.hint;
  EXPECT_EQ(time.http_status, 503);
  EXPECT_EQ(time.exit_code, 1);
  EXPECT_EQ(time.body["limit"], "time");

  hc::ErrorContext console;
  console.surface = hc::Surface::Console;
  console.limits = limits;
  const auto inf = report(prolog(Value::compound("resource_error", {Value::atom("inferences")})), console);
  EXPECT_EQ(inf.code, "resource_error");
  EXPECT_EQ(inf.message, "stopped after 5,000,000 inferences: the goal did too much work (inference limit)");
  EXPECT_EQ(inf.hint, "ask a narrower question, or start the console with a higher --inferences");

  const auto stack = report(prolog(Value::compound("resource_error", {Value::atom("stack")})));
  EXPECT_EQ(stack.message, "stopped: the goal ran out of memory (stack limit)");
  // Without the limits the amount is not named.
  EXPECT_EQ(report(kb::PrologError("Time limit exceeded", Value::atom("time_limit_exceeded"))).message,
            "stopped: the goal ran too long (time limit)");
}

TEST(ErrorReport, OtherPrologErrorsKeepTheirFormalName) {
  const auto perm = report(prolog(Value::compound("permission_error", {Value::atom("call"), Value::atom("sandboxed"),
                                                                       Value::atom("halt")})));
  EXPECT_EQ(perm.code, "permission_error");
  EXPECT_EQ(perm.http_status, 403);
  EXPECT_NE(perm.hint.find("only read"), std::string::npos);
  EXPECT_EQ(report(prolog(Value::compound("syntax_error", {Value::atom("operator_expected")}))).http_status, 400);
  const auto type = report(prolog(Value::compound("type_error", {Value::atom("atom"), Value::integer(3)}), "bad type"));
  EXPECT_EQ(type.code, "type_error");
  EXPECT_EQ(type.message, "bad type");
  EXPECT_EQ(report(kb::PrologError("thrown", Value::integer(42))).code, "prolog_error");
}

TEST(ErrorReport, KbErrorIsInputAndAnythingElseInternal) {
  const auto in = report(kb::Error("no such folder"));
  EXPECT_EQ(in.code, "input");
  EXPECT_EQ(in.exit_code, 1);
  const auto bug = report(std::logic_error("oops"));
  EXPECT_EQ(bug.code, "internal");
  EXPECT_EQ(bug.http_status, 500);
  EXPECT_EQ(bug.message, "internal error: oops");
  EXPECT_EQ(hc::report_error(std::make_exception_ptr(42)).code, "internal");
}

TEST(ErrorReport, PrintedAsTheCliShowsIt) {
  const auto r = report(kb::FactsError({diagnostic()}));
  std::ostringstream out, err;
  EXPECT_EQ(hc::print_error(r, /*as_json=*/true, out, err), 1);
  EXPECT_EQ(err.str(), diagnostic().to_string() + "\nhestia: error: the facts have errors\nhestia: " + r.hint + "\n");
  EXPECT_EQ(hc::json::parse(out.str())["error"], "invalid_facts");
  std::ostringstream quiet;
  hc::print_error(r, /*as_json=*/false, quiet, err);
  EXPECT_EQ(quiet.str(), "");
}

// The engine-backed context: real suggestions and the house tests' wording
// of an unknown predicate, from the bundled house.
TEST(ErrorReport, EngineContextSuggestsFromTheHouse) {
  kb::KnowledgeBase house(kb::KnowledgeBase::Options{});
  const auto ctx = hc::engine_error_context(hc::Surface::Cli);
  const auto door = report(prolog(Value::compound("existence_error", {Value::atom("door"), Value::atom("dor_one")})), ctx);
  EXPECT_EQ(door.body["suggestions"][0], "door_one") << door.body;
  const auto pred = report(prolog(Value::compound("existence_error",
                                                  {Value::atom("procedure"),
                                                   Value::compound("/", {Value::atom("rout"), Value::integer(3)})})),
                           ctx);
  EXPECT_EQ(pred.code, "unknown_predicate");
  EXPECT_NE(pred.message.find("did you mean route/3"), std::string::npos) << pred.message;
}

TEST(EditDistance, CountsEdits) {
  EXPECT_EQ(hc::edit_distance("rout", "route"), 1u);
  EXPECT_EQ(hc::edit_distance("", "abc"), 3u);
  EXPECT_EQ(hc::edit_distance("kitten", "sitting"), 3u);
}
