// CLI11's App, declared only: the headers of the subcommands hold
// pointers and references to it. CLI11 is header-only and costs seconds per
// translation unit, so only the files that register options include
// <CLI/CLI.hpp>; the commands' implementations do not.
#pragma once

namespace CLI {
class App;
}  // namespace CLI
