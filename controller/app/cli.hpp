// The `hestia` command line: one binary, one subcommand per job.
//
// Contract
// - run_cli() never throws and never exits the process: every error is
//   reported on `err` (and, with --json, as a JSON object on `out`) and
//   mapped to an exit code here, the one boundary where hestia::kb
//   exceptions become codes:
//     0  success
//     1  usage or input error (bad option, unknown node, invalid facts)
//     2  no answer (no route, a query with no solution)
// - Output on `out` is the answer only; diagnostics and warnings go to
//   `err`, so `--json` output can be piped as is.
// - Not thread-safe: call from one thread at a time (the knowledge base
//   behind it is a per-process singleton).
#pragma once

#include <iosfwd>

namespace hestia::controller {

enum ExitCode : int { kOk = 0, kInputError = 1, kNoAnswer = 2 };

// Which executable is running (heavy.hpp): the light `hestia` hands heavy
// commands to `hestia-full`.
enum class Binary { Light, Full };

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err, Binary binary);

}  // namespace hestia::controller
