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
// Errors: every failure of a request is mapped by report_error (errors.hpp)
// to {"error": code, "message", ...} with its HTTP status; unknown paths
// are 404 and known paths with another method 405, always JSON.
#pragma once

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>

#include "command.hpp"
#include "loop.hpp"

namespace hestia::controller::serve {

struct ServeOptions {
  KbOptions kb;
  std::string listen = "127.0.0.1:8450";  // HOST:PORT; port 0: any free port
  bool insecure = false;                  // allow a non-loopback address without TLS
  int workers = 8;                        // the fixed worker pool
  bool routes = false;                    // --routes: print routes_json() instead of serving
  int max_streams = 64;                   // open event streams (each holds a pool thread of its own)
  int heartbeat_s = 15;                   // seconds between heartbeats on an idle event stream
  bool controller = true;                 // --controller on|off: run the controller loop (loop.hpp)
  LoopOptions loop;                       // --sim, --speed, --robot
};

// The routes the server answers: [{"path": the path as a regular
// expression (httplib's syntax), "methods": ["GET", ...]}], in the order
// they are matched. The test against openapi.json reads it
// (`hestia serve --routes`).
nlohmann::ordered_json routes_json();

// Runs until SIGTERM or SIGINT; returns the exit code (0 after a clean stop).
// Throws UsageError for a bad --listen, CommandError "state_served" when
// another server holds the state file, and what KnowledgeBase throws.
int run_server(const ServeOptions& o, std::ostream& out, std::ostream& err);

}  // namespace hestia::controller::serve
