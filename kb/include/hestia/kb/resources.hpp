// Where Hestia's data files are: the rule modules, their saved state, the
// bundled houses and the examples. No path is compiled in; they are found
// at run time, so the same binary works in its build tree and installed
// (cmake --install, the .deb) anywhere.
//
// Contract
// - resources() looks, in this order, and takes the first that applies:
//   1. $HESTIA_DATA_DIR, if set and not empty: a folder with the installed
//      layout (below). It must hold prolog/hestia.pl, else Error: an
//      override that points nowhere is a mistake, not a reason to look on.
//   2. <folder of the executable>/../share/hestia, if it holds
//      prolog/hestia.pl: the installed layout, e.g. /usr/bin/hestia and
//      /usr/share/hestia. The executable is /proc/self/exe.
//   3. hestia-resources.txt in the executable's folder or the nearest
//      folder above it: the build tree. CMake writes it at configure time
//      into the top of the build folder; it names each path on a line of
//      its own, `key=absolute path`, keys rules, rules_state, facts and
//      examples, and optionally people_cohort and people_model (lines
//      starting with # are comments).
//   Else it throws Error saying what it looked for and what to do.
// - The installed layout, under one folder D:
//     D/prolog/            the rule modules (hestia.pl loads the others)
//     D/hestia-rules.prc   their saved state (Engine::rules_state())
//     D/facts/             the bundled houses (thesis_house.pl first)
//     D/examples/          example houses and task scripts
//     D/people/cohort/     faces of people never enrolled, one folder per
//                          person (perception/people's background cohort)
//     D/people/model/      the face net's weights (third_party/face-models)
// - The finer overrides ($HESTIA_RULES_DIR, $HESTIA_RULES_STATE,
//   $HESTIA_FACTS_DIR, $HESTIA_SCRIPTS_DIR) are applied by their users
//   (Engine, hestia demo) on top of these.
// - Thread safety: resources() is computed once per process (the first
//   call that succeeds) and may be called from any thread.
#pragma once

#include <filesystem>
#include <string>

namespace hestia::kb {

struct Resources {
  std::filesystem::path rules;        // folder of the rule modules (hestia.pl)
  std::filesystem::path rules_state;  // saved rules state; may not exist
  std::filesystem::path facts;        // bundled houses
  std::filesystem::path examples;     // example houses and task scripts
  std::filesystem::path people_cohort;  // background faces; may not exist (empty: none)
  std::filesystem::path people_model;   // the face net's weights; may not exist (empty: none)
  std::string origin;                 // how they were found, for messages
};

// The process's resources (see the contract above). Throws Error
// (hestia/kb/engine.hpp).
const Resources& resources();

// The lookup itself, for an executable at `exe` and the value of
// $HESTIA_DATA_DIR (`data_dir`, empty when unset). Throws Error.
Resources find_resources(const std::filesystem::path& exe, const std::string& data_dir);

// The installed layout under `dir` (no check that it exists).
Resources installed_layout(const std::filesystem::path& dir, std::string origin);

}  // namespace hestia::kb
