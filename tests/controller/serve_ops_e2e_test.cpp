// End-to-end tests of what keeps `hestia serve` fit for months (issue #15
// §5): the server's own log (--log-format text|json, one access line per
// request, never a token or a body), the event log's retention applied at
// start, and an event stream resuming from before what retention kept.
// The real server on a free port, real HTTP, a real state file.
#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hestia/kb/state_store.hpp"
#include "serve_fixture.hpp"

namespace {

using hestia::testing::EventStream;
using hestia::testing::Server;
using hestia::testing::SseEvent;
using nlohmann::json;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

constexpr auto kArrives = 10s;

double now_s() { return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count(); }

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

class ServeOpsTest : public hestia::testing::ServeFixture {
 protected:
  httplib::Client client(const std::string& token) {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(10, 0);
    if (!token.empty()) c.set_bearer_token_auth(token.c_str());
    return c;
  }
};

TEST_F(ServeOpsTest, JsonLogIsOneObjectPerLineWithAnAccessLinePerRequestAndNoSecrets) {
  const std::string robot = token("bot", "robot");
  start({"--log-format", "json"});
  ASSERT_EQ(client("").Get("/api/v1/health")->status, 200);
  ASSERT_EQ(client(robot).Get("/api/v1/route?from=kitchen&to=bedroom")->status, 200);
  const std::string body = R"({"state":"closed","source":"body-words-never-logged"})";
  ASSERT_EQ(client(robot).Put("/api/v1/doors/door_one", body, "application/json")->status, 200);
  ASSERT_EQ(client("not-a-token-at-all").Get("/api/v1/doors")->status, 401);
  ASSERT_EQ(client(robot).Get("/api/v1/nowhere")->status, 404);
  ASSERT_EQ(server_->stop(SIGTERM), 0) << server_->err();
  const std::string err = server_->err();
  EXPECT_EQ(err.find(robot), std::string::npos) << err;
  EXPECT_EQ(err.find("not-a-token-at-all"), std::string::npos) << err;
  EXPECT_EQ(err.find("body-words-never-logged"), std::string::npos) << err;
  EXPECT_EQ(err.find("from=kitchen"), std::string::npos) << err;  // the path, not the query
  std::vector<json> requests;
  std::vector<std::string> events;
  for (const std::string& l : lines(err)) {
    json j;
    ASSERT_NO_THROW(j = json::parse(l)) << "not one JSON object: " << l;
    ASSERT_TRUE(j.is_object()) << l;
    EXPECT_TRUE(j["time"].is_string()) << l;
    EXPECT_TRUE(j["level"] == "info" || j["level"] == "warning") << l;
    EXPECT_TRUE(j["message"].is_string()) << l;
    events.push_back(j["event"]);
    if (j["event"] == "request") requests.push_back(j);
  }
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.front(), "start");
  EXPECT_EQ(events.back(), "stop");
  ASSERT_EQ(requests.size(), 5u) << err;
  // httplib writes the access line after the answer has gone out, so the
  // next request, on another worker, may be logged first: find each by path.
  auto find = [&](const char* path) -> const json& {
    static const json none;
    for (const json& r : requests)
      if (r["path"] == path) return r;
    ADD_FAILURE() << "no access line for " << path << " in:\n" << err;
    return none;
  };
  auto expect = [&](const char* method, const char* path, int status, const json& tok) {
    const json& r = find(path);
    if (r.is_null()) return;
    EXPECT_EQ(r["method"], method);
    EXPECT_EQ(r["status"], status);
    EXPECT_EQ(r["token"], tok);
    EXPECT_EQ(r["remote"], "127.0.0.1");
    EXPECT_GE(r["duration_ms"].get<double>(), 0.0);
    EXPECT_LT(r["duration_ms"].get<double>(), 10000.0);
  };
  expect("GET", "/api/v1/health", 200, nullptr);
  expect("GET", "/api/v1/route", 200, "bot");
  expect("PUT", "/api/v1/doors/door_one", 200, "bot");
  expect("GET", "/api/v1/doors", 401, nullptr);
  expect("GET", "/api/v1/nowhere", 404, nullptr);
  EXPECT_GT(find("/api/v1/route")["duration_ms"].get<double>(), 0.0);  // a route takes some time
}

// The controller loop's warnings (here its --sim script's) are lines of the
// server's log like any other: JSON objects with --log-format json.
TEST_F(ServeOpsTest, JsonLogCarriesTheSimScriptsWarningsAsObjects) {
  const std::filesystem::path script = dir_ / "late.pl";
  int late_line = 1;
  {
    std::ifstream in(std::filesystem::path(HESTIA_SCRIPTS_DIR) / "thesis_morning.pl");
    std::ofstream out(script);
    for (std::string l; std::getline(in, l); ++late_line) out << l << "\n";
    out << "at(9:30, door_opened(door_one)).\n";  // after run_for(20): a warning
  }
  start({"--log-format", "json", "--sim", script.string(), "--speed", "50"});
  ASSERT_EQ(server_->stop(SIGTERM), 0) << server_->err();
  int warnings = 0;
  for (const std::string& l : lines(server_->err())) {
    json j;
    ASSERT_NO_THROW(j = json::parse(l)) << "not one JSON object: " << l;
    if (j["level"] != "warning") continue;
    ++warnings;
    EXPECT_EQ(j["code"], "after_end") << l;
    EXPECT_EQ(j["file"], script.string()) << l;
    EXPECT_EQ(j["line"], late_line) << l;
    EXPECT_EQ(j["column"], 1) << l;
    EXPECT_NE(j["message"].get<std::string>().find("never happens"), std::string::npos) << l;
  }
  EXPECT_EQ(warnings, 1) << server_->err();
}

TEST_F(ServeOpsTest, TextLogKeepsTheStartLineAndAddsOneAccessLinePerRequest) {
  const std::string viewer = token("tablet", "viewer");
  start();
  for (int i = 0; i < 3; ++i) ASSERT_EQ(client(viewer).Get("/api/v1/doors")->status, 200);
  ASSERT_EQ(server_->stop(SIGTERM), 0) << server_->err();
  const auto ls = lines(server_->err());
  ASSERT_GE(ls.size(), 5u);
  EXPECT_EQ(ls.front().rfind("hestia: serving ", 0), 0u) << ls.front();
  int access = 0;
  for (const auto& l : ls)
    if (l.rfind("hestia: request GET /api/v1/doors 200 ", 0) == 0) {
      ++access;
      EXPECT_NE(l.find(" ms token=tablet from 127.0.0.1"), std::string::npos) << l;
    }
  EXPECT_EQ(access, 3);
  EXPECT_EQ(ls.back(), "hestia: stopped");
}

TEST_F(ServeOpsTest, RetentionRunsAtStartAndAResumeFromBeforeItSaysTheGap) {
  {
    hestia::kb::StateStore s(state_);
    const double now = now_s();
    for (int i = 0; i < 5; ++i) s.append_event("decision", "old", "{}", now - 100 * 86400.0 + i);  // seqs 1..5
    for (int i = 0; i < 2; ++i) s.append_event("decision", "young", "{}", now - 60.0 + i);          // 6, 7
  }
  const std::string viewer = token("tablet", "viewer");
  start({"--log-format", "json"});
  // Applied at start, on its own thread: the log_pruned record (seq 8) comes.
  json pruned;
  for (int i = 0; i < 500 && pruned.is_null(); ++i) {
    for (const auto& l : lines(server_->err())) {
      const json j = json::parse(l);
      if (j["event"] == "retention") pruned = j;
    }
    if (pruned.is_null()) std::this_thread::sleep_for(20ms);
  }
  ASSERT_FALSE(pruned.is_null()) << server_->err();
  EXPECT_EQ(pruned["by_age"], 5);
  EXPECT_EQ(pruned["oldest_kept"], 6);
  EXPECT_EQ(pruned["seq"], 8);

  EventStream gap(port_, viewer, {{"Last-Event-ID", "2"}});
  ASSERT_EQ(gap.status(), 200);
  const auto got = gap.wait_count(4, kArrives);
  ASSERT_EQ(got.size(), 4u) << gap.text();
  EXPECT_EQ(got[0].event, "gap");
  EXPECT_EQ(got[0].id, "");  // not a record: it has no id
  EXPECT_EQ(json::parse(got[0].data), (json{{"after", 2}, {"pruned_through", 5}, {"oldest_kept", 6}}));
  EXPECT_NE(gap.text().find(": gap: the records after 2 up to 5 were deleted by the event log's retention policy; "
                            "the oldest kept is 6"),
            std::string::npos)
      << gap.text();
  EXPECT_EQ(got[1].id, "6");
  EXPECT_EQ(got[2].id, "7");
  EXPECT_EQ(got[3].id, "8");
  EXPECT_EQ(got[3].event, "log_pruned");

  EventStream whole(port_, viewer, {{"Last-Event-ID", "5"}});  // nothing missed: no gap
  const auto rest = whole.wait_count(3, kArrives);
  ASSERT_EQ(rest.size(), 3u) << whole.text();
  EXPECT_EQ(rest[0].id, "6");
  EXPECT_EQ(whole.text().find("gap"), std::string::npos) << whole.text();
}

TEST_F(ServeOpsTest, BadLogOptionsAreRefusedBeforeServing) {
  hestia::testing::Run r = hestia({"serve", "--log-format", "xml", "--state", state_});
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("--log-format"), std::string::npos) << r.err;
  r = hestia({"serve", "--log-max-age", "soon", "--state", state_, "--listen", "127.0.0.1:0"});
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("--log-max-age"), std::string::npos) << r.err;
  r = hestia({"serve", "--log-max-size", "12 parsecs", "--state", state_, "--listen", "127.0.0.1:0"});
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("--log-max-size"), std::string::npos) << r.err;
}

}  // namespace
