// The endpoints of `hestia serve` beyond the service's own (health, route,
// doors, state: server.cpp), grouped by what they answer (docs/serve.md).
//
// Each handler answers one request with the JSON the CLI's --json prints
// for the same question (the builders in shared/: answers.hpp,
// state_json.hpp, route.hpp), and throws for everything else: a bad body
// or parameter is a UsageError (400: "invalid_json", "invalid_body" naming
// the field, "usage"), the rest what the knowledge base throws. The caller
// (Service::guarded) has authenticated the token and checked the role, and
// maps every exception with report_error (Surface::Http).
//
// Writes (POST/DELETE hazards) are committed to the state store first, then
// believed, then answered (KnowledgeBase's contract); the log names the
// token, "token:NAME" or "token:NAME/SOURCE".
//
// Thread safety: as kb::KnowledgeBase; handlers keep no state of their own.
#pragma once

#include <httplib.h>

#include <filesystem>
#include <string>
#include <vector>

#include "command.hpp"
#include "hestia/kb/knowledge_base.hpp"
#include "tokens.hpp"

namespace hestia::controller::serve {

// Sets the status and the body (the JSON, a newline), type application/json.
void send_json(httplib::Response& res, int status, const json& body);

// The JSON types a body's field may have.
enum class FieldType { String, Number, Object, Array };
struct Field {
  std::string name;
  FieldType type;
  bool required = false;
};
// The request's body as a JSON object with exactly these fields (an
// optional one may be absent; `more`: other field names allowed, each
// checked by the caller). Throws UsageError "invalid_json" (not JSON) or
// "invalid_body" {"field": NAME} (not an object, a missing required field, a
// wrong type, an unknown field), each hint showing `example`.
json object_body(const httplib::Request& req, const std::vector<Field>& fields, const std::string& example,
                 const std::vector<std::string>& more = {});

// "token:NAME", or "token:NAME/SOURCE" when the client names its own source.
std::string token_source(const TokenInfo& who, const json& body);

// The house and what the endpoints below need to know of it.
struct House {
  kb::KnowledgeBase& kb;
  std::vector<std::filesystem::path> facts;  // as given (--facts); empty: the default house
};

namespace endpoints {
// GET /api/v1/waypoints?from=A&to=B: `hestia waypoints A B --json`.
void waypoints(House& h, const httplib::Request& req, httplib::Response& res);
// GET /api/v1/hazards: `hestia hazards --json`.
void hazards(House& h, const httplib::Request& req, httplib::Response& res);
// POST /api/v1/hazards: an observed hazard (201, the hazard object and "seq").
void post_hazard(House& h, const httplib::Request& req, httplib::Response& res, const TokenInfo& who);
// DELETE /api/v1/hazards/{id}: an observed hazard removed (200).
void delete_hazard(House& h, const httplib::Request& req, httplib::Response& res, const TokenInfo& who);
// GET /api/v1/people: `hestia people list --json`, without the face samples'
// fields unless `biometric`.
void people(House& h, httplib::Response& res, bool biometric);
// GET /api/v1/tasks[?now=T]: today's schedule with status (tasks_json(),
// answers.hpp); `now` (any time parse_time() reads) for another moment.
void tasks(House& h, const httplib::Request& req, httplib::Response& res);
// GET /api/v1/log?since=T&limit=N: `hestia log --json` (limit default
// kLogDefault, at most kLogMax).
void log(House& h, const httplib::Request& req, httplib::Response& res);
inline constexpr std::size_t kLogDefault = 100, kLogMax = 1000;
// POST /api/v1/query {"goal"}: `hestia query GOAL --json`, with its limits.
void query(House& h, const httplib::Request& req, httplib::Response& res);
// POST /api/v1/facts/check[?file=NAME], the body a facts file's text:
// `hestia check --json` of it (in place of the house's file NAME if given).
void check_facts(House& h, const httplib::Request& req, httplib::Response& res);
// PUT /api/v1/facts/{file}, the body the file's new text (caretaker): the
// house's file `file` checked in place, then replaced atomically (a temp
// file beside it, fsync, rename; the old text kept as FILE.prev) and the
// engine's facts reloaded. A text with errors changes nothing: 422
// "invalid_facts" with the diagnostics. `file` must name one of the
// house's .pl files (400 otherwise); a folder that is not writable: 409.
// One edit at a time (a mutex of its own).
void put_facts(House& h, const httplib::Request& req, httplib::Response& res, const TokenInfo& who);
// POST /api/v1/tests: `hestia test --json` of the house's tests, run by a
// fresh `hestia` process (the tests' set-ups must not touch the served
// engine), at most kTestsSeconds.
void tests(House& h, httplib::Response& res);
inline constexpr int kTestsSeconds = 60;
}  // namespace endpoints

}  // namespace hestia::controller::serve
