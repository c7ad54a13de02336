// hestia serve: the knowledge base as an HTTP/JSON service (serve/server.hpp).
#include <CLI/CLI.hpp>
#include <iostream>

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
  add_kb_options(&cmd, a->kb);
  cmd.footer(
      "Prints `hestia: serving HOUSE on http://HOST:PORT (Ctrl-C stops)` on stderr once it listens;\n"
      "SIGINT/SIGTERM stop it cleanly (exit 0). One server per state file. Every endpoint but\n"
      "/api/v1/health needs `Authorization: Bearer TOKEN` (hestia token create). docs/serve.md\n"
      "lists the endpoints and roles.\n"
      "Example: hestia serve --listen 127.0.0.1:8450 --state /tmp/state.db");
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
