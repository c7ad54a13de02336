// End-to-end tests of `hestia serve`: the real binary on a free port (port
// 0, read back from its start line), a temp state file, real HTTP through
// httplib::Client, and the real CLI beside it on the same state file.
#include <gtest/gtest.h>
#include <httplib.h>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "hestia/kb/state_store.hpp"
#include "serve_process.hpp"
#include "temp_dir_fixture.hpp"

namespace {

using CliRun = hestia::testing::Run;
using hestia::testing::Server;
using hestia::testing::run_program;
using hestia::testing::slurp;
using nlohmann::json;
namespace fs = std::filesystem;

class ServeTest : public hestia::testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    state_ = (dir_ / "state.db").string();
    fs::create_directories(dir_ / "cli");
  }
  // A CLI run on the same state file (its own output files).
  CliRun cli(std::vector<std::string> args) {
    CliRun r = run_program(HESTIA_BIN, std::move(args), dir_ / "cli");
    if (!r.started) ADD_FAILURE() << "cannot start " << HESTIA_BIN;
    return r;
  }
  // Serves (and makes tokens for) a copy of the thesis house in the temp
  // folder, which PUT /api/v1/facts/{file} may change, instead of the
  // source tree's.
  void use_house_copy() {
    fs::create_directories(dir_ / "house");
    for (const char* f : {"thesis_house.pl", "thesis_house.plt"})
      fs::copy_file(fs::path(HESTIA_FACTS_DIR) / f, dir_ / "house" / f);
    facts_ = {"--facts", (dir_ / "house").string()};
  }
  std::string token(const std::string& name, const std::string& role) {
    std::vector<std::string> args{"token", "create", name, "--role", role, "--state", state_};
    args.insert(args.end(), facts_.begin(), facts_.end());
    const CliRun r = cli(args);
    EXPECT_EQ(r.code, 0) << r.err;
    std::string t = r.out;
    while (!t.empty() && t.back() == '\n') t.pop_back();
    return t;
  }
  // Starts the server; its port, or a test failure.
  void start(const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args{"--state", state_};
    args.insert(args.end(), facts_.begin(), facts_.end());
    args.insert(args.end(), extra.begin(), extra.end());
    server_ = std::make_unique<Server>(dir_, args);
    port_ = server_->wait_port();
    ASSERT_GT(port_, 0) << server_->err();
  }
  httplib::Client client(const std::string& token = {}) {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(10, 0);
    if (!token.empty()) c.set_bearer_token_auth(token);
    return c;
  }
  static json body(const httplib::Result& r) { return r ? json::parse(r->body) : json(); }
  // GET `path` with `token`, expecting `status`; the JSON body.
  json get(const std::string& token, const std::string& path, int status) {
    const auto r = client(token).Get(path);
    EXPECT_TRUE(r) << "no answer to GET " << path;
    if (!r) return json();
    EXPECT_EQ(r->status, status) << r->body;
    return body(r);
  }

  // Sends `method` `path` with `body` as `token`, expecting `status`; the JSON body.
  json call(const std::string& method, const std::string& token, const std::string& path, const std::string& body,
            int status, const std::string& type = "application/json") {
    httplib::Client c = client(token);
    const auto r = method == "POST"   ? c.Post(path, body, type)
                   : method == "PUT"  ? c.Put(path, body, type)
                   : method == "DELETE" ? c.Delete(path)
                                        : c.Get(path);
    EXPECT_TRUE(r) << "no answer to " << method << " " << path;
    if (!r) return json();
    EXPECT_EQ(r->status, status) << method << " " << path << ": " << r->body;
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
    return json::parse(r->body, nullptr, false);
  }
  // What the CLI prints with --json, on the same state file (and house).
  json cli_json(std::vector<std::string> args, int code = 0) {
    args.insert(args.end(), {"--json", "--state", state_});
    args.insert(args.end(), facts_.begin(), facts_.end());
    const CliRun r = cli(args);
    EXPECT_EQ(r.code, code) << r.err;
    return json::parse(r.out, nullptr, false);
  }

  std::string state_;
  std::vector<std::string> facts_;  // --facts DIR, or none: the default house
  std::unique_ptr<Server> server_;
  int port_ = 0;
};

TEST_F(ServeTest, HealthNeedsNoTokenAndNamesTheHouse) {
  start();
  const auto r = client().Get("/api/v1/health");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
  const json j = body(r);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["version"], "0.1.0");
  EXPECT_NE(j["facts"].get<std::string>().find("thesis_house"), std::string::npos);
  EXPECT_GE(j["uptime_s"].get<double>(), 0.0);
}

TEST_F(ServeTest, NoTokenOrAWrongOneIs401) {
  token("tablet", "viewer");
  start();
  auto r = client().Get("/api/v1/doors");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 401);
  EXPECT_EQ(body(r)["error"], "unauthorized");
  r = client(std::string(64, 'a')).Get("/api/v1/doors");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 401);
  EXPECT_EQ(body(r)["error"], "unauthorized");
}

TEST_F(ServeTest, RouteIsWhatTheCliPrints) {
  const std::string viewer = token("tablet", "viewer");
  start();
  const auto r = client(viewer).Get("/api/v1/route?from=kitchen&to=bedroom&closed=door_two");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  const CliRun c = cli({"route", "kitchen", "bedroom", "--closed", "door_two", "--json", "--state", state_});
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_EQ(body(r), json::parse(c.out));
}

// The endpoint x role table of docs/serve.md, walked whole.
TEST_F(ServeTest, EveryEndpointAnswersEachRoleAsTheTableSays) {
  use_house_copy();
  const std::vector<std::string> roles{"", "viewer", "robot", "caretaker"};
  std::vector<std::string> tokens{""};
  for (std::size_t i = 1; i < roles.size(); ++i) tokens.push_back(token("t_" + roles[i], roles[i]));
  start({"--heavy-routes", "on"});  // the plan and cloud rows are hestia-full's handlers
  struct Row {
    std::string method, path;
    std::vector<int> status;  // none, viewer, robot, caretaker
    std::string body = R"({"state":"unknown"})";
  };
  // A hazard each role may try to delete (the robot's own post first).
  const std::string hazard = R"({"id":"box_1","kind":"obstacle","room":"corridor","shape":"circle","center":[3,0],"radius":0.2})";
  const std::vector<Row> table{
      {"GET", "/api/v1/health", {200, 200, 200, 200}},
      {"GET", "/api/v1/openapi.json", {200, 200, 200, 200}},
      {"GET", "/api/v1/route?from=kitchen&to=bedroom", {401, 200, 200, 200}},
      {"GET", "/api/v1/waypoints?from=kitchen&to=bedroom", {401, 200, 200, 200}},
      {"GET", "/api/v1/doors", {401, 200, 200, 200}},
      {"PUT", "/api/v1/doors/door_four", {401, 403, 200, 200}},
      {"GET", "/api/v1/state", {401, 200, 200, 200}},
      {"GET", "/api/v1/hazards", {401, 200, 200, 200}},
      {"POST", "/api/v1/hazards", {401, 403, 201, 201}, hazard},
      {"DELETE", "/api/v1/hazards/box_1", {401, 403, 403, 200}},
      {"GET", "/api/v1/people", {401, 200, 200, 200}},
      {"GET", "/api/v1/tasks", {401, 200, 200, 200}},
      {"GET", "/api/v1/log", {401, 200, 200, 200}},
      {"POST", "/api/v1/query", {401, 200, 200, 200}, R"j({"goal":"door(D)"})j"},
      {"POST", "/api/v1/facts/check", {401, 200, 200, 200}, "room(attic)."},
      // A bad edit (422, nothing written) is what the caretaker gets past
      // the role check.
      {"PUT", "/api/v1/facts/thesis_house.pl", {401, 403, 403, 422}, "room(x"},
      {"POST", "/api/v1/tests", {401, 200, 200, 200}, ""},
      // The thesis house has no occupancy map: 409 no_map past the role
      // check (plans: serve_heavy_e2e_test.cpp); a body that is no PCD: 400.
      {"GET", "/api/v1/plan?from=kitchen&to=bedroom", {401, 409, 409, 409}},
      {"POST", "/api/v1/observations/cloud?pose=0,0,1,0,0,0", {401, 403, 400, 400}, "not a PCD"},
  };
  for (const auto& row : table)
    for (std::size_t i = 0; i < roles.size(); ++i) {
      httplib::Client c = client(tokens[i]);
      const auto r = row.method == "GET"      ? c.Get(row.path)
                     : row.method == "DELETE" ? c.Delete(row.path)
                     : row.method == "POST"   ? c.Post(row.path, row.body, "application/json")
                                              : c.Put(row.path, row.body, "application/json");
      ASSERT_TRUE(r) << row.method << " " << row.path;
      EXPECT_EQ(r->status, row.status[i]) << row.method << " " << row.path << " as '" << roles[i] << "': " << r->body;
      EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
    }
}

TEST_F(ServeTest, UnknownNodeIs400WithSuggestions) {
  const std::string viewer = token("tablet", "viewer");
  start();
  const json j = get(viewer, "/api/v1/route?from=kitchn&to=bedroom", 400);
  EXPECT_EQ(j["error"], "unknown_node");
  EXPECT_NE(j["message"].get<std::string>().find("kitchn"), std::string::npos);
  EXPECT_EQ(j["suggestions"], json::array({"kitchen"}));
}

TEST_F(ServeTest, NoRouteIs422NamingTheBlockingDoor) {
  const std::string viewer = token("tablet", "viewer");
  start();
  const json j = get(viewer, "/api/v1/route?from=kitchen&to=bedroom&closed=door_one", 422);
  EXPECT_EQ(j["error"], "no_route");
  EXPECT_EQ(j["from"], "kitchen");
  EXPECT_EQ(j["to"], "bedroom");
  EXPECT_EQ(j["blocked_by"], json::array({"door_one"}));
}

TEST_F(ServeTest, ViewerMayNotChangeADoorRobotMayAndItIsDurable) {
  const std::string viewer = token("tablet", "viewer"), robot = token("base", "robot");
  start();
  const std::string put = R"({"state": "closed", "source": "camera"})";
  auto r = client(viewer).Put("/api/v1/doors/door_one", put, "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  EXPECT_EQ(body(r)["error"], "forbidden");

  r = client(robot).Put("/api/v1/doors/door_one", put, "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(body(r)["state"], "closed");
  EXPECT_EQ(body(r)["previous"], "open");
  EXPECT_EQ(body(r)["source"], "token:base/camera");

  r = client(viewer).Get("/api/v1/doors");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  bool seen = false;
  const json doors = body(r);
  for (const auto& d : doors["doors"])
    if (d["door"] == "door_one") seen = d["state"] == "closed" && d["source"] == "token:base/camera";
  EXPECT_TRUE(seen) << r->body;

  // Another process reads the state file while the server runs.
  const CliRun s = cli({"state", "--json", "--state", state_});
  ASSERT_EQ(s.code, 0) << s.err;
  seen = false;
  const json state = json::parse(s.out);
  for (const auto& d : state["doors"])
    if (d["door"] == "door_one") seen = d["state"] == "closed" && d["source"] == "token:base/camera";
  EXPECT_TRUE(seen) << s.out;

  r = client(viewer).Get("/api/v1/state");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  // `hestia state --json`, and the controller loop's robot (off here).
  json served = body(r);
  EXPECT_TRUE(served.contains("robot") && served["robot"].is_null()) << r->body;
  served.erase("robot");
  EXPECT_EQ(served, json::parse(s.out));
}

TEST_F(ServeTest, BadBodiesAre400AndOversizedOnes413) {
  const std::string robot = token("base", "robot");
  start();
  auto r = client(robot).Put("/api/v1/doors/door_one", "{\"state\":", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  EXPECT_EQ(body(r)["error"], "invalid_json");
  // A number too big for a double is nlohmann's out_of_range, not a
  // parse_error: it was a 500 "internal" once.
  r = client(robot).Put("/api/v1/doors/door_one", R"({"state": 1e400})", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  EXPECT_EQ(body(r)["error"], "invalid_json");
  r = client(robot).Put("/api/v1/doors/door_one", R"({"state": "ajar"})", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  EXPECT_EQ(body(r)["error"], "invalid_body");
  r = client(robot).Put("/api/v1/doors/door_one", std::string(65 * 1024, ' '), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);
  EXPECT_EQ(body(r)["error"], "payload_too_large");
  r = client(robot).Put("/api/v1/doors/no_such_door", R"({"state": "open"})", "application/json");
  ASSERT_TRUE(r);
  EXPECT_GE(r->status, 400);
  EXPECT_LT(r->status, 500);
  EXPECT_EQ(body(r)["error"], "unknown_door") << r->body;
  // Nothing of that reached the state file.
  const CliRun s = cli({"log", "--json", "--state", state_});
  EXPECT_EQ(s.out.find("door_one"), std::string::npos) << s.out;
}

TEST_F(ServeTest, UnknownPathIs404AndWrongMethod405AsJson) {
  start();
  auto r = client().Get("/api/v1/nothing");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  EXPECT_EQ(body(r)["error"], "not_found");
  r = client().Delete("/api/v1/health");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 405);
  EXPECT_EQ(body(r)["error"], "method_not_allowed");
  EXPECT_EQ(r->get_header_value("Allow"), "GET");
}

TEST_F(ServeTest, SigtermStopsCleanlyWithExit0) {
  start();
  ASSERT_TRUE(client().Get("/api/v1/health"));
  EXPECT_EQ(server_->stop(SIGTERM), 0) << server_->err();
  EXPECT_NE(server_->err().find("hestia: stopped"), std::string::npos);
}

// A request under way when SIGTERM comes is finished and answered (and its
// change kept) before the server exits 0: half its body is sent, then the
// signal, then the rest.
TEST_F(ServeTest, SigtermFinishesTheRequestInFlight) {
  const std::string robot = token("base", "robot");
  start();
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port_));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  const std::string payload = R"({"state":"closed"})";
  const std::string head = "PUT /api/v1/doors/door_two HTTP/1.1\r\nHost: 127.0.0.1\r\nAuthorization: Bearer " +
                           robot + "\r\nContent-Type: application/json\r\nConnection: close\r\nContent-Length: " +
                           std::to_string(payload.size()) + "\r\n\r\n" + payload.substr(0, 5);
  ASSERT_EQ(::send(fd, head.data(), head.size(), 0), static_cast<ssize_t>(head.size()));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the worker is reading the body
  std::thread stopper([&] { EXPECT_EQ(server_->stop(SIGTERM), 0) << server_->err(); });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const std::string rest = payload.substr(5);
  ASSERT_EQ(::send(fd, rest.data(), rest.size(), 0), static_cast<ssize_t>(rest.size()));
  std::string answer;
  char buf[4096];
  for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;) answer.append(buf, static_cast<std::size_t>(n));
  ::close(fd);
  stopper.join();
  EXPECT_EQ(answer.rfind("HTTP/1.1 200", 0), 0u) << answer;
  const CliRun st = cli({"state", "--json", "--state", state_});
  EXPECT_NE(st.out.find(R"({"door":"door_two","state":"closed")"), std::string::npos) << st.out;
}

TEST_F(ServeTest, SigintStopsCleanlyToo) {
  start();
  EXPECT_EQ(server_->stop(SIGINT), 0) << server_->err();
}

// The worker pool and the one knowledge base under concurrent readers and
// writers: every request answered, every change in the log once.
TEST_F(ServeTest, ConcurrentRoutesAndDoorChangesAllAnswer) {
  const std::string robot = token("base", "robot");
  start();
  constexpr int kClients = 6, kEach = 40;
  std::vector<std::thread> clients;
  std::atomic<int> ok{0}, puts{0};
  for (int c = 0; c < kClients; ++c)
    clients.emplace_back([&, c] {
      httplib::Client http = client(robot);
      for (int i = 0; i < kEach; ++i) {
        if (i % 10 == c % 10) {
          const std::string put = i % 20 == c % 10 ? R"({"state":"closed"})" : R"({"state":"open"})";
          const auto r = http.Put("/api/v1/doors/door_three", put, "application/json");
          if (r && r->status == 200) ++ok, ++puts;
        } else {
          const auto r = http.Get("/api/v1/route?from=kitchen&to=bedroom");
          if (r && r->status == 200) ++ok;
        }
      }
    });
  for (auto& t : clients) t.join();
  EXPECT_EQ(ok.load(), kClients * kEach);
  const CliRun l = cli({"log", "--json", "--state", state_});
  ASSERT_EQ(l.code, 0) << l.err;
  std::size_t logged = 0;
  for (std::size_t at = 0; (at = l.out.find("door_three", at)) != std::string::npos; ++at) ++logged;
  EXPECT_GE(logged, static_cast<std::size_t>(puts.load())) << l.out;
  EXPECT_EQ(server_->stop(SIGTERM), 0) << server_->err();
}

TEST_F(ServeTest, SecondServerOnTheSameStateIsRefused) {
  start();
  Server second(dir_ / "cli", {"--state", state_});
  EXPECT_EQ(second.wait_port(), 0);
  EXPECT_EQ(second.wait_exit(), 1);
  EXPECT_NE(second.err().find("already serves the state file " + state_), std::string::npos) << second.err();
  // The first still answers.
  const auto r = client().Get("/api/v1/health");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
}

TEST_F(ServeTest, NonLoopbackListenNeedsInsecure) {
  const CliRun r = cli({"serve", "--listen", "0.0.0.0:0", "--state", state_});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("not a loopback address"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--insecure"), std::string::npos) << r.err;
}

TEST_F(ServeTest, TokenCreatedOnceListedWithoutSecretRevokedIs401) {
  const std::string t = token("tablet", "caretaker");
  EXPECT_TRUE(std::regex_match(t, std::regex("[0-9a-f]{64}"))) << t;
  EXPECT_NE(token("other", "viewer"), t);
  const CliRun dup = cli({"token", "create", "tablet", "--role", "viewer", "--state", state_});
  EXPECT_EQ(dup.code, 1);
  EXPECT_NE(dup.err.find("exists already"), std::string::npos) << dup.err;

  const CliRun l = cli({"token", "list", "--json", "--state", state_});
  ASSERT_EQ(l.code, 0) << l.err;
  EXPECT_EQ(l.out.find(t), std::string::npos);
  const json list = json::parse(l.out)["tokens"];
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[1]["name"], "tablet");
  EXPECT_EQ(list[1]["role"], "caretaker");
  // Not even in the file: only the hash is kept.
  EXPECT_EQ(slurp(state_ + ".tokens").find(t), std::string::npos);

  start();
  auto r = client(t).Get("/api/v1/doors");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  const CliRun rv = cli({"token", "revoke", "tablet", "--state", state_});
  ASSERT_EQ(rv.code, 0) << rv.err;
  r = client(t).Get("/api/v1/doors");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 401);
  const CliRun again = cli({"token", "revoke", "tablet", "--state", state_});
  EXPECT_EQ(again.code, 1);
  EXPECT_NE(again.err.find("no token is named 'tablet'"), std::string::npos) << again.err;
}

// --- the endpoints beyond health, route, doors and state ---------------------

TEST_F(ServeTest, WaypointsAreWhatTheCliPrints) {
  const std::string viewer = token("tablet", "viewer");
  start();
  EXPECT_EQ(call("GET", viewer, "/api/v1/waypoints?from=kitchen&to=bedroom", "", 200),
            cli_json({"waypoints", "kitchen", "bedroom"}));
  const json unknown = call("GET", viewer, "/api/v1/waypoints?from=kitchn&to=bedroom", "", 400);
  EXPECT_EQ(unknown["error"], "unknown_node");
  EXPECT_EQ(unknown["suggestions"], json::array({"kitchen"}));
  EXPECT_EQ(call("GET", viewer, "/api/v1/waypoints?from=kitchen", "", 400)["parameter"], "to");
}

// The issue's no-route object, {"error":"no_route","message","from","to",
// "blocked_by"}, is the CLI's too: one shape.
TEST_F(ServeTest, NoRouteIsTheCliObjectWithAMessage) {
  const std::string viewer = token("tablet", "viewer");
  start();
  const json j = call("GET", viewer, "/api/v1/route?from=kitchen&to=bedroom&closed=door_one", "", 422);
  EXPECT_EQ(j, cli_json({"route", "kitchen", "bedroom", "--closed", "door_one"}, 2));
  EXPECT_EQ(j["message"], "no route from kitchen to bedroom: blocked by door door_one; opening it gives a route");
  // closed= with empty items ("door_one,,") is the same list.
  EXPECT_EQ(call("GET", viewer, "/api/v1/route?from=kitchen&to=bedroom&closed=door_one,,", "", 422), j);
}

TEST_F(ServeTest, HazardPostedIsCommittedListedLikeTheCliAndDeletedByACaretaker) {
  const std::string robot = token("base", "robot"), carer = token("nurse", "caretaker");
  start();
  const json added = call("POST", robot, "/api/v1/hazards",
                          R"({"id":"bag_1","kind":"obstacle","room":"corridor","shape":"box","center":[3.0,0.2,0.3],)"
                          R"("size":[0.5,0.4,0.6],"yaw":0.5,"confidence":0.8,"source":"camera"})",
                          201);
  EXPECT_EQ(added["id"], "bag_1");
  EXPECT_EQ(added["origin"], "observed");
  EXPECT_EQ(added["source"], "token:base/camera");
  EXPECT_EQ(added["shape"], "box");
  EXPECT_EQ(added["confidence"], 0.8);
  EXPECT_GT(added["seq"].get<int>(), 0);
  // Committed: another process reads it from the state file.
  const json listed = cli_json({"hazards"});
  bool seen = false;
  for (const auto& h : listed) seen = seen || (h["id"] == "bag_1" && h["source"] == "token:base/camera");
  EXPECT_TRUE(seen) << listed;
  // GET /hazards is the CLI's list (less the ages, which move).
  json served = call("GET", robot, "/api/v1/hazards", "", 200), printed = listed;
  for (auto* l : {&served, &printed})
    for (auto& h : *l) h.erase("age_s"), h.erase("expires_in_s");
  EXPECT_EQ(served, printed);
  // Believed: routes now pay for it.
  const json route = call("GET", robot, "/api/v1/route?from=kitchen&to=bedroom", "", 200);
  EXPECT_NE(route["penalties"].dump().find("bag_1"), std::string::npos) << route;

  EXPECT_EQ(call("DELETE", robot, "/api/v1/hazards/bag_1", "", 403)["error"], "forbidden");
  const json removed = call("DELETE", carer, "/api/v1/hazards/bag_1", "", 200);
  EXPECT_EQ(removed["removed"], true);
  EXPECT_EQ(removed["source"], "token:nurse");
  EXPECT_EQ(call("DELETE", carer, "/api/v1/hazards/bag_1", "", 404)["error"], "unknown_hazard");
  EXPECT_EQ(call("DELETE", carer, "/api/v1/hazards/stove", "", 409)["error"], "hazard_marked");
  // The log names the tokens.
  const json log = cli_json({"log"});
  ASSERT_EQ(log.size(), 2u) << log;
  EXPECT_EQ(log[0]["kind"], "hazard_added");
  EXPECT_EQ(log[0]["detail"]["source"], "token:base/camera");
  EXPECT_EQ(log[1]["kind"], "hazard_removed");
  EXPECT_EQ(log[1]["detail"]["source"], "token:nurse");
}

TEST_F(ServeTest, BadHazardBodiesAre400NamingTheFieldAndChangeNothing) {
  const std::string robot = token("base", "robot");
  start();
  const json before = cli_json({"state"});
  struct Case {
    std::string body, error, field;
  };
  const std::string ok = R"("kind":"obstacle","room":"corridor","shape":"circle","center":[3,0],"radius":0.2)";
  const std::vector<Case> cases{
      {"{\"id\":", "invalid_json", ""},
      {R"({"id":"a","confidence":1e400,)" + ok + "}", "invalid_json", ""},  // overflows a double
      {"[1,2]", "invalid_body", ""},
      {"{" + ok + "}", "invalid_body", "id"},
      {R"({"id":7,)" + ok + "}", "invalid_body", "id"},
      {R"({"id":"a","colour":"red",)" + ok + "}", "invalid_body", "colour"},
      {R"({"id":"a","confidence":"high",)" + ok + "}", "invalid_body", "confidence"},
      {R"({"id":"a","confidence":1.5,)" + ok + "}", "invalid_body", "confidence"},
      {R"({"id":"","kind":"obstacle","room":"corridor","shape":"circle","center":[3,0],"radius":0.2})", "invalid_body", "id"},
      {R"({"id":"a","kind":"obstacle","room":"corridor","shape":"circle","center":[3],"radius":0.2})", "invalid_body",
       "shape"},
      {R"({"id":"a","kind":"obstacle","room":"corridor","shape":"blob"})", "invalid_body", "shape"},
      {R"({"id":"a","kind":"obstacle","room":"corridor","shape":"circle","center":[3,0],"radius":0.2,"size":[1,1,1]})",
       "invalid_body", "size"},
      {R"({"id":"a","kind":"obstacle","room":"corridor","shape":"circle","center":[3,0],"radius":-1})", "invalid_body",
       "shape"},
  };
  for (const auto& c : cases) {
    const json j = call("POST", robot, "/api/v1/hazards", c.body, 400);
    EXPECT_EQ(j["error"], c.error) << c.body;
    if (!c.field.empty()) {
      EXPECT_EQ(j["field"], c.field) << c.body << ": " << j;
    }
    EXPECT_FALSE(j["message"].get<std::string>().empty());
  }
  // A room the house lacks: the facts refuse it, before anything is written.
  EXPECT_EQ(call("POST", robot, "/api/v1/hazards",
                 R"({"id":"a","kind":"obstacle","room":"attic","shape":"circle","center":[3,0],"radius":0.2})", 400)["error"],
            "unknown_node");
  EXPECT_EQ(cli_json({"state"}), before);
  EXPECT_EQ(cli_json({"log"}), json::array());
}

TEST_F(ServeTest, PeopleHideFaceSamplesFromAViewerNotFromACaretaker) {
  {
    hestia::kb::StateStore store(state_);
    store.enroll_person({"ana", "Ana", 1.8e9, 0}, {{"ana", "test-extractor", {0.1f, 0.2f}, "", 1.8e9}}, "test");
  }
  const std::string viewer = token("tablet", "viewer"), carer = token("nurse", "caretaker");
  start();
  const json seen = call("GET", viewer, "/api/v1/people", "", 200);
  ASSERT_EQ(seen.size(), 1u) << seen;
  EXPECT_EQ(seen[0]["person"], "ana");
  EXPECT_EQ(seen[0]["name"], "Ana");
  EXPECT_FALSE(seen[0].contains("samples")) << seen;
  EXPECT_FALSE(seen[0].contains("extractors")) << seen;
  const json full = call("GET", carer, "/api/v1/people", "", 200);
  ASSERT_EQ(full.size(), 1u);
  EXPECT_EQ(full[0]["samples"], 1);
  EXPECT_EQ(full[0]["extractors"], json::array({"test-extractor"}));
}

// The thesis house's Sunday 2026-12-13 at 09:02 UTC: medication and the
// video call due since 09:00, the walk and lunch to come.
TEST_F(ServeTest, TasksAreTodaysScheduleWithStatus) {
  const std::string viewer = token("tablet", "viewer");
  start();
  const json j = call("GET", viewer, "/api/v1/tasks?now=2026-12-13T09:02:00Z", "", 200);
  EXPECT_EQ(j["date"], "2026-12-13");
  std::vector<std::string> seen;
  for (const auto& t : j["tasks"])
    seen.push_back(t["task"].get<std::string>() + " " + t["start"].get<std::string>() + " " + t["status"].get<std::string>());
  EXPECT_EQ(seen, (std::vector<std::string>{"medication 2026-12-13T09:00:00Z due", "video_call 2026-12-13T09:00:00Z due",
                                            "walk 2026-12-13T11:00:00Z upcoming", "lunch 2026-12-13T13:00:00Z upcoming"}));
  EXPECT_EQ(j["tasks"][0]["room"], "kitchen");
  EXPECT_EQ(j["tasks"][0]["end"], "2026-12-13T09:15:00Z");
  // Monday: no video call; at 12:00 the morning's tasks have ended.
  const json monday = call("GET", viewer, "/api/v1/tasks?now=2026-12-14T12:00:00Z", "", 200);
  ASSERT_EQ(monday["tasks"].size(), 3u) << monday;
  EXPECT_EQ(monday["tasks"][0]["status"], "ended");
  EXPECT_EQ(monday["tasks"][2]["status"], "upcoming");
  EXPECT_EQ(call("GET", viewer, "/api/v1/tasks?now=soon", "", 400)["parameter"], "now");
}

// The day is the house's: in Berlin, 23:30 UTC on Sunday is already
// Monday (no video call), and Monday's 09:00 medication is 08:00 UTC.
TEST_F(ServeTest, TasksAreTheHousesLocalDay) {
  use_house_copy();
  std::ofstream(dir_ / "house" / "thesis_house.pl", std::ios::app) << "\ntimezone('Europe/Berlin').\n";
  const std::string viewer = token("tablet", "viewer");
  start();
  const json j = call("GET", viewer, "/api/v1/tasks?now=2026-12-13T23:30:00Z", "", 200);
  EXPECT_EQ(j["date"], "2026-12-14") << j;
  EXPECT_EQ(j["zone"], "Europe/Berlin");
  ASSERT_EQ(j["tasks"].size(), 3u) << j;
  EXPECT_EQ(j["tasks"][0]["task"], "medication");
  EXPECT_EQ(j["tasks"][0]["start"], "2026-12-14T08:00:00Z");
  EXPECT_EQ(j["tasks"][0]["status"], "upcoming");
}

// A task's status is the controller loop's last decision on it (from the
// event log) once there is one: the morning script played at speed 200
// sets out to serve the medication (at its reminder, before its window
// opens), then Ana takes it (task_done at 09:03).
TEST_F(ServeTest, TasksStatusIsTheLoopsDecisionsOnThem) {
  const std::string viewer = token("tablet", "viewer");
  start({"--sim", std::string(HESTIA_SCRIPTS_DIR) + "/thesis_morning.pl", "--speed", "200"});
  std::string served_at, done_at;
  for (int i = 0; i < 600 && done_at.empty(); ++i) {
    for (const json& ev : call("GET", viewer, "/api/v1/log?limit=1000", "", 200))
      // Route records are logged as decisions too, with no "decision" key:
      // value() because operator[] on a const json's missing key is UB.
      if (ev.value("kind", "") == "decision" && ev.value("subject", "") == "medication" &&
          ev.contains("detail") && ev["detail"].is_object()) {
        const std::string what = ev["detail"].value("decision", "");
        if (what == "serve" && served_at.empty()) served_at = ev["time"];
        if (what == "done") done_at = ev["time"];
      }
    if (done_at.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_FALSE(served_at.empty());
  ASSERT_FALSE(done_at.empty());
  auto status_at = [&](const std::string& now, const std::string& task) {
    const json day = call("GET", viewer, "/api/v1/tasks?now=" + now, "", 200);
    for (const json& t : day["tasks"])
      if (t["task"] == task) return t["status"].get<std::string>();
    ADD_FAILURE() << "no " << task << " at " << now << ": " << day;
    return std::string("(none)");
  };
  EXPECT_EQ(status_at(served_at, "medication"), "serving");
  EXPECT_EQ(status_at(done_at, "medication"), "done");
  EXPECT_EQ(status_at("2026-12-13T08:51:00Z", "medication"), "upcoming");  // before any decision
  EXPECT_EQ(status_at(done_at, "walk"), "upcoming");
}

TEST_F(ServeTest, LogIsTheCliLogBoundedAndFiltered) {
  const std::string robot = token("base", "robot");
  start();
  for (const char* state : {"closed", "open", "closed"})
    call("PUT", robot, "/api/v1/doors/door_one", std::string(R"({"state":")") + state + "\"}", 200);
  const json all = call("GET", robot, "/api/v1/log", "", 200);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all, cli_json({"log"}));
  EXPECT_EQ(call("GET", robot, "/api/v1/log?limit=2", "", 200).size(), 2u);
  // since= a time as the log shows it. The shown time is rounded to the
  // millisecond, so the event at exactly that time may fall on either side
  // (under ASan the third one once did: the answer was empty); the newest
  // one, a synced commit later, is always in.
  const json recent = call("GET", robot, "/api/v1/log?since=" + all[1]["time"].get<std::string>(), "", 200);
  ASSERT_FALSE(recent.empty());
  EXPECT_LE(recent.size(), 2u);
  EXPECT_EQ(recent.back(), all[2]);
  EXPECT_EQ(call("GET", robot, "/api/v1/log?limit=1001", "", 400)["parameter"], "limit");
  EXPECT_EQ(call("GET", robot, "/api/v1/log?limit=two", "", 400)["parameter"], "limit");
  EXPECT_EQ(call("GET", robot, "/api/v1/log?since=yesterday", "", 400)["parameter"], "since");
}

TEST_F(ServeTest, QueryIsTheCliQuerySandboxedAndLimited) {
  const std::string viewer = token("tablet", "viewer");
  start();
  const std::string goal = "route(kitchen, bedroom, R)";
  EXPECT_EQ(call("POST", viewer, "/api/v1/query", json{{"goal", goal}}.dump(), 200), cli_json({"query", goal}));
  // No solutions: 200 with an empty list.
  EXPECT_EQ(call("POST", viewer, "/api/v1/query", R"j({"goal":"door(attic)"})j", 200), json::array());
  const json syntax = call("POST", viewer, "/api/v1/query", R"({"goal":"door(D"})", 400);
  EXPECT_EQ(syntax["error"], "syntax_error");
  EXPECT_EQ(syntax["position"], 6) << syntax;
  for (const char* escape : {"shell('touch /tmp/x')", "open('/etc/passwd', read, S)", "assertz(door(evil))",
                             "halt", "retractall(door(_))"}) {
    const json j = call("POST", viewer, "/api/v1/query", json{{"goal", escape}}.dump(), 403);
    EXPECT_EQ(j["error"], "permission_error") << escape << ": " << j;
    EXPECT_NE(j["hint"].get<std::string>().find("only read"), std::string::npos);
  }
  const json limit = call("POST", viewer, "/api/v1/query", R"({"goal":"repeat, fail"})", 503);
  EXPECT_EQ(limit["error"], "resource_error");
  EXPECT_EQ(limit["limit"], "inferences");
  // An answer too large to copy out is refused in the worker, quickly.
  const json huge = call("POST", viewer, "/api/v1/query", R"j({"goal":"length(L, 1000000)"})j", 503);
  EXPECT_EQ(huge["limit"], "answer_size") << huge;
  EXPECT_NE(huge["hint"].get<std::string>().find("aggregate_all(count"), std::string::npos) << huge;
  // A format text only partly given, on which library(sandbox) never
  // ends (fuzz finding 15), is refused at once.
  const json partial = call("POST", viewer, "/api/v1/query", R"j({"goal":"format(\"~w~r\"*[Hello])"})j", 422);
  EXPECT_EQ(partial["error"], "instantiation_error") << partial;
  EXPECT_NE(partial["message"].get<std::string>().find("only partly given"), std::string::npos) << partial;
  EXPECT_EQ(call("POST", viewer, "/api/v1/query", R"j({"goal":"door(D)","limit":3})j", 400)["field"], "limit");
  EXPECT_EQ(call("POST", viewer, "/api/v1/query", R"({"goal":42})", 400)["field"], "goal");
  // Still serving, the house unchanged.
  EXPECT_EQ(call("POST", viewer, "/api/v1/query", R"j({"goal":"door(evil)"})j", 200), json::array());
}

TEST_F(ServeTest, FactsCheckGivesTheDiagnosticsOfCheck) {
  const std::string viewer = token("tablet", "viewer");
  start();
  const std::string text = "room(kitchen).\ndoor(door_x\n";
  const json served = call("POST", viewer, "/api/v1/facts/check", text, 200, "text/plain");
  const fs::path file = dir_ / "posted.pl";
  std::ofstream(file) << text;
  const CliRun check = cli({"check", file.string(), "--json"});
  EXPECT_EQ(check.code, 1) << check.err;
  json printed = json::parse(check.out);
  for (auto& d : printed) d["file"] = "posted.pl";  // the name the server gives the posted text
  EXPECT_EQ(served, printed);
  ASSERT_FALSE(served.empty());
  EXPECT_EQ(served.back()["severity"], "error");
  EXPECT_EQ(served.back()["line"], 2);
  // In place of the house's own file: the whole house checked, clean.
  const std::string house = slurp(fs::path(HESTIA_FACTS_DIR) / "thesis_house.pl");
  EXPECT_EQ(call("POST", viewer, "/api/v1/facts/check?file=thesis_house.pl", house, 200, "text/plain"), json::array());
  for (const char* bad : {"../x.pl", "/etc/x.pl", "x.txt", "a/b.pl", ".."})
    EXPECT_EQ(call("POST", viewer, std::string("/api/v1/facts/check?file=") + httplib::detail::encode_query_param(bad), "x.",
                   400)["error"],
              "invalid_file_name")
        << bad;
}

TEST_F(ServeTest, PutFactsReplacesTheFileKeepsThePreviousAndReloads) {
  use_house_copy();
  const std::string carer = token("nurse", "caretaker");
  start();
  const fs::path file = dir_ / "house" / "thesis_house.pl";
  const std::string old_text = slurp(file);
  const std::string new_text = old_text + "\nroom(pantry).\nconnection(kitchen, pantry, east, 100).\n";
  EXPECT_EQ(call("POST", carer, "/api/v1/query", R"j({"goal":"room(pantry)"})j", 200), json::array());
  const json put = call("PUT", carer, "/api/v1/facts/thesis_house.pl", new_text, 200, "text/plain");
  EXPECT_EQ(put["file"], "thesis_house.pl");
  EXPECT_EQ(put["previous"], "thesis_house.pl.prev");
  EXPECT_EQ(put["source"], "token:nurse");
  EXPECT_EQ(slurp(file), new_text);
  EXPECT_EQ(slurp(dir_ / "house" / "thesis_house.pl.prev"), old_text);
  // Reloaded: the engine knows the new room.
  EXPECT_EQ(call("POST", carer, "/api/v1/query", R"j({"goal":"room(pantry)"})j", 200), json::array({json::object()}));
  const json log = cli_json({"log"});
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log.back()["kind"], "facts_replaced");
  EXPECT_EQ(log.back()["detail"]["source"], "token:nurse");
}

TEST_F(ServeTest, ABadFactsEditChangesNothingAndNamesWhere) {
  use_house_copy();
  const std::string carer = token("nurse", "caretaker");
  start();
  const fs::path file = dir_ / "house" / "thesis_house.pl";
  const std::string old_text = slurp(file);
  const json bad = call("PUT", carer, "/api/v1/facts/thesis_house.pl", "room(kitchen).\ndoor(x\n", 422, "text/plain");
  EXPECT_EQ(bad["error"], "invalid_facts");
  ASSERT_FALSE(bad["diagnostics"].empty());
  EXPECT_EQ(bad["diagnostics"].back()["file"], "thesis_house.pl");
  EXPECT_EQ(bad["diagnostics"].back()["line"], 2);
  EXPECT_EQ(slurp(file), old_text);
  EXPECT_FALSE(fs::exists(dir_ / "house" / "thesis_house.pl.prev"));
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir_ / "house")) names.push_back(e.path().filename().string());
  EXPECT_EQ(names.size(), 2u) << "a temporary file was left behind";
  // Names outside the house's folder, or not facts files.
  for (const char* name : {"..%2Fthesis_house.pl", "thesis_house.plt", "x.txt", "%2Fetc%2Fpasswd.pl", "..", "check"}) {
    const json j = call("PUT", carer, std::string("/api/v1/facts/") + name, "room(x).", 400, "text/plain");
    EXPECT_EQ(j["error"], "invalid_file_name") << name << ": " << j;
  }
  EXPECT_EQ(call("PUT", carer, "/api/v1/facts/other.pl", "room(x).", 404, "text/plain")["error"], "unknown_facts_file");
  EXPECT_EQ(slurp(file), old_text);
  EXPECT_EQ(cli_json({"log"}), json::array());
}

TEST_F(ServeTest, AHouseThatIsNotWritableRefusesEditsWith409) {
  if (::geteuid() == 0) GTEST_SKIP() << "root writes into a read-only folder; run as a user to test this";
  use_house_copy();
  const std::string carer = token("nurse", "caretaker");
  start();
  fs::permissions(dir_ / "house", fs::perms::owner_write | fs::perms::group_write | fs::perms::others_write,
                  fs::perm_options::remove);
  const json j = call("PUT", carer, "/api/v1/facts/thesis_house.pl", "room(x).", 409, "text/plain");
  fs::permissions(dir_ / "house", fs::perms::owner_write, fs::perm_options::add);
  EXPECT_EQ(j["error"], "house_read_only");
  EXPECT_NE(j["hint"].get<std::string>().find("hestia serve --facts"), std::string::npos) << j;
}

TEST_F(ServeTest, TestsAreTheCliResult) {
  const std::string viewer = token("tablet", "viewer");
  start();
  json served = call("POST", viewer, "/api/v1/tests", "", 200);
  EXPECT_GT(served["passed"].get<int>(), 0);
  EXPECT_EQ(served["failed"], 0);
  const CliRun r = cli({"test", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(served, json::parse(r.out));
}

}  // namespace
