// The registry of the heavy endpoints: see heavy_endpoints.hpp.
#include "heavy_endpoints.hpp"

#include <string>
#include <utility>

#include "errors.hpp"

namespace hestia::controller::serve {

namespace {
HeavyEndpoints& registry() {
  static HeavyEndpoints handlers;
  return handlers;
}
}  // namespace

void set_heavy_endpoints(HeavyEndpoints handlers) { registry() = std::move(handlers); }

const HeavyEndpoints& heavy_endpoints() { return registry(); }

void serve_heavy(const HeavyHandler& handler, const char* what, House& h, const httplib::Request& req,
                 httplib::Response& res, const TokenInfo& who) {
  if (!handler)
    throw RequestError(501, "not_available",
                       req.method + " " + req.path + " (" + what +
                           ") needs hestia-full, and this server runs without it (--heavy-routes off)",
                       "restart it with --heavy-routes on (the default; hestia-full must be installed beside "
                       "hestia), or ask the CLI: hestia plan / hestia perceive");
  handler(h, req, res, who);
}

}  // namespace hestia::controller::serve
