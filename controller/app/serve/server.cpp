#include "server.hpp"

#include <fcntl.h>
#include <httplib.h>
#include <pthread.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <arpa/inet.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <iostream>
#include <optional>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <string_view>
#include <thread>

#include "endpoints.hpp"
#include "errors.hpp"
#include "heavy_endpoints.hpp"
#include "openapi.hpp"
#include "route_answer.hpp"
#include "split.hpp"
#include "state_json.hpp"
#include "time_text.hpp"
#include "tokens.hpp"
#include "events.hpp"
#include "log_retention.hpp"
#include "retention.hpp"
#include "server_log.hpp"
#include "limits.hpp"

namespace hestia::controller::serve {
namespace {

using kb::Value;

// Headers a request may have (httplib adds 4 of its own: REMOTE_ADDR...),
// and their bytes; the connection watch's budget for them on the wire is
// ConnectionWatch::Options::header_bytes.
constexpr std::size_t kMaxHeaders = 100, kMaxHeaderBytes = 32 * 1024;
// The routes whose bodies may be larger than --max-body: a point cloud
// (PCD, POST /api/v1/observations/cloud) is megabytes. httplib's own limit
// (set_payload_max_length) is the largest of all, for a chunked body whose
// size shows only as it comes; the pre-routing handler refuses a declared
// Content-Length over its route's limit before reading it, and guarded()
// checks a chunked body's size once read.
struct BodyLimit {
  std::string_view prefix;
  std::size_t bytes;
};
constexpr BodyLimit kLargeBodies[] = {{"/api/v1/observations/cloud", 64u << 20}};
constexpr time_t kKeepAliveS = 2;  // keep-alive bounds the stop (<= 2 s)
constexpr const char* kVersion = "0.1.0";  // as `hestia --version`

struct Listen {
  std::string host;
  int port = 0;
};

Listen parse_listen(const std::string& text) {
  const auto colon = text.rfind(':');
  const std::string hint = "give HOST:PORT, e.g. --listen 127.0.0.1:8450 (port 0: any free port)";
  if (colon == std::string::npos || colon == 0) throw UsageError("--listen '" + text + "' is not HOST:PORT", hint);
  Listen l{text.substr(0, colon), -1};
  const std::string port = text.substr(colon + 1);
  if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos ||
      std::stoi(port) > 65535)
    throw UsageError("--listen '" + text + "': port '" + port + "' is not a number from 0 to 65535", hint);
  l.port = std::stoi(port);
  if (l.host.size() > 2 && l.host.front() == '[' && l.host.back() == ']') l.host = l.host.substr(1, l.host.size() - 2);
  return l;
}

bool is_loopback(const std::string& host) {
  if (host == "localhost") return true;
  in_addr a4{};
  if (inet_pton(AF_INET, host.c_str(), &a4) == 1) return (ntohl(a4.s_addr) >> 24) == 127;
  in6_addr a6{};
  if (inet_pton(AF_INET6, host.c_str(), &a6) == 1) return IN6_IS_ADDR_LOOPBACK(&a6);
  return false;
}

// The exclusive lock that makes this the one server of a state file.
class ServeLock {
 public:
  explicit ServeLock(const std::filesystem::path& state) : path_(state.string() + ".serve.lock") {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
    if (fd_ < 0)
      throw kb::Error("cannot open the lock file " + path_.string() + ": " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      std::string holder;
      char buf[32] = {};
      if (::pread(fd_, buf, sizeof buf - 1, 0) > 0) holder = std::string(buf);
      while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
      ::close(fd_);
      throw CommandError("state_served",
                         "another hestia serve" + (holder.empty() ? std::string() : " (pid " + holder + ")") +
                             " already serves the state file " + state.string(),
                         "stop that server first, or serve another state file (--state FILE)",
                         {{"state", state.string()}, {"lock", path_.string()}}, kInputError, 409);
    }
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd_, 0) == 0 && ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
      // the pid is only a courtesy for the message above
    }
  }
  ~ServeLock() { ::close(fd_); }  // the kernel drops the flock; the file may stay
  ServeLock(const ServeLock&) = delete;
  ServeLock& operator=(const ServeLock&) = delete;

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

void send_error(httplib::Response& res, const ErrorReport& r) { send_json(res, r.http_status, r.body); }

// The service's own refusals go through the one error boundary too.
void send_error(httplib::Response& res, const RequestError& e) {
  send_error(res, report_error(std::make_exception_ptr(e), engine_error_context(Surface::Http)));
}

// The routes, for 405 versus 404: a path pattern (httplib's regex syntax)
// and the methods it answers.
struct RouteSpec {
  std::string pattern;
  std::vector<std::string> methods;
};

const std::vector<RouteSpec>& route_specs() {
  static const std::vector<RouteSpec> specs{
      {"/api/v1/events", {"GET"}},
      {"/api/v1/health", {"GET"}},
      {"/api/v1/route", {"GET"}},
      {"/api/v1/doors", {"GET"}},
      {"/api/v1/doors/[^/]+", {"PUT"}},
      {"/api/v1/state", {"GET"}},
      {"/api/v1/waypoints", {"GET"}},
      {"/api/v1/hazards", {"GET", "POST"}},
      {"/api/v1/hazards/[^/]+", {"DELETE"}},
      {"/api/v1/people", {"GET"}},
      {"/api/v1/tasks", {"GET"}},
      {"/api/v1/log", {"GET"}},
      {"/api/v1/query", {"POST"}},
      {"/api/v1/facts/check", {"POST"}},
      {"/api/v1/facts/[^/]+", {"PUT"}},  // after facts/check, whose 405 comes first
      {"/api/v1/tests", {"POST"}},
      {"/api/v1/openapi.json", {"GET"}},
      {"/api/v1/plan", {"GET"}},                 // heavy_endpoints.hpp
      {"/api/v1/observations/cloud", {"POST"}},  // heavy_endpoints.hpp
  };
  return specs;
}

// What the limits of ServeOptions become (limits.hpp), shared by the
// pre-routing handler and guarded().
struct Limits {
  std::size_t max_body;
  RateLimiter rate;
  std::vector<std::string> cors_origins;

  std::size_t body_limit(const std::string& path) const {
    for (const auto& l : kLargeBodies)
      if (path.compare(0, l.prefix.size(), l.prefix) == 0) return std::max(l.bytes, max_body);
    return max_body;
  }
  std::size_t largest_body() const {
    std::size_t n = max_body;
    for (const auto& l : kLargeBodies) n = std::max(n, l.bytes);
    return n;
  }
};

class Service {
 public:
  Service(kb::KnowledgeBase& kb, TokenStore& tokens, std::string house, std::vector<std::filesystem::path> facts)
      : kb_(kb),
        tokens_(tokens),
        house_(std::move(house)),
        started_(std::chrono::steady_clock::now()),
        here_{kb, std::move(facts)} {}

  // The feed of GET /api/v1/events (events.hpp); set before install().
  void stream_events(EventFeed& feed) { events_ = &feed; }
  // The limits; set before install().
  void limit(Limits& l) { limits_ = &l; }
  // The handlers of GET /plan and POST /observations/cloud (none: 501,
  // heavy_endpoints.hpp); set before install().
  void serve_heavy_with(HeavyEndpoints h) { heavy_ = std::move(h); }
  // The controller loop whose robot GET /api/v1/state shows (loop.hpp);
  // none: "robot" is null. Set before install().
  void drive(const ControllerLoop* loop) { loop_ = loop; }

  void install(httplib::Server& s) {
    s.Get("/api/v1/health", [this](const httplib::Request&, httplib::Response& res) { health(res); });
    s.Get("/api/v1/events", guarded(Role::Viewer, [this](const httplib::Request& q, httplib::Response& r,
                                                          const TokenInfo&) { events_->serve(q, r); }));
    s.Get("/api/v1/route", guarded(Role::Viewer, [this](const httplib::Request& q, httplib::Response& r,
                                                         const TokenInfo&) { route(q, r); }));
    s.Get("/api/v1/doors", guarded(Role::Viewer, [this](const httplib::Request&, httplib::Response& r,
                                                         const TokenInfo&) { doors(r); }));
    s.Put(R"(/api/v1/doors/([^/]+))", guarded(Role::Robot, [this](const httplib::Request& q, httplib::Response& r,
                                                                   const TokenInfo& t) { put_door(q, r, t); }));
    s.Get("/api/v1/state", guarded(Role::Viewer, [this](const httplib::Request&, httplib::Response& r,
                                                         const TokenInfo&) { state(r); }));
    install_endpoints(s);
    // A known path with another method: 405 with Allow, registered for
    // every method httplib routes, so it never falls through to a 404.
    for (const auto& spec : route_specs()) {
      std::string allow;
      for (const auto& m : spec.methods) allow += (allow.empty() ? "" : ", ") + m;
      auto refuse = [allow](const httplib::Request& req, httplib::Response& res) {
        res.set_header("Allow", allow);
        send_error(res, RequestError(405, "method_not_allowed", req.method + " is not allowed on " + req.path,
                                     "it answers " + allow));
      };
      auto has = [&](const char* m) { return std::find(spec.methods.begin(), spec.methods.end(), m) != spec.methods.end(); };
      if (!has("GET")) s.Get(spec.pattern, refuse);
      if (!has("PUT")) s.Put(spec.pattern, refuse);
      if (!has("POST")) s.Post(spec.pattern, refuse);
      if (!has("DELETE")) s.Delete(spec.pattern, refuse);
      if (!has("PATCH")) s.Patch(spec.pattern, refuse);
    }
    // Anything that left no body (unrouted paths, httplib's own 400, 413,
    // 414...) gets the JSON error body; never httplib's HTML-less default.
    s.set_error_handler([this](const httplib::Request& req, httplib::Response& res) { fill_error(req, res); });
    s.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr e) {
      send_error(res, report_error(e, engine_error_context(Surface::Http)));
    });
    install_limits(s);
  }

 private:
  // The endpoints of endpoints.hpp, each with the least role it needs.
  void install_endpoints(httplib::Server& s) {
    using namespace endpoints;
    using Q = const httplib::Request&;
    using R = httplib::Response&;
    using T = const TokenInfo&;
    s.Get("/api/v1/openapi.json", [](Q, R r) { send_json(r, 200, json::parse(openapi_text())); });
    s.Get("/api/v1/waypoints", guarded(Role::Viewer, [this](Q q, R r, T) { waypoints(here_, q, r); }));
    s.Get("/api/v1/hazards", guarded(Role::Viewer, [this](Q q, R r, T) { hazards(here_, q, r); }));
    s.Post("/api/v1/hazards", guarded(Role::Robot, [this](Q q, R r, T t) { post_hazard(here_, q, r, t); }));
    s.Delete(R"(/api/v1/hazards/([^/]+))",
             guarded(Role::Caretaker, [this](Q q, R r, T t) { delete_hazard(here_, q, r, t); }));
    // A viewer (and the robot) sees who is enrolled, not their face samples.
    s.Get("/api/v1/people",
          guarded(Role::Viewer, [this](Q, R r, T t) { people(here_, r, rank(t.role) >= rank(Role::Caretaker)); }));
    s.Get("/api/v1/tasks", guarded(Role::Viewer, [this](Q q, R r, T) { tasks(here_, q, r); }));
    s.Get("/api/v1/log", guarded(Role::Viewer, [this](Q q, R r, T) { log(here_, q, r); }));
    s.Post("/api/v1/query", guarded(Role::Viewer, [this](Q q, R r, T) { query(here_, q, r); }));
    s.Post("/api/v1/facts/check", guarded(Role::Viewer, [this](Q q, R r, T) { check_facts(here_, q, r); }));
    // (.+): a name with a slash (../x.pl, an absolute path) reaches the
    // handler, whose 400 names it, instead of falling to a 404.
    s.Put(R"(/api/v1/facts/(.+))",
          guarded(Role::Caretaker, [this](Q q, R r, T t) { put_facts(here_, q, r, t); }));
    s.Post("/api/v1/tests", guarded(Role::Viewer, [this](Q, R r, T) { tests(here_, r); }));
    // hestia-full's handlers, or 501 where there are none (heavy_endpoints.hpp).
    s.Get("/api/v1/plan", guarded(Role::Viewer, [this](Q q, R r, T t) {
            serve_heavy(heavy_.plan, "a metric plan", here_, q, r, t);
          }));
    s.Post("/api/v1/observations/cloud", guarded(Role::Robot, [this](Q q, R r, T t) {
             serve_heavy(heavy_.cloud, "perception of a point cloud", here_, q, r, t);
           }));
  }

  // Before routing (the headers are in, the body is not): CORS, and the
  // body's limit. After routing (before the answer is written): the
  // connection's watch learns the request was answered.
  void install_limits(httplib::Server& s) {
    s.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      begin_request();  // the access line's timer (server_log.hpp)
      const std::string origin = req.get_header_value("Origin");
      const bool cors = !origin.empty() && std::find(limits_->cors_origins.begin(), limits_->cors_origins.end(),
                                                     origin) != limits_->cors_origins.end();
      if (cors) {
        res.set_header("Access-Control-Allow-Origin", origin);
        res.set_header("Vary", "Origin");
      }
      // httplib 0.11.4 has no bound on the number of headers (only 8192
      // bytes a line); the watch bounds their bytes while they come.
      std::size_t header_bytes = 0;
      for (const auto& [k, v] : req.headers) header_bytes += k.size() + v.size() + 4;
      if (req.headers.size() > kMaxHeaders || header_bytes > kMaxHeaderBytes) {
        ConnectionWatch::request_read();
        ConnectionWatch::close_after_answer();
        res.set_header("Connection", "close");
        send_error(res, RequestError(431, "headers_too_large",
                                     std::to_string(req.headers.size()) + " headers of " +
                                         std::to_string(header_bytes) + " bytes are more than " +
                                         std::to_string(kMaxHeaders) + " headers or " +
                                         std::to_string(kMaxHeaderBytes) + " bytes",
                                     "send fewer and smaller headers"));
        return httplib::Server::HandlerResponse::Handled;
      }
      const bool chunked = req.get_header_value("Transfer-Encoding").find("chunked") != std::string::npos;
      if (!chunked && !req.has_header("Content-Length")) ConnectionWatch::request_read();  // no body to come
      if (cors && req.method == "OPTIONS" && req.has_header("Access-Control-Request-Method")) {
        // A preflight: what a browser script from that origin may send.
        res.status = 204;
        res.set_header("Access-Control-Allow-Methods", "GET, PUT, POST, DELETE");
        res.set_header("Access-Control-Allow-Headers", "Authorization, Content-Type, Last-Event-ID");
        res.set_header("Access-Control-Max-Age", "600");
        return httplib::Server::HandlerResponse::Handled;
      }
      if (chunked || !req.has_header("Content-Length")) {
        if (chunked) ConnectionWatch::headers_read(2 * limits_->body_limit(req.path) + 64 * 1024);  // framing too
        return httplib::Server::HandlerResponse::Unhandled;
      }
      const std::string text = req.get_header_value("Content-Length");
      std::uint64_t length = 0;
      const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), length);
      const std::size_t limit = limits_->body_limit(req.path);
      std::optional<RequestError> refusal;
      if (ec != std::errc() || end != text.data() + text.size())
        refusal = RequestError(400, "bad_request", "Content-Length '" + text + "' is not a number of bytes");
      else if (length > limit)
        refusal = RequestError(413, "payload_too_large",
                               "the request body (Content-Length " + text + ") is over the limit of " +
                                   std::to_string(limit) + " bytes for " + req.path,
                               "send a smaller body; `hestia serve --max-body BYTES` sets the limit");
      if (!refusal) {
        ConnectionWatch::headers_read(length);
        return httplib::Server::HandlerResponse::Unhandled;
      }
      // Refused before its body was read: this connection reads no more
      // (the body would be taken for the next request).
      ConnectionWatch::request_read();
      ConnectionWatch::close_after_answer();
      res.set_header("Connection", "close");
      send_error(res, *refusal);
      return httplib::Server::HandlerResponse::Handled;
    });
    s.set_post_routing_handler([](const httplib::Request&, httplib::Response& res) {
      // An event stream (a content provider) is open-ended: no deadline.
      ConnectionWatch::answered(static_cast<bool>(res.content_provider_));
    });
  }

  using Guarded = std::function<void(const httplib::Request&, httplib::Response&, const TokenInfo&)>;

  static int rank(Role r) { return r == Role::Viewer ? 0 : r == Role::Robot ? 1 : 2; }

  // Authentication (401), then the role (403), then the handler; every
  // exception the handler throws becomes report_error's JSON.
  httplib::Server::Handler guarded(Role least, Guarded h) {
    return [this, least, h](const httplib::Request& req, httplib::Response& res) {
      try {
        ConnectionWatch::request_read();  // the body too is in: a long answer is not cut
        if (req.body.size() > limits_->body_limit(req.path))  // a chunked body (a declared one is refused before)
          throw RequestError(413, "payload_too_large",
                             "the request body (" + std::to_string(req.body.size()) + " bytes) is over the limit of " +
                                 std::to_string(limits_->body_limit(req.path)) + " bytes for " + req.path,
                             "send a smaller body; `hestia serve --max-body BYTES` sets the limit");
        const std::string auth = req.get_header_value("Authorization");
        const std::string prefix = "Bearer ";
        if (auth.compare(0, prefix.size(), prefix) != 0) {
          res.set_header("WWW-Authenticate", "Bearer");
          throw RequestError(401, "unauthorized", "this endpoint needs an Authorization: Bearer TOKEN header",
                             "make a token with `hestia token create NAME --role viewer`");
        }
        const std::optional<TokenInfo> who = tokens_.check(auth.substr(prefix.size()));
        if (!who) {
          res.set_header("WWW-Authenticate", "Bearer error=\"invalid_token\"");
          throw RequestError(401, "unauthorized", "the bearer token is unknown or revoked",
                             "`hestia token list` names the tokens that exist");
        }
        note_token(who->name);  // for the access log line (server_log.hpp)
        if (const auto wait = limits_->rate.take(who->name)) {
          res.set_header("Retry-After", std::to_string(static_cast<long>(std::ceil(*wait))));
          throw RequestError(429, "rate_limited",
                             "token '" + who->name + "' sent more than its " + rate_text(limits_->rate.per_second()) +
                                 " requests a second",
                             "wait the Retry-After seconds; `hestia serve --rate-limit N/s --rate-burst N` sets the "
                             "limit");
        }
        if (rank(who->role) < rank(least))
          throw RequestError(403, "forbidden",
                             std::string("token '") + who->name + "' has role " + role_name(who->role) + "; " +
                                 req.method + " " + req.path + " needs role " + role_name(least) + " or higher");
        h(req, res, *who);
      } catch (...) {
        send_error(res, report_error(std::current_exception(), engine_error_context(Surface::Http)));
      }
    };
  }

  static std::string rate_text(double r) {
    std::ostringstream o;
    o << r;
    return o.str();
  }

  void fill_error(const httplib::Request& req, httplib::Response& res) const {
    if (!res.body.empty()) return;
    // httplib's own refusal of what it could not read (a bad request line
    // or header, a body over the limit) may leave bytes unread: close.
    if (res.status == 400 || res.status == 413 || res.status == 414) {
      ConnectionWatch::close_after_answer();
      res.set_header("Connection", "close");
    }
    if (res.status == 404)
      return send_error(res, RequestError(404, "not_found", "no endpoint " + req.path,
                                          "GET /api/v1/openapi.json (or docs/serve.md) lists the endpoints"));
    if (res.status == 413)
      return send_error(res, RequestError(413, "payload_too_large",
                                          "the request body is over the limit of " +
                                              std::to_string(limits_->body_limit(req.path)) + " bytes for " + req.path,
                                          "send a smaller body; `hestia serve --max-body BYTES` sets the limit"));
    if (res.status == 414)
      return send_error(res, RequestError(414, "uri_too_long", "the request line is over 8192 bytes",
                                          "send long parameters in a body (POST /api/v1/query)"));
    send_error(res, RequestError(res.status, res.status >= 500 ? "internal" : "bad_request",
                                 "the request was refused with HTTP status " + std::to_string(res.status),
                                 "see docs/serve.md for the requests each endpoint takes"));
  }

  void health(httplib::Response& res) {
    const auto up = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    send_json(res, 200, {{"status", "ok"}, {"version", kVersion}, {"facts", house_}, {"uptime_s", up}});
  }

  void route(const httplib::Request& req, httplib::Response& res) {
    const std::string from = req.get_param_value("from"), to = req.get_param_value("to");
    if (from.empty() || to.empty())
      throw UsageError("GET /api/v1/route needs the parameters from and to",
                       "e.g. /api/v1/route?from=kitchen&to=bedroom");
    const std::string unknown = req.has_param("unknown_doors") ? req.get_param_value("unknown_doors") : "allow";
    if (unknown != "allow" && unknown != "forbid")
      throw UsageError("unknown_doors must be allow or forbid, not '" + unknown + "'");
    const auto closed = split(req.get_param_value("closed"), ',', /*skip_empty=*/true);
    const auto avoid = split(req.get_param_value("avoid"), ',', /*skip_empty=*/true);
    const RouteAnswer r = find_route(kb_.engine(), from, to, route_options(closed, unknown, avoid));
    // No route: the CLI's one no-route object (route_answer.hpp), 422.
    send_json(res, r.found ? 200 : 422, r.to_json());
  }

  // `hestia state --json`, and the robot as the controller loop has it.
  void state(httplib::Response& res) {
    json s = state_json(kb_);
    s["robot"] = loop_ ? loop_->state() : json(nullptr);
    send_json(res, 200, s);
  }

  void doors(httplib::Response& res) {
    json list = json::array();
    for (const auto& d : kb::api::door_states(kb_.engine())) list.push_back(door_json(d));
    send_json(res, 200, {{"doors", list}});
  }

  void put_door(const httplib::Request& req, httplib::Response& res, const TokenInfo& who) {
    const std::string door = req.matches[1];
    const std::string example = R"({"state": "open"|"closed"|"unknown", "source": "..."})";
    const json body =
        object_body(req, {{"state", FieldType::String, true}, {"source", FieldType::String}}, example);
    const std::string state = body["state"].get<std::string>();
    if (state != "open" && state != "closed" && state != "unknown")
      throw UsageError("\"state\" must be \"open\", \"closed\" or \"unknown\", not \"" + state + "\"",
                       "send e.g. " + example, "invalid_body", {{"field", "state"}});
    // The log names the token; a client's own source word is kept after it.
    const std::string source = token_source(who, body);
    const std::string previous = kb::api::door_state(kb_.engine(), door).state;  // throws for an unknown door
    const double now = kb::KnowledgeBase::now();
    const std::int64_t seq = kb_.set_door_state(door, state, source, now);  // committed, then believed
    send_json(res, 200,
              {{"door", door}, {"state", state}, {"previous", previous}, {"source", source},
               {"time", iso_time(now)}, {"seq", seq}});
  }

  kb::KnowledgeBase& kb_;
  EventFeed* events_ = nullptr;
  Limits* limits_ = nullptr;
  const ControllerLoop* loop_ = nullptr;
  HeavyEndpoints heavy_;
  TokenStore& tokens_;
  std::string house_;
  std::chrono::steady_clock::time_point started_;
  House here_;
};

// A connection's deadline needs the socket, which cpp-httplib shows only to
// Server::process_and_close_socket(sock): a private virtual in 0.11.4
// (Debian 12), overridden below to put each connection under the watch.
// A private base member cannot be called by name from the override, so it
// is called by its symbol, which Debian's libcpp-httplib exports (the
// Itanium C++ ABI: `this` is the first argument). The static_assert stops
// the build on another version, whose class may differ.
static_assert(std::string_view(CPPHTTPLIB_VERSION) == "0.11.4",
              "server.cpp calls httplib's process_and_close_socket by its symbol: check it for this version");
}  // namespace
// (External declarations: the definitions are httplib's.)
bool plain_process(httplib::Server*, socket_t) __asm__("_ZN7httplib6Server24process_and_close_socketEi");
bool tls_process(httplib::SSLServer*, socket_t) __asm__("_ZN7httplib9SSLServer24process_and_close_socketEi");
namespace {

// httplib's Server or SSLServer, each connection watched (limits.hpp) for
// as long as a pool thread serves it.
template <class Base, bool (*Process)(Base*, socket_t)>
class WatchedServer final : public Base {
 public:
  template <class... A>
  explicit WatchedServer(ConnectionWatch& watch, A&&... a) : Base(std::forward<A>(a)...), watch_(watch) {}

 private:
  bool process_and_close_socket(socket_t sock) override {
    const ConnectionWatch::Watched scope(watch_, sock);
    return Process(this, sock);
  }
  ConnectionWatch& watch_;
};

// A file --tls-cert/--tls-key names that cannot be read, named.
void check_readable(const std::string& option, const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec) || ::access(path.c_str(), R_OK) != 0)
    throw UsageError(option + " " + path + " is not a readable file",
                     "give a PEM file; docs/serve.md shows how to make a certificate with openssl req",
                     "tls_file");
}

}  // namespace

json routes_json() {
  json list = json::array();
  for (const auto& spec : route_specs()) list.push_back({{"path", spec.pattern}, {"methods", spec.methods}});
  return list;
}

int run_server(const ServeOptions& o, std::ostream& out, std::ostream& err) {
  const Listen l = parse_listen(o.listen);
  const bool tls = !o.tls_cert.empty() || !o.tls_key.empty();
  if (tls && (o.tls_cert.empty() || o.tls_key.empty()))
    throw UsageError(std::string("--tls-cert and --tls-key go together; ") +
                         (o.tls_cert.empty() ? "--tls-cert" : "--tls-key") + " is missing",
                     "give the certificate (PEM) and its private key (PEM)", "tls_file");
  if (tls) {
    check_readable("--tls-cert", o.tls_cert);
    check_readable("--tls-key", o.tls_key);
  }
  if (!is_loopback(l.host) && !o.insecure && !tls)
    throw UsageError("--listen " + o.listen + " is not a loopback address, and no TLS is configured",
                     "bearer tokens would travel in clear: give --tls-cert FILE --tls-key FILE, listen on "
                     "127.0.0.1, or pass --insecure on a network you trust",
                     "insecure_listen");
  const double rate = parse_rate(o.rate_limit);
  Limits limits{static_cast<std::size_t>(o.max_body), RateLimiter(rate, o.rate_burst > 0 ? o.rate_burst : rate),
                o.cors_origins};
  // SIGINT/SIGTERM are taken by one thread with sigwait, blocked in every
  // other (the pool threads and the engine's, made below, inherit this
  // mask), so a signal never lands inside a request or in Prolog. Blocked
  // before the engine starts: a signal at start-up waits for sigwait.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  ServerLog slog(err, parse_log_format(o.log_format));
  const kb::Retention retention_policy =
      retention_from(o.log_max_age, "--log-max-age", o.log_max_size, "--log-max-size", kb::KnowledgeBase::now());
  Command c(o.kb, out, err);
  kb::KnowledgeBase& kb = c.kb(/*writes=*/true);
  const std::filesystem::path state = kb.store()->path();
  const ServeLock lock(state);
  TokenStore tokens(TokenStore::beside(state));
  std::vector<std::filesystem::path> facts(o.kb.facts.begin(), o.kb.facts.end());
  Service service(kb, tokens, kb::KnowledgeBase::house_of(facts), facts);

  // The live event feed; its watcher thread starts below, after the mask.
  EventOptions eo;
  eo.max_streams = static_cast<std::size_t>(o.max_streams);
  eo.heartbeat = std::chrono::seconds(o.heartbeat_s);
  EventFeed events(kb, eo, slog.stream());  // declared before the server, so it outlives the streams
  service.stream_events(events);
  service.limit(limits);
  // The controller loop (a bad --sim script stops here, before listening).
  std::optional<ControllerLoop> loop;
  if (o.controller) loop.emplace(kb, events, o.loop, slog);
  service.drive(loop ? &*loop : nullptr);
  if (o.heavy_routes) service.serve_heavy_with(heavy_endpoints());

  ConnectionWatch::Options wo;
  wo.deadline = std::chrono::milliseconds(static_cast<long>(std::lround(o.request_deadline_s * 1000)));
  wo.keep_alive = std::chrono::seconds(kKeepAliveS);
  ConnectionWatch watch(wo);  // declared before the server: it outlives every connection
  std::unique_ptr<httplib::Server> owned;
  if (tls) {
    auto s = std::make_unique<WatchedServer<httplib::SSLServer, tls_process>>(watch, o.tls_cert.c_str(),
                                                                               o.tls_key.c_str());
    if (!s->is_valid())
      throw UsageError("cannot use --tls-cert " + o.tls_cert + " with --tls-key " + o.tls_key +
                           ": OpenSSL refused them (not PEM, or the key is not the certificate's)",
                       "check them with `openssl x509 -in CERT -noout -text` and `openssl pkey -in KEY -noout`",
                       "tls_file");
    owned = std::move(s);
  } else {
    owned = std::make_unique<WatchedServer<httplib::Server, plain_process>>(watch);
  }
  httplib::Server& server = *owned;
  // One pool thread per open event stream, on top of the request workers:
  // streams never take a request's thread (events.hpp).
  const auto threads = static_cast<std::size_t>(o.workers) + eo.max_streams;
  server.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  server.set_payload_max_length(limits.largest_body());
  const auto io_timeout = std::chrono::duration_cast<std::chrono::microseconds>(
      std::chrono::duration<double>(std::clamp(o.read_timeout_s, 0.001, 3600.0)));
  server.set_read_timeout(io_timeout);
  server.set_write_timeout(io_timeout);
  server.set_keep_alive_timeout(kKeepAliveS);
  server.set_keep_alive_max_count(100);
  // Small writes (a response's head and body, an event) go out at once:
  // with Nagle's algorithm against the client's delayed ACK each would
  // wait ~40 ms (bench/serve_events_bench.cpp).
  server.set_tcp_nodelay(true);
  service.install(server);
  // One access line per request (server_log.hpp): timed from routing
  // (begin_request() in install_limits' pre-routing handler).
  server.set_logger([&slog](const httplib::Request& req, const httplib::Response& res) {
    const auto [ms, token] = take_request();
    slog.access({req.method, req.path, req.remote_addr, res.status, ms, token});
  });

  int port = l.port;
  if (port == 0) {
    port = server.bind_to_any_port(l.host);
    if (port < 0) port = 0;
  } else if (!server.bind_to_port(l.host, port)) {
    port = 0;
  }
  if (port == 0)
    throw CommandError("cannot_listen", "cannot listen on " + o.listen + ": " + std::strerror(errno),
                       "is another program using the port? choose another with --listen HOST:PORT",
                       {{"listen", o.listen}}, kInputError, 500);
  if (!is_loopback(l.host) && !tls)
    slog.warn("--insecure: serving without TLS on " + l.host + "; bearer tokens travel in clear");
  const std::string shown = l.host.find(':') != std::string::npos ? "[" + l.host + "]" : l.host;
  const std::string url = std::string(tls ? "https" : "http") + "://" + shown + ":" + std::to_string(port);
  slog.info("start", "serving " + kb::KnowledgeBase::house_of(facts) + " on " + url + " (Ctrl-C stops)",
            {{"url", url}, {"pid", ::getpid()}});
  // The event log's retention: now, then every --log-prune-every (log_retention.hpp).
  LogRetention retention(kb, retention_policy, std::chrono::seconds(o.log_prune_every_s), slog);
  retention.start();

  // The feed and the loop start before the signal thread exists, so its
  // stop() of them is ordered after their start() by its own creation.
  // (Started after it, the only order was httplib's is_running(), an
  // atomic inside libcpp-httplib: ThreadSanitizer reported a SIGTERM at
  // start-up as loop->stop() racing loop->start() on the loop's thread.)
  events.start();
  if (loop) loop->start();
  std::atomic<bool> stopping{false}, listened{false};
  std::thread watcher([&] {
    int sig = 0;
    sigwait(&stop_signals, &sig);
    stopping = true;
    // httplib's stop() does nothing before listen_after_bind() has begun:
    // a signal right after the start line must wait for it.
    while (!server.is_running() && !listened) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    server.stop();  // stops accepting; the pool finishes the requests in flight
    if (loop) loop->stop();  // the run ends at once; its last decisions are logged
    events.close();  // and the event streams end now
  });
  const bool ok = server.listen_after_bind();
  listened = true;
  if (!stopping) pthread_kill(watcher.native_handle(), SIGTERM);  // listen ended by itself: wake the watcher
  watcher.join();
  retention.stop();
  if (!ok && !stopping) {
    slog.warn("the server stopped unexpectedly on " + o.listen);
    return kInputError;
  }
  slog.info("stop", "stopped");
  return kOk;  // the store and the lock close as their owners leave scope
}

}  // namespace hestia::controller::serve
