// `hestia serve` built without the heavy handlers (heavy_endpoints.hpp):
// run_server in this process, which links hestia_app only (as the light
// binary, the fuzz target and in-process tests do), so nothing filled the
// registry. GET /api/v1/plan and POST /api/v1/observations/cloud are still
// routed, authenticated and role-checked, and then answer 501
// not_available saying what to run instead.
#include <gtest/gtest.h>
#include <httplib.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <ostream>
#include <regex>
#include <string>
#include <thread>

#include "hestia/kb/knowledge_base.hpp"
#include "serve/heavy_endpoints.hpp"
#include "serve/server.hpp"
#include "server_text.hpp"
#include "serve/tokens.hpp"

namespace {

namespace fs = std::filesystem;
namespace serve = hestia::controller::serve;
using nlohmann::json;

TEST(ServeWithoutHeavyHandlers, PlanAndCloudAnswer501NotAvailableAfterAuthAndRole) {
  ASSERT_FALSE(serve::heavy_endpoints().plan);  // nothing registered in this binary
  ASSERT_FALSE(serve::heavy_endpoints().cloud);
  const fs::path dir = fs::temp_directory_path() / ("hestia_heavy_absent_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path state = dir / "state.db";
  std::string viewer, robot;
  {
    serve::TokenStore tokens(serve::TokenStore::beside(state));
    const double now = hestia::kb::KnowledgeBase::now();
    viewer = tokens.create("tablet", serve::Role::Viewer, now);
    robot = tokens.create("base", serve::Role::Robot, now);
  }
  serve::ServeOptions o;
  o.kb.state = state.string();
  o.listen = "127.0.0.1:0";
  o.workers = 2;
  o.controller = false;
  // run_server takes SIGTERM with sigwait; blocked here first, so that no
  // other thread of this process (this one included) is where it lands.
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop, nullptr);
  hestia::testing::ServerText log;
  std::ostream err(&log), out(&log);
  int code = -1;
  std::thread server([&] {
    try {
      code = serve::run_server(o, out, err);
    } catch (const std::exception& e) {
      err << "run_server threw: " << e.what() << "\n";
    }
    log.end();
  });
  const int port = log.wait_port(std::chrono::seconds(60));
  if (port > 0) {
    httplib::Client c("127.0.0.1", port);
    c.set_read_timeout(10, 0);
    auto ask = [&](const std::string& token, bool post) {
      const httplib::Headers auth{{"Authorization", "Bearer " + token}};
      return post ? c.Post("/api/v1/observations/cloud?pose=0,0,1,0,0,0", auth, "PCD", "application/octet-stream")
                  : c.Get("/api/v1/plan?from=kitchen&to=bedroom", auth);
    };
    for (const bool post : {false, true}) {
      const auto r = ask(robot, post);
      ASSERT_TRUE(r);
      EXPECT_EQ(r->status, 501) << r->body;
      EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
      const json j = json::parse(r->body);
      EXPECT_EQ(j["error"], "not_available");
      EXPECT_NE(j["message"].get<std::string>().find("hestia-full"), std::string::npos) << j;
      EXPECT_NE(j["hint"].get<std::string>().find(post ? "hestia perceive" : "hestia plan"), std::string::npos) << j;
    }
    // The role comes first: a viewer may plan (501 here) but not post a cloud.
    const auto as_viewer = ask(viewer, true);
    ASSERT_TRUE(as_viewer);
    EXPECT_EQ(as_viewer->status, 403) << as_viewer->body;
    const auto no_token = c.Get("/api/v1/plan?from=kitchen&to=bedroom");
    ASSERT_TRUE(no_token);
    EXPECT_EQ(no_token->status, 401);
  } else {
    ADD_FAILURE() << "the server did not start:\n" << log.text();
  }
  ::kill(::getpid(), SIGTERM);
  server.join();
  EXPECT_EQ(code, 0) << log.text();
  fs::remove_all(dir);
}

}  // namespace
