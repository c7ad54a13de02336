// The endpoints of `hestia serve` whose work needs the heavy libraries:
// GET /api/v1/plan (hestia::navigation: OMPL, OpenCV) and POST
// /api/v1/observations/cloud (hestia::perception::scene: PCL). Why two
// binaries: heavy.hpp.
//
// The server (server.cpp) is in hestia_app, which both binaries link and
// which must not see PCL, OMPL or OpenCV headers. So it routes these paths
// to a registry of handlers that only hestia-full fills in, once, before it
// serves (register_heavy_endpoints(), heavy.hpp; defined in
// serve/heavy_handlers.cpp, compiled into hestia_app_heavy; main.cpp calls
// it in hestia-full). Where
// nothing was registered (the light binary, in-process tests and the fuzz
// target that link only hestia_app) the routes answer 501 not_available,
// saying what to run instead.
//
// A handler is as the endpoints of endpoints.hpp: it answers with
// send_json, and throws for everything else (UsageError 400, InputError
// with its status, RequestError 503 when busy); the caller has
// authenticated the token and checked the role.
//
// Thread safety: set_heavy_endpoints() before run_server() (it is not
// guarded); heavy_endpoints() from any thread after that. The handlers are
// called from the server's pool threads at once, and bound their own
// concurrency.
#pragma once

#include <httplib.h>

#include <functional>

#include "endpoints.hpp"

namespace hestia::controller::serve {

using HeavyHandler = std::function<void(House&, const httplib::Request&, httplib::Response&, const TokenInfo&)>;

struct HeavyEndpoints {
  // GET /api/v1/plan?from=A&to=B[&robot_radius=M][&unknown_free=true]
  // [&attempts=N][&time_budget=S]: the object `hestia plan A B --json`
  // prints.
  HeavyHandler plan;
  // POST /api/v1/observations/cloud[?door=D][&pose=x,y,z,r,p,y][&optical=true]
  // ..., the body a PCD file: what `hestia perceive hazards` (or `perceive
  // door D`) prints with --json, its results written as POST /hazards and
  // PUT /doors write theirs.
  HeavyHandler cloud;
};

// Installs the handlers (replacing any before).
void set_heavy_endpoints(HeavyEndpoints handlers);
const HeavyEndpoints& heavy_endpoints();

// Runs `handler`, or answers 501 not_available (a RequestError) if it is
// empty: `what` names the endpoint's work in the message.
void serve_heavy(const HeavyHandler& handler, const char* what, House& h, const httplib::Request& req,
                 httplib::Response& res, const TokenInfo& who);

// (hestia-full fills the registry with register_heavy_endpoints(), heavy.hpp.)

}  // namespace hestia::controller::serve
