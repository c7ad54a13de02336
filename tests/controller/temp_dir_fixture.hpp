// A test fixture for end-to-end tests of the real hestia binary (`hestia
// map rooms | octomap`, `hestia test`): a temp folder per test, and the
// binary (HESTIA_BIN) run inside it.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "run_hestia.hpp"

namespace hestia::testing {

class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() / ("hestia_e2e_" + std::to_string(::getpid()) + "_" +
                                                     info->test_suite_name() + "_" + info->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  hestia::testing::Run hestia(std::vector<std::string> args) {
    hestia::testing::Run r = run_program(HESTIA_BIN, std::move(args), dir_);
    if (!r.started) ADD_FAILURE() << "cannot start " << HESTIA_BIN;
    return r;
  }

  std::filesystem::path dir_;
};

}  // namespace hestia::testing
