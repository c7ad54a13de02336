// End-to-end tests of `hestia serve`'s heavy endpoints (heavy_endpoints.hpp):
// GET /api/v1/plan and POST /api/v1/observations/cloud, through the real
// server (`hestia serve`, which runs in hestia-full) on a free port, against
// what the CLI (`hestia plan`, `hestia perceive`) prints for the same
// question. The clouds are the synthetic scenes `hestia perceive`'s own
// tests use (tests/perception/scene/synthetic_scene.hpp), written as PCD.
#include <gtest/gtest.h>
#include <httplib.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "serve_fixture.hpp"
#include "synthetic_scene.hpp"

namespace {

using hestia::testing::EventStream;
using hestia::testing::SseEvent;
using nlohmann::json;
namespace fs = std::filesystem;
namespace hp = hestia::perception;
using namespace std::chrono_literals;

constexpr auto kArrives = 10s;

class ServeHeavyTest : public hestia::testing::ServeFixture {
 protected:
  // These tests are about the heavy routes, which serve_process.hpp leaves
  // off unless asked.
  void start(std::vector<std::string> args = {}) {
    args.insert(args.end(), {"--heavy-routes", "on"});
    ServeFixture::start(std::move(args));
  }
  httplib::Client client(const std::string& token) {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(30, 0);
    c.set_bearer_token_auth(token.c_str());
    return c;
  }
  // The bytes of a PCD file of `scene` (binary, as save_pcd writes it).
  std::string pcd(const hestia::testing::SynthScene& scene) {
    const fs::path p = dir_ / "scene.pcd";
    hp::save_pcd(p, hestia::testing::render(scene));
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  static std::string pose_arg(const hp::SensorPose& p) {
    std::ostringstream o;
    o << p.x << "," << p.y << "," << p.z << "," << p.roll << "," << p.pitch << "," << p.yaw;
    return o.str();
  }
  // An event stream of `token`'s, once subscribed.
  std::unique_ptr<EventStream> subscribed(const std::string& token) {
    auto s = std::make_unique<EventStream>(port_, token);
    EXPECT_EQ(s->status(), 200);
    EXPECT_TRUE(s->wait_text(": hestia events", kArrives)) << s->text();
    return s;
  }
  // POST the cloud as `token`; the answer.
  httplib::Result post_cloud(const std::string& token, const std::string& query, const std::string& body) {
    return client(token).Post(("/api/v1/observations/cloud" + query).c_str(), body, "application/octet-stream");
  }
  // A token of `role` on a state file of the AWS small house (a state file
  // belongs to one house).
  std::string aws_token(const std::string& name, const std::string& role) {
    const hestia::testing::Run r = cli({"token", "create", name, "--role", role, "--facts", aws_});
    EXPECT_EQ(r.code, 0) << r.err;
    return r.out.substr(0, r.out.find('\n'));
  }
  // The plan's object without its timings, which differ from run to run.
  static json without_timings(json plan) {
    plan.erase("planning_ms");
    for (auto& s : plan["segments"]) s.erase("planning_ms");
    return plan;
  }
  const std::string aws_ = std::string(HESTIA_SOURCE_DIR) + "/examples/aws_small_house/house.pl";
};

// The thesis house has no occupancy map (map/1); the AWS small house,
// which has one, is the house `hestia plan` is shown on.
TEST_F(ServeHeavyTest, PlanAnswersTheObjectHestiaPlanJsonPrints) {
  const std::string viewer = aws_token("tablet", "viewer");
  start({"--facts", aws_});
  const auto r = client(viewer).Get("/api/v1/plan?from=bedroom&to=kitchen");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
  const hestia::testing::Run cli_plan = cli({"plan", "bedroom", "kitchen", "--json", "--facts", aws_});
  ASSERT_EQ(cli_plan.code, 0) << cli_plan.err;
  const json served = json::parse(r->body), printed = json::parse(cli_plan.out);
  EXPECT_EQ(without_timings(served), without_timings(printed));
  EXPECT_GT(served["segments"].size(), 1u);
  EXPECT_TRUE(served["planning_ms"].is_number());
  // The options of `hestia plan` by the same names.
  const auto opt = client(viewer).Get("/api/v1/plan?from=bedroom&to=kitchen&robot_radius=0.2&attempts=2&time_budget=0.5");
  ASSERT_TRUE(opt);
  ASSERT_EQ(opt->status, 200) << opt->body;
  const hestia::testing::Run cli_opt = cli({"plan", "bedroom", "kitchen", "--json", "--facts", aws_, "--robot-radius",
                                            "0.2", "--attempts", "2", "--time-budget", "0.5"});
  ASSERT_EQ(cli_opt.code, 0) << cli_opt.err;
  EXPECT_EQ(without_timings(json::parse(opt->body)), without_timings(json::parse(cli_opt.out)));
}

TEST_F(ServeHeavyTest, PlanErrorsAreRoutesUnknownNode400NoRoute422AndBadOptions400) {
  const std::string robot = aws_token("base", "robot");
  start({"--facts", aws_});
  auto r = client(robot).Get("/api/v1/plan?from=bedrom&to=kitchen");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400) << r->body;
  json j = json::parse(r->body);
  EXPECT_EQ(j["error"], "unknown_node");
  EXPECT_EQ(j["suggestions"], json::array({"bedroom"}));
  // Both ways out of the bedroom closed: no route, the CLI's no-route object.
  for (const char* door : {"folding_door_01_001", "folding_door_01_002"}) {
    const auto put = client(robot).Put((std::string("/api/v1/doors/") + door).c_str(), R"({"state":"closed"})",
                                       "application/json");
    ASSERT_TRUE(put);
    ASSERT_EQ(put->status, 200) << put->body;
  }
  r = client(robot).Get("/api/v1/plan?from=bedroom&to=kitchen");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422) << r->body;
  j = json::parse(r->body);
  EXPECT_EQ(j["error"], "no_route");
  EXPECT_EQ(j["from"], "bedroom");
  EXPECT_FALSE(j["blocked_by"].empty()) << j;
  for (const char* bad : {"attempts=0", "attempts=1.5", "time_budget=60", "unknown_free=yes", "radius=1"}) {
    r = client(robot).Get((std::string("/api/v1/plan?from=bedroom&to=kitchen&") + bad).c_str());
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 400) << bad << ": " << r->body;
    EXPECT_EQ(json::parse(r->body)["error"], "usage") << bad;
  }
  r = client(robot).Get("/api/v1/plan?from=bedroom");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400) << r->body;
  EXPECT_EQ(json::parse(r->body)["parameter"], "to");
}

TEST_F(ServeHeavyTest, AHouseWithoutAMapIs409NoMap) {
  const std::string viewer = token("tablet", "viewer");
  start();  // the thesis house
  const auto r = client(viewer).Get("/api/v1/plan?from=kitchen&to=bedroom");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 409) << r->body;
  EXPECT_EQ(json::parse(r->body)["error"], "no_map");
}

// --heavy-routes off: the server stays in the light binary, and the two
// routes say so (after the token and the role), naming the option.
TEST_F(ServeHeavyTest, HeavyRoutesOffServesFromTheLightBinaryAndAnswers501) {
  const std::string viewer = aws_token("tablet", "viewer");
  const std::string robot = aws_token("bot", "robot");
  ServeFixture::start({"--facts", aws_, "--heavy-routes", "off"});
  const fs::path exe = fs::read_symlink("/proc/" + std::to_string(server_->pid()) + "/exe");
  EXPECT_EQ(exe.filename(), "hestia") << exe;
  const auto plan = client(viewer).Get("/api/v1/plan?from=bedroom&to=kitchen");
  ASSERT_TRUE(plan);
  EXPECT_EQ(plan->status, 501) << plan->body;
  const json j = json::parse(plan->body);
  EXPECT_EQ(j["error"], "not_available");
  EXPECT_NE(j["hint"].get<std::string>().find("--heavy-routes on"), std::string::npos) << plan->body;
  const auto cloud = client(robot).Post("/api/v1/observations/cloud", "x", "application/octet-stream");
  ASSERT_TRUE(cloud);
  EXPECT_EQ(cloud->status, 501) << cloud->body;
  EXPECT_EQ(client(viewer).Post("/api/v1/observations/cloud", "x", "application/octet-stream")->status, 403);
}

// On (the default; serve_openapi_test.py starts servers without the
// option and gets plans), the server runs in hestia-full.
TEST_F(ServeHeavyTest, HeavyRoutesOnServesFromHestiaFull) {
  start({"--facts", aws_});
  const fs::path exe = fs::read_symlink("/proc/" + std::to_string(server_->pid()) + "/exe");
  EXPECT_EQ(exe.filename(), "hestia-full") << exe;
}

// At most two plans at once; more are refused at once, 503 busy with
// Retry-After. Eight plans of 64 attempts each (~100 ms apiece) sent
// together, a few rounds until the bound shows.
TEST_F(ServeHeavyTest, MorePlansAtOnceThanTheBoundAre503WithRetryAfter) {
  const std::string viewer = aws_token("tablet", "viewer");
  start({"--facts", aws_});
  int busy = 0, planned = 0;
  for (int round = 0; round < 5 && busy == 0; ++round) {
    std::vector<std::thread> clients;
    std::vector<int> status(8, 0);
    std::vector<std::string> retry(8), error(8);
    for (int i = 0; i < 8; ++i)
      clients.emplace_back([&, i] {
        const auto r = client(viewer).Get("/api/v1/plan?from=bedroom&to=kitchen&attempts=64&time_budget=2");
        if (!r) return;
        status[i] = r->status;
        retry[i] = r->get_header_value("Retry-After");
        if (r->status != 200) error[i] = json::parse(r->body).value("error", "");
      });
    for (auto& t : clients) t.join();
    for (int i = 0; i < 8; ++i) {
      ASSERT_TRUE(status[i] == 200 || status[i] == 503) << status[i];
      if (status[i] == 503) {
        ++busy;
        EXPECT_EQ(error[i], "busy");
        EXPECT_EQ(retry[i], "1");
      } else {
        ++planned;
      }
    }
  }
  EXPECT_GT(busy, 0);
  EXPECT_GT(planned, 0);
  // And once they are done, a plan is answered again.
  const auto r = client(viewer).Get("/api/v1/plan?from=bedroom&to=kitchen");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
}

// A robot's cloud: the zones `hestia perceive hazards --json` finds, saved
// through the server's write path (the event stream announces each
// hazard_added with its log seq; GET /state has them), sourced to the token.
TEST_F(ServeHeavyTest, ARobotsCloudBecomesHazardsOnTheStreamAndInTheState) {
  const std::string robot = token("base", "robot"), viewer = token("tablet", "viewer");
  start();
  const auto stream = subscribed(viewer);
  EventStream& events = *stream;
  const auto scene = hestia::testing::three_boxes(320, 240);
  const std::string body = pcd(scene);
  const std::string query = "?pose=" + pose_arg(scene.pose) + "&optical=true";
  // What the CLI finds in the same cloud (a dry run on another state file).
  const fs::path file = dir_ / "boxes.pcd";
  { std::ofstream(file, std::ios::binary) << body; }
  const hestia::testing::Run dry = hestia::testing::run_program(
      HESTIA_BIN, {"perceive", "hazards", file.string(), "--pose", pose_arg(scene.pose), "--optical", "--dry-run",
                   "--json", "--state", (dir_ / "other.db").string()}, dir_ / "cli");
  ASSERT_EQ(dry.code, 0) << dry.err;
  const json expected = json::parse(dry.out);
  ASSERT_EQ(expected.size(), 3u);

  const auto r = post_cloud(robot, query, body);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const json j = json::parse(r->body);
  ASSERT_EQ(j["zones"].size(), 3u) << j;
  EXPECT_EQ(j["floor_found"], true);
  EXPECT_EQ(j["saved"], true);
  EXPECT_EQ(j["source"], "token:base/perception");
  for (std::size_t i = 0; i < 3; ++i) {
    const json& z = j["zones"][i];
    EXPECT_EQ(z["id"], expected[i]["id"]);
    EXPECT_EQ(z["center"], expected[i]["center"]);
    EXPECT_EQ(z["size"], expected[i]["size"]);
    EXPECT_EQ(z["room"], "corridor");
    EXPECT_EQ(z["status"], "new");
    EXPECT_EQ(z["source"], "token:base/perception");
    const std::string id = z["id"];
    const auto ev = events.wait_for(
        [&](const SseEvent& e) { return e.event == "hazard_added" && json::parse(e.data)["subject"] == id; },
        kArrives);
    ASSERT_TRUE(ev) << id << ": " << events.text();
    EXPECT_FALSE(ev->id.empty());
  }
  const auto st = client(viewer).Get("/api/v1/state");
  ASSERT_TRUE(st);
  ASSERT_EQ(st->status, 200);
  const json state = json::parse(st->body);
  std::size_t seen = 0;
  for (const auto& h : state["hazards"])
    if (h.value("source", "") == "token:base/perception") ++seen;
  EXPECT_EQ(seen, 3u) << state["hazards"];
  // Seen again: the same zones, updated, not new ones (perceived sources merge).
  const auto again = post_cloud(robot, query, body);
  ASSERT_TRUE(again);
  ASSERT_EQ(again->status, 200) << again->body;
  const json seen_again = json::parse(again->body);  // (a range over a temporary's member would dangle)
  for (const auto& z : seen_again["zones"]) EXPECT_EQ(z["status"], "updated") << z;
}

TEST_F(ServeHeavyTest, ADoorsCloudSetsItsStateAsPerceiveDoorDoes) {
  const std::string robot = token("base", "robot"), viewer = token("tablet", "viewer");
  start();
  const auto stream = subscribed(viewer);
  EventStream& events = *stream;
  const auto scene = hestia::testing::doorway(hestia::testing::DoorCase::Closed);
  const auto r = post_cloud(robot, "?door=door_one&optical=true&pose=" + pose_arg(scene.pose), pcd(scene));
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const json j = json::parse(r->body);
  EXPECT_EQ(j["door"], "door_one");
  EXPECT_EQ(j["state"], "closed");
  EXPECT_EQ(j["previous"], "open");
  EXPECT_EQ(j["saved"], true);
  EXPECT_GT(j["confidence"].get<double>(), 0.9);
  const auto ev = events.wait_for([](const SseEvent& e) { return e.event == "door"; }, kArrives);
  ASSERT_TRUE(ev) << events.text();
  EXPECT_EQ(ev->id, std::to_string(j["seq"].get<long long>()));
  EXPECT_EQ(json::parse(ev->data)["detail"]["source"], "token:base/perception");
  const auto route = client(viewer).Get("/api/v1/route?from=kitchen&to=bedroom");
  ASSERT_TRUE(route);
  EXPECT_EQ(route->status, 422) << route->body;  // believed: door_one blocks the way
  // An unknown door: the names close to it.
  const auto unknown = post_cloud(robot, "?door=door_uno&optical=true&pose=" + pose_arg(scene.pose), pcd(scene));
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 404) << unknown->body;
  const json close = json::parse(unknown->body)["suggestions"];
  EXPECT_NE(std::find(close.begin(), close.end(), "door_one"), close.end()) << close;
}

TEST_F(ServeHeavyTest, AViewerMayNotPostACloud) {
  const std::string viewer = token("tablet", "viewer"), caretaker = token("carer", "caretaker");
  start();
  const auto scene = hestia::testing::three_boxes(160, 120);
  const std::string query = "?dry_run=true&optical=true&pose=" + pose_arg(scene.pose);
  auto r = post_cloud(viewer, query, pcd(scene));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403) << r->body;
  EXPECT_EQ(json::parse(r->body)["error"], "forbidden");
  r = post_cloud(caretaker, query, pcd(scene));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(json::parse(r->body)["saved"], false);
  EXPECT_EQ(cli({"hazards", "--json"}).out.find("token:carer"), std::string::npos);  // a dry run wrote nothing
}

// A body that is not a PCD file: 400 with the reader's own message, which
// names the line ("body:LINE:1: ...").
TEST_F(ServeHeavyTest, ABadPcdIs400NamingWhatAndWhere) {
  const std::string robot = token("base", "robot");
  start();
  const std::string bad = "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                          "WIDTH lots\nHEIGHT 1\nPOINTS 3\nDATA ascii\n0 0 0\n";
  auto r = post_cloud(robot, "?pose=0,0,1,0,0,0", bad);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400) << r->body;
  json j = json::parse(r->body);
  EXPECT_EQ(j["error"], "cloud_error");
  EXPECT_EQ(j["field"], "body");
  const std::string message = j["message"];
  EXPECT_EQ(message.rfind("body:7:1: ", 0), 0u) << message;
  EXPECT_NE(message.find("'lots'"), std::string::npos) << message;
  EXPECT_EQ(message.find("/tmp"), std::string::npos) << message;  // never the server's temporary file
  r = post_cloud(robot, "?pose=0,0,1", bad);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400) << r->body;
  EXPECT_EQ(json::parse(r->body)["parameter"], "pose");
  r = post_cloud(robot, "", "");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400) << r->body;
  EXPECT_EQ(json::parse(r->body)["error"], "invalid_body");
}

}  // namespace
