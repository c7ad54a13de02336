// The context of a subcommand (internal to the `hestia` application).
//
// Command opens the knowledge base for a subcommand. It reports no errors:
// what goes wrong is thrown (errors.hpp) and reported at the one boundary,
// the dispatcher.
#pragma once

#include "cli_fwd.hpp"
#include <iosfwd>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli.hpp"
#include "errors.hpp"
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

class Command {
 public:
  Command(const KbOptions& o, std::ostream& out, std::ostream& err) : o_(o), out_(out), err_(err) {}

  // The house facts plus the stored state. `writes`: the command changes
  // state, so the state file is created if absent; otherwise an absent file
  // is an empty state. Warnings go to stderr. Throws what
  // kb::KnowledgeBase throws (kb::FactsError, kb::StateError, ...).
  kb::KnowledgeBase& kb(bool writes = false);

  std::ostream& out() { return out_; }
  std::ostream& err() { return err_; }
  bool json_mode() const { return o_.json; }

 private:
  const KbOptions& o_;
  std::ostream& out_;
  std::ostream& err_;
  std::unique_ptr<kb::KnowledgeBase> kb_;
};

// "a,b,c" (option values such as --pose and --band) as exactly n finite
// numbers, spaces around each allowed; nullopt for anything else.
std::optional<std::vector<double>> parse_number_list(const std::string& text, std::size_t n);

}  // namespace hestia::controller
