// The context of a subcommand (internal to the `hestia` application).
//
// Command opens the knowledge base for a subcommand and reports errors at
// the one boundary where exceptions become exit codes: everything a
// subcommand cannot handle becomes Reported{code} after it was explained on
// stderr (and as JSON on stdout with --json).
#pragma once

#include "cli_fwd.hpp"
#include <iosfwd>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli.hpp"
#include "hestia/kb/engine.hpp"
#include "hestia/kb/knowledge_base.hpp"

namespace hestia::controller {

using json = nlohmann::ordered_json;

// Options every knowledge-base command shares.
struct KbOptions {
  std::vector<std::string> facts;
  std::string state;  // empty: the default state file
  bool json = false;
};

void add_kb_options(CLI::App* cmd, KbOptions& o);
// The same options, described as they work for a simulated run (run, demo).
void add_run_kb_options(CLI::App* cmd, KbOptions& o);

json diagnostic_json(const kb::Diagnostic& d);

// An error that has already been explained to the user.
struct Reported {
  int code;
};

class Command {
 public:
  Command(const KbOptions& o, std::ostream& out, std::ostream& err) : o_(o), out_(out), err_(err) {}

  // The house facts plus the stored state. `writes`: the command changes
  // state, so the state file is created if absent; otherwise an absent file
  // is an empty state. Warnings go to stderr; errors end the command.
  kb::KnowledgeBase& kb(bool writes = false);

  // Reports a Prolog error, as text and, with --json, as {"error": kind, ...}.
  [[noreturn]] void fail(const kb::PrologError& e);
  // A state file that cannot be used: {"error": "state_<code>"}, exit 1.
  [[noreturn]] void fail(const kb::StateError& e);
  [[noreturn]] void fail(const std::string& code, const std::string& message, int exit_code);

  std::ostream& out() { return out_; }
  std::ostream& err() { return err_; }
  bool json_mode() const { return o_.json; }

 private:
  json suggestions(const std::string& kind, const std::string& name);

  const KbOptions& o_;
  std::ostream& out_;
  std::ostream& err_;
  std::unique_ptr<kb::KnowledgeBase> kb_;
};

// "a,b,c" (option values such as --pose and --band) as exactly n finite
// numbers, spaces around each allowed; nullopt for anything else.
std::optional<std::vector<double>> parse_number_list(const std::string& text, std::size_t n);

}  // namespace hestia::controller
