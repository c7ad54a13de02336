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
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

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
  std::string token(const std::string& name, const std::string& role) {
    const CliRun r = cli({"token", "create", name, "--role", role, "--state", state_});
    EXPECT_EQ(r.code, 0) << r.err;
    std::string t = r.out;
    while (!t.empty() && t.back() == '\n') t.pop_back();
    return t;
  }
  // Starts the server; its port, or a test failure.
  void start() {
    server_ = std::make_unique<Server>(dir_, std::vector<std::string>{"--state", state_});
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

  std::string state_;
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
  const std::vector<std::string> roles{"", "viewer", "robot", "caretaker"};
  std::vector<std::string> tokens{""};
  for (std::size_t i = 1; i < roles.size(); ++i) tokens.push_back(token("t_" + roles[i], roles[i]));
  start();
  struct Row {
    std::string method, path;
    std::vector<int> status;  // none, viewer, robot, caretaker
  };
  const std::vector<Row> table{
      {"GET", "/api/v1/health", {200, 200, 200, 200}},
      {"GET", "/api/v1/route?from=kitchen&to=bedroom", {401, 200, 200, 200}},
      {"GET", "/api/v1/doors", {401, 200, 200, 200}},
      {"PUT", "/api/v1/doors/door_four", {401, 403, 200, 200}},
      {"GET", "/api/v1/state", {401, 200, 200, 200}},
  };
  for (const auto& row : table)
    for (std::size_t i = 0; i < roles.size(); ++i) {
      httplib::Client c = client(tokens[i]);
      const auto r = row.method == "GET" ? c.Get(row.path)
                                         : c.Put(row.path, R"({"state":"unknown"})", "application/json");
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
  EXPECT_EQ(body(r), json::parse(s.out));
}

TEST_F(ServeTest, BadBodiesAre400AndOversizedOnes413) {
  const std::string robot = token("base", "robot");
  start();
  auto r = client(robot).Put("/api/v1/doors/door_one", "{\"state\":", "application/json");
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

}  // namespace
