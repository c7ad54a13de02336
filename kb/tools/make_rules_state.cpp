// hestia-rules-state OUT: start the engine from the rule sources and save
// it as a SWI-Prolog state that later starts skip the compiling with (see
// Engine::rules_state()). Run by the build; exit 1 with the reason if the
// rules do not load or the state cannot be written.
#include <cstdlib>
#include <iostream>

#include "hestia/kb/engine.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: hestia-rules-state OUT.prc\n";
    return 1;
  }
  setenv("HESTIA_RULES_STATE", "", 1);  // build from the sources, never from an old state
  try {
    hestia::kb::Engine::instance().save_rules_state(argv[1]);
  } catch (const std::exception& e) {
    std::cerr << "hestia-rules-state: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
