// hestia and hestia-full: see cli.hpp and heavy.hpp. Compiled once per
// executable, with HESTIA_FULL_BINARY 0 or 1.
#include <iostream>

#include "cli.hpp"
#if HESTIA_FULL_BINARY
#include "heavy.hpp"
#endif

int main(int argc, char** argv) {
  using hestia::controller::Binary;
#if HESTIA_FULL_BINARY
  hestia::controller::serve::register_heavy_endpoints();  // hestia serve's plan and cloud routes
#endif
  return hestia::controller::run_cli(argc, argv, std::cout, std::cerr,
                                     HESTIA_FULL_BINARY ? Binary::Full : Binary::Light);
}
