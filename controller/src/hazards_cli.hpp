// hestia hazards: every hazard with its source, room and age (CLI11 only).
#pragma once

#include "cli_fwd.hpp"
#include <iosfwd>

#include "command.hpp"

namespace hestia::controller {

struct HazardsArgs {
  KbOptions kb;
  bool expire = false;  // remove the expired observed hazards from the state file
  double ttl = -1;      // seconds; < 0: hazard_ttl/2
};

CLI::App* add_hazards_subcommand(CLI::App& app, HazardsArgs& a);
int cmd_hazards(const HazardsArgs& a, std::ostream& out, std::ostream& err);

}  // namespace hestia::controller
