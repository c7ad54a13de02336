#include <CLI/CLI.hpp>
#include "hazards_cli.hpp"

namespace hestia::controller {

CLI::App* add_hazards_subcommand(CLI::App& app, HazardsArgs& a) {
  auto* cmd = app.add_subcommand("hazards", "Every hazard: marked by caretakers or observed, with source, room and age");
  cmd->add_flag("--expire", a.expire, "remove observed hazards past their time to live from the state file");
  cmd->add_option("--ttl", a.ttl, "seconds an observed hazard lives unless seen again (default: hazard_ttl/2)")
      ->check(CLI::NonNegativeNumber);
  add_kb_options(cmd, a.kb);
  cmd->footer("Marked hazards never expire. --json: a list of {\"id\",\"kind\",\"room\",\"origin\",\"source\",\n"
              "\"shape\",\"confidence\",\"time\",\"age_s\",\"status\",\"expires_in_s\"}.\n"
              "Example: hestia hazards --json");
  return cmd;
}

}  // namespace hestia::controller
