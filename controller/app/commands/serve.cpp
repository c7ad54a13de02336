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
                 "host needs TLS (--tls-cert, --tls-key) or --insecure")
      ->capture_default_str();
  cmd.add_flag("--insecure", a->insecure,
               "allow a non-loopback --listen without TLS (bearer tokens then travel in clear; a warning is "
               "printed)");
  cmd.add_option("--tls-cert", a->tls_cert,
                 "serve HTTPS with this certificate (PEM; a chain: the server's first); needs --tls-key");
  cmd.add_option("--tls-key", a->tls_key, "the private key (PEM, unencrypted) of --tls-cert");
  cmd.add_option("--request-deadline", a->request_deadline_s,
                 "seconds a client has to send a whole request, headers and body; a slower one is cut off "
                 "(closed without an answer)")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  cmd.add_option("--max-body", a->max_body,
                 "bytes a request body may have (a point cloud upload has its own 64 MiB limit); more: 413 "
                 "payload_too_large")
      ->check(CLI::Range(1LL, 1LL << 30))
      ->capture_default_str();
  cmd.add_option("--rate-limit", a->rate_limit,
                 "requests a second each token may send, N/s, or off; more: 429 rate_limited with Retry-After")
      ->capture_default_str();
  cmd.add_option("--rate-burst", a->rate_burst,
                 "requests a token may send at once above the rate (its bucket's size); 0: one second's worth")
      ->check(CLI::Range(0.0, 1e9))
      ->capture_default_str();
  cmd.add_option("--cors-origin", a->cors_origins,
                 "an origin (scheme://host[:port]) whose browser scripts may call the API: preflights answered, "
                 "CORS headers for it only; repeatable; none: CORS off");
  cmd.add_option("--workers", a->workers, "worker threads answering requests (a fixed pool); a keep-alive connection holds one while it is "
                 "open, so this is how many clients are answered at once")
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
  cmd.add_option("--log-format", a->log_format,
                 "the server's own log on stderr: text (hestia: lines) or json (one object per line); one line "
                 "per request (method, path, status, duration, token name; never a token or a body)")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  cmd.add_option("--log-max-age", a->log_max_age,
                 "the event log (hestia log) keeps events this long: 90d, 12h, or none; applied at start and "
                 "every --log-prune-every (hestia log prune does it once)")
      ->capture_default_str();
  cmd.add_option("--log-max-size", a->log_max_size,
                 "and at most this much of them, the oldest going first: 256MiB, 100MB, or none")
      ->capture_default_str();
  cmd.add_option("--log-prune-every", a->log_prune_every_s, "seconds between applications of the retention policy")
      ->check(CLI::Range(1, 7 * 86400))
      ->capture_default_str();
  cmd.add_option("--controller", a->controller,
                 "on: run the controller loop (due tasks start, routes are planned, the simulated base drives "
                 "them; every decision goes to the event log, poses to the event stream); off: the API only")
      ->transform(CLI::IsMember(std::map<std::string, bool>{{"on", true}, {"off", false}}))
      ->default_str("on");
  cmd.add_option("--heavy-routes", a->heavy_routes,
                 "on: GET /api/v1/plan and POST /api/v1/observations/cloud, for which the server runs in "
                 "hestia-full (OMPL, PCL: about 1 s more to start and 100 MiB more resident); off: those two "
                 "answer 501 and the server stays in the light binary")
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
      "Prints `hestia: serving HOUSE on http(s)://HOST:PORT (Ctrl-C stops)` on stderr once it listens;\n"
      "SIGINT/SIGTERM stop it cleanly (exit 0). One server per state file. Every endpoint but\n"
      "/api/v1/health needs `Authorization: Bearer TOKEN` (hestia token create). docs/serve.md\n"
      "lists the endpoints and roles, the limits (deadline, bodies, rate, CORS) and the TLS setup.\n"
      "The controller loop runs the house's tasks on the real clock (in the house's time zone,\n"
      "timezone/1), or --sim SCRIPT at --speed N; decisions reach GET /api/v1/events as `decision`\n"
      "events, the robot's pose as `pose` events (at most 5 Hz).\n"
      "Example: hestia serve --listen 127.0.0.1:8450 --state /tmp/state.db\n"
      "Example: hestia serve --sim examples/scripts/thesis_morning.pl --speed 10 --state /tmp/state.db");
  return {[a](std::ostream& out, std::ostream& err) -> int {
            if (a->routes) {
              out << controller::serve::routes_json().dump() << "\n";
              return kOk;
            }
            return controller::serve::run_server(*a, out, err);
          },
          [a] { return a->heavy_routes && !a->routes; }, a};
}

}  // namespace hestia::controller::commands::serve
