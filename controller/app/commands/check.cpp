// hestia check: the diagnostics of facts files (schema, names, contradictions, reachability).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "answers.hpp"
#include "command.hpp"
#include "subcommand.hpp"

namespace hestia::controller::commands::check {
namespace {

struct CheckArgs {
  std::vector<std::string> paths;
  std::vector<std::string> facts;  // --facts, as every command that reads a house takes it
  bool json = false;
};

int cmd_check(const CheckArgs& a, std::ostream& out, std::ostream& err) {
  std::vector<std::filesystem::path> paths(a.paths.begin(), a.paths.end());
  paths.insert(paths.end(), a.facts.begin(), a.facts.end());
  if (paths.empty()) paths.push_back(kb::Engine::default_house());
  std::vector<std::filesystem::path> files;
  try {
    files = kb::Engine::expand_facts_paths(paths);
  } catch (const kb::Error& e) {
    throw InputError("no_such_path", e.what(), {}, nullptr, 404);
  }
  const auto diags = kb::Engine::instance().check_facts(files);
  std::size_t errors = 0, notes = 0;
  for (const auto& d : diags) {
    if (d.severity == kb::Diagnostic::Severity::Error) ++errors;
    if (d.severity == kb::Diagnostic::Severity::Note) ++notes;
    if (!a.json) out << d.to_string() << "\n";
  }
  if (a.json) out << diagnostics_json(diags).dump() << "\n";
  const std::size_t warnings = diags.size() - errors - notes;
  err << files.size() << (files.size() == 1 ? " file" : " files") << " checked: " << errors
      << (errors == 1 ? " error" : " errors") << ", " << warnings << (warnings == 1 ? " warning" : " warnings");
  if (notes) err << ", " << notes << (notes == 1 ? " note" : " notes");
  err << "\n";
  return errors ? kInputError : kOk;
}

}  // namespace

Registered add(CLI::App& cmd) {
  auto a = std::make_shared<CheckArgs>();
  cmd.add_option("PATH", a->paths, "facts files or folders of .pl files (default: the thesis house)");
  // One value per --facts, as in add_kb_options, so a PATH after it stays a PATH.
  cmd.add_option("--facts", a->facts, "facts file or folder to check, as PATH; repeatable")
      ->allow_extra_args(false);
  cmd.add_flag("--json", a->json, "print the diagnostics as a JSON list");
  cmd.footer("Exit code 0: clean or warnings only; 1: errors.\nExample: hestia check facts/ --json");
  return {[a](std::ostream& out, std::ostream& err) { return cmd_check(*a, out, err); }, {}, a};
}

}  // namespace hestia::controller::commands::check
