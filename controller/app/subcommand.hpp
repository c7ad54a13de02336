// The table of subcommands (internal to the `hestia` application).
//
// Every subcommand lives in one file, commands/<name>.cpp: its options, their
// CLI11 registration and its run. The file exports one function, `add`, that
// declares the options on the subcommand the dispatcher created and returns
// how to run it once parsed. dispatch.cpp holds the one table naming every
// subcommand, its one-line summary and its weight.
//
// Weight (why there are two binaries: heavy.hpp):
// - Light: runs in `hestia`.
// - Heavy: needs OpenCV, OMPL, OctoMap or PCL. Its file is compiled twice:
//   for `hestia` with HESTIA_FULL_BINARY=0 (options and --help only; `run`
//   is left empty) and for `hestia-full` with HESTIA_FULL_BINARY=1 (the run
//   code and its heavy headers). `hestia` hands such a command to
//   `hestia-full`, in one place: the dispatcher.
// - HeavyWithOptions: light, except when `needs_full` says the parsed options
//   need the heavy code (e.g. `run --png` draws with OpenCV).
#pragma once

#include <functional>
#include <iosfwd>
#include <memory>
#include <vector>

#include "cli_fwd.hpp"

namespace hestia::controller {

enum class Weight { Light, Heavy, HeavyWithOptions };

// What a subcommand's registration hands back to the dispatcher.
struct Registered {
  // Runs the parsed command; returns the exit code (cli.hpp). Empty in the
  // light binary for a heavy command.
  std::function<int(std::ostream& out, std::ostream& err)> run;
  // Weight::HeavyWithOptions only: true when these parsed options need
  // hestia-full. Asked only in the light binary.
  std::function<bool()> needs_full;
  // The options' storage, which CLI11 writes into while parsing: kept alive
  // by the dispatcher even when `run` is empty.
  std::shared_ptr<const void> options;
  // Whether the parsed command answers in JSON, and so reports its error as
  // JSON too. Empty: when its (deepest parsed subcommand's) --json is given.
  std::function<bool()> json = nullptr;
};

// What a heavy command's `add` returns: `run(const Args&, out, err)` runs it
// in hestia-full; in hestia the run is left empty (the command's run code is
// not compiled there) and the dispatcher forwards the command. A macro, since
// `run` is only declared in hestia-full's compilation of the file.
#if HESTIA_FULL_BINARY
#define HESTIA_HEAVY_REGISTERED(args, run)                                                                  \
  ::hestia::controller::Registered {                                                                        \
    [args](std::ostream& out, std::ostream& err) { return run(*args, out, err); }, {}, args                 \
  }
#else
#define HESTIA_HEAVY_REGISTERED(args, run) \
  ::hestia::controller::Registered { {}, {}, args }
#endif

// Declares the options of one subcommand on `cmd` (created by the
// dispatcher with the table's name and summary), bound to storage the
// returned functions own.
using AddSubcommand = Registered (*)(CLI::App& cmd);

struct Subcommand {
  const char* name;
  const char* summary;
  Weight weight;
  AddSubcommand add;
};

// The table, in --help order (dispatch.cpp).
const std::vector<Subcommand>& subcommands();

// One `add` per file of commands/.
namespace commands {
// clang-format off
namespace route { Registered add(CLI::App& cmd); }
namespace query { Registered add(CLI::App& cmd); }
namespace check { Registered add(CLI::App& cmd); }
namespace test { Registered add(CLI::App& cmd); }
namespace door { Registered add(CLI::App& cmd); }
namespace state { Registered add(CLI::App& cmd); }
namespace log { Registered add(CLI::App& cmd); }
namespace waypoints { Registered add(CLI::App& cmd); }
namespace console { Registered add(CLI::App& cmd); }
namespace serve { Registered add(CLI::App& cmd); }
namespace token { Registered add(CLI::App& cmd); }
namespace plan { Registered add(CLI::App& cmd); }
namespace map { Registered add(CLI::App& cmd); }
namespace map_rooms { Registered add(CLI::App& cmd); }    // under map
namespace map_octomap { Registered add(CLI::App& cmd); }  // under map
namespace people { Registered add(CLI::App& cmd); }
namespace perceive { Registered add(CLI::App& cmd); }
namespace hazards { Registered add(CLI::App& cmd); }
namespace run { Registered add(CLI::App& cmd); }
namespace demo { Registered add(CLI::App& cmd); }
// clang-format on
}  // namespace commands

}  // namespace hestia::controller
