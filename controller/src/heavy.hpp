// Two executables, one command line.
//
// `hestia` is what users run. It links the knowledge base, the console and
// the commands over them, and nothing else, so that it starts in the time
// of a plain swipl (issue #4: console start-up <= 2x `swipl -q -g halt`).
// Commands whose work needs OpenCV, OMPL, OctoMap or PCL (plan, map, ...)
// are registered in `hestia` too -- their options and --help cost nothing
// -- but run in `hestia-full`, installed beside it, which links everything:
// `hestia` replaces itself with `hestia-full` and the same arguments (as
// git does with its git-* programs). Loading those shared libraries costs
// more than 100 ms before main() even starts; that is the whole reason.
//
// Contract: the forwarding functions (forward_heavy.cpp, linked into
// `hestia` only) never return on success: the process becomes hestia-full.
// If hestia-full cannot be found or started they print why and what to do
// on `err` and return kInputError. Not thread-safe (called once, from the
// CLI's thread).
#pragma once

#include <iosfwd>
#include <vector>

namespace hestia::controller {

// argv as run_cli() received it (cli.cpp keeps it).
const std::vector<const char*>& command_line();

// Replaces this process with hestia-full and the remembered arguments.
int run_in_full_binary(std::ostream& out, std::ostream& err);

}  // namespace hestia::controller
