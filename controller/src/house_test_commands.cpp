// hestia test: the house's own rule unit tests (kb/prolog/house_tests.pl
// reads and runs them; this file finds the files, loads the facts each
// group of files tests, and reports). docs/house-tests.md is the user's
// side of it.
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

namespace hestia::controller {
namespace {

namespace fs = std::filesystem;
using kb::Value;

// The files of a folder with this extension (".plt", ".pl"), in name order.
std::vector<fs::path> files_in(const fs::path& dir, const char* extension) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && e.path().extension() == extension) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

fs::path folder_of(const fs::path& p) {
  fs::path parent = p.parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

// One set of facts and the test files run against it.
struct Group {
  std::vector<fs::path> facts;
  std::vector<fs::path> tests;
};

struct BadInput {
  std::string code, message;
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
        throw BadInput{"no_tests", "no house test files (.plt) in " + s +
                                       "; write one (docs/house-tests.md shows how)"};
      out.insert(out.end(), in.begin(), in.end());
    } else if (!fs::exists(p, ec)) {
      throw BadInput{"no_such_path", s + ": no such file or folder"};
    } else if (p.extension() != ".plt") {
      throw BadInput{"not_a_test_file", s + " is not a house test file (.plt); facts files are given with --facts"};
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
        throw BadInput{"no_tests", "no house test files (.plt) beside the facts in " +
                                       g.facts.front().string() + "; write one (docs/house-tests.md shows how)"};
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
      throw BadInput{"no_facts", "no facts (.pl files) beside " + t.string() +
                                     ": put the test file in the house's folder, or give --facts"};
    auto [it, fresh] = by_dir.emplace(dir, groups.size());
    if (fresh) groups.push_back(Group{{dir}, {}});
    groups[it->second].tests.push_back(t);
  }
  return groups;
}

}  // namespace

std::vector<fs::path> house_test_files_beside(const std::vector<fs::path>& facts) {
  std::set<fs::path> dirs;
  for (const auto& f : facts) {
    std::error_code ec;
    dirs.insert(fs::is_directory(f, ec) ? f : folder_of(f));
  }
  std::vector<fs::path> out;
  for (const auto& d : dirs) {
    auto in = files_in(d, ".plt");
    out.insert(out.end(), in.begin(), in.end());
  }
  return out;
}

HouseTestRun::HouseTestRun(kb::Engine& engine, double seconds, std::int64_t inferences,
                           const std::vector<std::string>& only, bool json_mode)
    : engine_(engine),
      limits_(Value::compound("limits", {Value::real(seconds), Value::integer(inferences)})),
      json_(json_mode) {
  std::vector<Value> items;
  for (const auto& o : only) items.push_back(Value::string(o));
  only_ = Value::list(std::move(items));
}

void HouseTestRun::run_file(const fs::path& file, std::ostream& out, std::ostream& err) {
  bool file_errors = false;
  try {
    kb::Query q = engine_.query("house_tests:house_test_results(F, L, O, R)",
                                {{"F", Value::atom(file.string())}, {"L", limits_}, {"O", only_}});
    while (auto sol = q.next()) {
      const Value& r = (*sol)["R"];
      if (r.functor() == "diagnostic") {
        const kb::Diagnostic d = kb::Diagnostic::from_term(r);
        if (d.severity == kb::Diagnostic::Severity::Error) file_errors = true;
        add_diagnostic(d, out);
        continue;
      }
      // result(File, Line, Unit, Name, Status, Message, Goal)
      const auto& x = r.args();
      const std::string f = x[0].text(), unit = x[2].text(), name = x[3].text(), status = x[4].text(),
                        message = x[5].text(), goal = x[6].text();
      const auto line = x[1].as_int();
      if (status == "passed")
        ++passed;
      else if (status == "blocked")
        ++blocked;
      else
        ++failed;
      tests.push_back({{"file", f},
                       {"line", line},
                       {"unit", unit},
                       {"name", name},
                       {"status", status},
                       {"message", message},
                       {"goal", goal}});
      if (json_) continue;
      out << f << ":" << line << ": " << status << ": " << unit << ":" << name;
      if (status == "failed") {
        out << "\n    goal: " << goal << "\n    " << message;
      } else if (!message.empty()) {
        out << " (" << message << ")";
      }
      out << std::endl;
    }
  } catch (const kb::PrologError& pe) {
    err << "hestia: error: " << file.string() << ": " << pe.what() << "\n";
    file_errors = true;
  }
  if (file_errors) ++unloadable;
}

void HouseTestRun::add_diagnostic(const kb::Diagnostic& d, std::ostream& out) {
  diagnostics.push_back(diagnostic_json(d));
  if (!json_) out << d.to_string() << std::endl;
}

json HouseTestRun::to_json() const {
  return {{"tests", tests},     {"passed", passed},
          {"failed", failed},   {"blocked", blocked},
          {"files_not_loaded", unloadable}, {"diagnostics", diagnostics}};
}

void HouseTestRun::print_summary(std::ostream& out) const {
  if (blocked) out << blocked << (blocked == 1 ? " test" : " tests") << " blocked (not run)\n";
  if (unloadable)
    out << unloadable << (unloadable == 1 ? " file" : " files")
        << " could not be loaded: fix the errors above and run again\n";
  out << passed << " passed, " << failed << " failed\n";
}

int cmd_test(const HouseTestArgs& a, std::ostream& out, std::ostream& err) {
  const bool js = a.kb.json;
  std::vector<Group> groups;
  try {
    groups = groups_for(a);
  } catch (const BadInput& b) {
    err << "hestia: error: " << b.message << "\n";
    if (js) out << json{{"error", b.code}, {"message", b.message}}.dump() << "\n";
    return kInputError;
  }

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
      err << "hestia: error: " << e.what() << "\n";
      if (js) out << json{{"error", "no_such_path"}, {"message", e.what()}}.dump() << "\n";
      return kInputError;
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

}  // namespace hestia::controller
