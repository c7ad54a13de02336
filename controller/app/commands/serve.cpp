// hestia serve: the knowledge base as an HTTP/JSON service (serve/server.hpp).
#include <CLI/CLI.hpp>
#include <iostream>
#include <map>

#include "command.hpp"
#include "serve/server.hpp"
#include "subcommand.hpp"

namespace hestia::controller::commands::serve {

Registered add(CLI::App& cmd) {
  auto a = std::make_shared<controller::serve::ServeOptions>();
  cmd.add_option("--listen", a->listen,
                 "HOST:PORT to listen on; port 0 picks a free port (shown in the start line). A non-loopback "
                 "host needs --insecure: there is no TLS yet")
      ->capture_default_str();
  cmd.add_flag("--insecure", a->insecure,
               "allow a non-loopback --listen without TLS (bearer tokens then travel in clear; a warning is "
               "printed)");
  cmd.add_option("--workers", a->workers, "worker threads answering requests (a fixed pool)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd.add_flag("--routes", a->routes,
               "print the routes it serves ([{\"path\": REGEX, \"methods\": [..]}], JSON) and exit, serving nothing");
  cmd.add_option("--max-streams", a->max_streams,
                 "open event streams (GET /api/v1/events) at most; each has a thread of its own besides the "
                 "workers; one more is refused with 503 too_many_streams")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  cmd.add_option("--heartbeat", a->heartbeat_s, "seconds between heartbeat comments on an idle event stream")
      ->check(CLI::Range(1, 3600))
      ->capture_default_str();
  cmd.add_option("--controller", a->controller,
                 "on: run the controller loop (due tasks start, routes are planned, the simulated base drives "
                 "them; every decision goes to the event log, poses to the event stream); off: the API only")
      ->transform(CLI::IsMember(std::map<std::string, bool>{{"on", true}, {"off", false}}))
      ->default_str("on");
  cmd.add_option("--sim", a->loop.script,
                 "play this task script (docs/controller.md) on the loop's clock: its start, robot, tasks and "
                 "timed events (doors, people, hazards, task_done); the loop idles after its end")
      ->check(CLI::ExistingFile);
  cmd.add_option("--speed", a->loop.speed,
                 "run the loop's clock this many times faster than real time (60: a minute a second); "
                 "1 is real time")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_option("--robot", a->loop.robot,
                 "without --sim: the node where the simulated base starts (default: the first node by name "
                 "with a waypoint/4)");
  add_kb_options(&cmd, a->kb);
  cmd.footer(
      "Prints `hestia: serving HOUSE on http://HOST:PORT (Ctrl-C stops)` on stderr once it listens;\n"
      "SIGINT/SIGTERM stop it cleanly (exit 0). One server per state file. Every endpoint but\n"
      "/api/v1/health needs `Authorization: Bearer TOKEN` (hestia token create). docs/serve.md\n"
      "lists the endpoints and roles. The controller loop runs the house's tasks on the real clock\n"
      "(in the house's time zone, timezone/1), or --sim SCRIPT at --speed N; decisions reach\n"
      "GET /api/v1/events as `decision` events, the robot's pose as `pose` events (at most 5 Hz).\n"
      "Example: hestia serve --listen 127.0.0.1:8450 --state /tmp/state.db\n"
      "Example: hestia serve --sim examples/scripts/thesis_morning.pl --speed 10 --state /tmp/state.db");
  return {[a](std::ostream& out, std::ostream& err) -> int {
            if (a->routes) {
              out << controller::serve::routes_json().dump() << "\n";
              return kOk;
            }
            return controller::serve::run_server(*a, out, err);
          },
          {}, a};
}

}  // namespace hestia::controller::commands::serve
