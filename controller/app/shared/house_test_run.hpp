// Running a house's .plt rule tests (kb/prolog/house_tests.pl) against the
// facts loaded in an engine, and reporting each result as it comes: the
// piece `hestia test` and the console's `test` command share.
//
// Contract
// - run_file() reads and runs one file in the engine's current facts; each
//   test's state set-up is undone after it (house_tests.pl), nothing is
//   written to a state store. Results print as they come (text mode) and
//   are kept for to_json(). A file with errors counts in `unloadable`; a
//   Prolog error reading it is printed on `err`. Never throws kb errors.
// - Not thread-safe: one run per thread, on the engine's calling thread.
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "command.hpp"

namespace hestia::controller {

// The options of `hestia test`; the console's `test` uses their defaults.
// kb.facts empty: each test file tests the facts in its folder; no paths:
// the .plt files beside the facts (the default house if none given).
struct HouseTestArgs {
  KbOptions kb;  // facts and --json; the state store is never opened
  std::vector<std::string> paths;
  std::vector<std::string> only;         // "unit" or "unit:test"; empty: every test
  double time_limit = 5.0;               // seconds per run of a test's body
  std::int64_t inferences = 10'000'000;  // per run of a test's body
};

// The files of a folder with this extension (".plt", ".pl"), in name order;
// none if it cannot be read.
std::vector<std::filesystem::path> files_in(const std::filesystem::path& dir, const char* extension);
// The folder of a file ("." for a bare file name).
std::filesystem::path folder_of(const std::filesystem::path& p);

// The .plt files in the folders of these facts paths (a folder, or the
// folder of a file), in name order.
std::vector<std::filesystem::path> house_test_files_beside(const std::vector<std::filesystem::path>& facts);

class HouseTestRun {
 public:
  // seconds and inferences: per run of a test's body; only: "unit" or
  // "unit:test" (empty: every test); json_mode: print nothing per test.
  HouseTestRun(kb::Engine& engine, double seconds, std::int64_t inferences, const std::vector<std::string>& only,
               bool json_mode);

  void run_file(const std::filesystem::path& file, std::ostream& out, std::ostream& err);
  void add_diagnostic(const kb::Diagnostic& d, std::ostream& out);

  // {"tests","passed","failed","blocked","files_not_loaded","diagnostics"}
  json to_json() const;
  // "N blocked", "N files could not be loaded" when not 0, then "N passed, N failed".
  void print_summary(std::ostream& out) const;

  std::size_t passed = 0, failed = 0, blocked = 0, unloadable = 0;
  json tests = json::array(), diagnostics = json::array();

 private:
  kb::Engine& engine_;
  kb::Value limits_, only_;
  bool json_;
};

}  // namespace hestia::controller
