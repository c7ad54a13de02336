// `hestia serve`: the knowledge base as a long-running HTTP/JSON service.
//
// Threading: cpp-httplib runs each request on a fixed pool of worker
// threads (new_task_queue); each handler calls the one KnowledgeBase
// directly. That is its contract (knowledge_base.hpp, engine.hpp): calls
// from any thread, each long-lived pool thread gets its own Prolog engine
// on first use, mutators are serialised and committed to the state store
// before the engine believes them. So a door PUT is durable before its 2xx.
//
// One server per state file: an exclusive flock(2) on "<state>.serve.lock"
// held for the process's life (released by the kernel even on SIGKILL).
//
// Limits (limits.hpp, docs/serve.md "Limits"): each connection is watched
// from its accept, so a request not read whole by --request-deadline, or
// reading more bytes than it may, is cut off (closed, no answer); bodies
// over their route's limit are 413, too many headers 431, a token over its
// rate 429 with Retry-After. CORS headers only for --cors-origin origins.
// TLS: --tls-cert/--tls-key serve HTTPS (httplib::SSLServer, OpenSSL); a
// non-loopback --listen needs it unless --insecure.
//
// Errors: every failure of a request is mapped by report_error (errors.hpp)
// to {"error": code, "message", ...} with its HTTP status; unknown paths
// are 404 and known paths with another method 405, always JSON.
#pragma once

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "command.hpp"
#include "loop.hpp"

namespace hestia::controller::serve {

struct ServeOptions {
  KbOptions kb;
  std::string listen = "127.0.0.1:8450";  // HOST:PORT; port 0: any free port
  bool insecure = false;                  // allow a non-loopback address without TLS
  // The fixed worker pool. cpp-httplib keeps a keep-alive connection on
  // one worker until it closes, so this is also how many clients are
  // answered at once: 8 left 42 of 50 benchmark clients queued behind
  // others' connections (seconds of p99, bench/serve_load_bench.cpp).
  int workers = 64;
  bool routes = false;                    // --routes: print routes_json() instead of serving
  int max_streams = 64;                   // open event streams (each holds a pool thread of its own)
  int heartbeat_s = 15;                   // seconds between heartbeats on an idle event stream
  std::string log_format = "text";        // the server's own log on stderr: text | json (server_log.hpp)
  std::string log_max_age = "90d";        // the event log's retention (log_retention.hpp, retention.hpp)
  std::string log_max_size = "256MiB";
  int log_prune_every_s = 3600;           // seconds between applications of the retention policy
  // The limits on clients (limits.hpp, docs/serve.md "Limits").
  double request_deadline_s = 10;         // to read one whole request, headers and body
  // How long a connection may stay silent in the middle of a request (or a
  // write of an answer may stall) before it is closed. A POST that declares
  // no length waits this long for its body, so the HTTP fuzz target sets it
  // far lower to keep such inputs from costing 5 s each.
  double read_timeout_s = 5;
  long long max_body = 64 * 1024;         // bytes of a request body (a PCD upload has its own, larger limit)
  std::string rate_limit = "2000/s";      // requests a second per token ("N/s" or "off")
  double rate_burst = 0;                  // the token bucket's size; 0: one second's worth
  std::vector<std::string> cors_origins;  // origins answered with CORS headers; none: CORS off
  std::string tls_cert, tls_key;          // PEM files: serve HTTPS (both or neither)
  bool controller = true;                 // --controller on|off: run the controller loop (loop.hpp)
  // --heavy-routes on|off: GET /api/v1/plan and POST /api/v1/observations/cloud
  // with the handlers hestia-full registers (heavy_endpoints.hpp); off: they
  // answer 501, and `hestia serve` runs in the light binary (a tenth of the
  // start time, a sixth of the resident memory: docs/serve.md "Two binaries").
  bool heavy_routes = true;
  LoopOptions loop;                       // --sim, --speed, --robot
};

// The routes the server answers: [{"path": the path as a regular
// expression (httplib's syntax), "methods": ["GET", ...]}], in the order
// they are matched. The test against openapi.json reads it
// (`hestia serve --routes`).
nlohmann::ordered_json routes_json();

// Runs until SIGTERM or SIGINT; returns the exit code (0 after a clean stop).
// Throws UsageError for a bad --listen, --rate-limit, TLS files ("tls_file")
// or a non-loopback --listen without TLS or --insecure; CommandError "state_served" when
// another server holds the state file, and what KnowledgeBase throws.
int run_server(const ServeOptions& o, std::ostream& out, std::ostream& err);

}  // namespace hestia::controller::serve
