// Running a house's .plt rule tests: see house_test_run.hpp.
#include "house_test_run.hpp"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "hestia/kb/api.hpp"
#include "hestia/kb/engine.hpp"

namespace hestia::controller {

namespace fs = std::filesystem;
using kb::Value;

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
    kb::Query q = kb::api::house_test_results(engine_, file.string(), limits_, only_);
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

}  // namespace hestia::controller
