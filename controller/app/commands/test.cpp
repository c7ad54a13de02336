// hestia test: the house's own rule unit tests (kb/prolog/house_tests.pl
// reads and runs them; this file finds the files, loads the facts each
// group of files tests, and reports). docs/house-tests.md is the user's
// side of it.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "command.hpp"
#include "house_test_run.hpp"
#include "hestia/kb/engine.hpp"
#include "subcommand.hpp"

namespace hestia::controller::commands::test {
namespace {

namespace fs = std::filesystem;
using kb::Value;

// One set of facts and the test files run against it.
struct Group {
  std::vector<fs::path> facts;
  std::vector<fs::path> tests;
};

// Test files named on the command line: a .plt file as is, a folder gives
// its .plt files.
std::vector<fs::path> expand_test_paths(const std::vector<std::string>& paths) {
  std::vector<fs::path> out;
  for (const auto& s : paths) {
    const fs::path p(s);
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      auto in = files_in(p, ".plt");
      if (in.empty())
        throw InputError("no_tests", "no house test files (.plt) in " + s, "write one (docs/house-tests.md shows how)",
                         nullptr, 404);
      out.insert(out.end(), in.begin(), in.end());
    } else if (!fs::exists(p, ec)) {
      throw InputError("no_such_path", s + ": no such file or folder", {}, nullptr, 404);
    } else if (p.extension() != ".plt") {
      throw InputError("not_a_test_file", s + " is not a house test file (.plt)", "facts files are given with --facts");
    } else {
      out.push_back(p);
    }
  }
  return out;
}

std::vector<Group> groups_for(const HouseTestArgs& a) {
  std::vector<Group> groups;
  // Given facts, or with no paths the default house: one group.
  if (!a.kb.facts.empty() || a.paths.empty()) {
    Group g;
    g.facts.assign(a.kb.facts.begin(), a.kb.facts.end());
    if (g.facts.empty()) g.facts.push_back(kb::Engine::default_house());
    if (!a.paths.empty()) {
      g.tests = expand_test_paths(a.paths);
    } else {
      g.tests = house_test_files_beside(g.facts);
      if (g.tests.empty())
        throw InputError("no_tests", "no house test files (.plt) beside the facts in " + g.facts.front().string(),
                         "write one (docs/house-tests.md shows how)", nullptr, 404);
    }
    groups.push_back(std::move(g));
    return groups;
  }
  // Each test file tests the house in its own folder, as --facts FOLDER
  // would load it. Files of one folder share one load.
  std::map<fs::path, std::size_t> by_dir;
  for (const auto& t : expand_test_paths(a.paths)) {
    const fs::path dir = folder_of(t);
    if (files_in(dir, ".pl").empty())
      throw InputError("no_facts", "no facts (.pl files) beside " + t.string(),
                       "put the test file in the house's folder, or give --facts", nullptr, 404);
    auto [it, fresh] = by_dir.emplace(dir, groups.size());
    if (fresh) groups.push_back(Group{{dir}, {}});
    groups[it->second].tests.push_back(t);
  }
  return groups;
}

int cmd_test(const HouseTestArgs& a, std::ostream& out, std::ostream& err) {
  const bool js = a.kb.json;
  const std::vector<Group> groups = groups_for(a);

  kb::Engine& engine = kb::Engine::instance();
  HouseTestRun run(engine, a.time_limit, a.inferences, a.only, js);
  for (const auto& g : groups) {
    try {
      const auto facts = kb::Engine::expand_facts_paths(g.facts);
      for (const auto& w : engine.load_facts(facts)) err << w.to_string() << "\n";
    } catch (const kb::FactsError& fe) {
      for (const auto& d : fe.diagnostics()) run.add_diagnostic(d, out);
      err << "hestia: the facts have errors, so their tests were not run; fix them (`hestia check` lists "
             "them) and run again\n";
      run.unloadable += g.tests.size();
      continue;
    } catch (const kb::Error& e) {
      throw InputError("no_such_path", e.what(), {}, nullptr, 404);
    }
    for (const auto& file : g.tests) run.run_file(file, out, err);
  }

  if (js)
    out << run.to_json().dump() << "\n";
  else
    run.print_summary(out);
  const std::size_t passed = run.passed, failed = run.failed, blocked = run.blocked, unloadable = run.unloadable;
  if (passed + failed + blocked == 0 && unloadable == 0) {
    if (a.only.empty())
      err << "hestia: no tests were found in the files: write some (docs/house-tests.md shows how)\n";
    else
      err << "hestia: no test matches --only: give a unit name, or UNIT:TEST as the output names them\n";
    return kInputError;
  }
  return failed || unloadable ? kInputError : kOk;
}

}  // namespace

Registered add(CLI::App& cmd) {
  auto a = std::make_shared<HouseTestArgs>();
  cmd.add_option("PATH", a->paths, "house test files or folders of .plt files (default: the .plt files "
                                      "beside the facts)");
  cmd.add_option("--facts", a->kb.facts,
                   "facts file or folder the tests run against (repeatable; default: the folder of each "
                   "test file, or the thesis house)")
      ->allow_extra_args(false);  // one value each, so `--facts DIR FILE.plt` leaves FILE.plt a PATH
  cmd.add_flag("--json", a->kb.json, "print one JSON document: tests, passed, failed, diagnostics");
  cmd.add_option("--only", a->only, "run only this unit, or this test as UNIT:TEST (repeatable)")
      ->allow_extra_args(false);
  cmd.add_option("--time-limit", a->time_limit, "seconds each test (each case of a forall) may run")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_option("--inferences", a->inferences, "inferences each test (each case of a forall) may use")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.footer("Each test starts from the facts alone (no robot-set door states, hazards or sightings); the\n"
               "state file is never opened. Exit code 0: all passed; 1: a test failed or a file could not\n"
               "be loaded. Writing tests: docs/house-tests.md.\n"
               "Example: hestia test examples/aws_small_house/house.plt --json");
  return {[a](std::ostream& out, std::ostream& err) { return cmd_test(*a, out, err); }, {}, a};
}

}  // namespace hestia::controller::commands::test
