// A test fixture for `hestia serve` end to end (the event stream, the
// controller loop): a temp folder with a state file, the CLI on that file
// (tokens, log), and the real server started on a free port.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "serve_process.hpp"
#include "temp_dir_fixture.hpp"

namespace hestia::testing {

class ServeFixture : public TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    state_ = (dir_ / "state.db").string();
    std::filesystem::create_directories(dir_ / "cli");
  }
  // `hestia ARGS --state STATE`, run in its own folder.
  hestia::testing::Run cli(std::vector<std::string> args) {
    args.insert(args.end(), {"--state", state_});
    hestia::testing::Run r = run_program(HESTIA_BIN, std::move(args), dir_ / "cli");
    if (!r.started) ADD_FAILURE() << "cannot start " << HESTIA_BIN;
    return r;
  }
  // A new token of `role`, as `hestia token create` prints it.
  std::string token(const std::string& name, const std::string& role) {
    const hestia::testing::Run r = cli({"token", "create", name, "--role", role});
    EXPECT_EQ(r.code, 0) << r.err;
    return r.out.substr(0, r.out.find('\n'));
  }
  void start(std::vector<std::string> args = {}) {
    args.insert(args.begin(), {"--state", state_});
    server_ = std::make_unique<Server>(dir_, std::move(args));
    port_ = server_->wait_port();
    ASSERT_GT(port_, 0) << server_->err();
  }

  std::string state_;
  std::unique_ptr<Server> server_;
  int port_ = 0;
};

}  // namespace hestia::testing
