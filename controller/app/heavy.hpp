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
// Where: the table of subcommands (dispatch.cpp) marks each light, heavy,
// or heavy only with certain options; the dispatcher, and nothing else,
// forwards. How a heavy command's file is compiled for each binary:
// subcommand.hpp. If hestia-full cannot be found or started the dispatcher
// prints why and what to do, and exits 1.
#pragma once

namespace hestia::controller::serve {
// hestia-full only (serve/heavy_handlers.cpp; main.cpp calls it first): the
// handlers of `hestia serve`'s GET /api/v1/plan and POST
// /api/v1/observations/cloud into the server's registry
// (serve/heavy_endpoints.hpp). Without them those routes answer 501.
void register_heavy_endpoints();
}  // namespace hestia::controller::serve
