// hestia and hestia-full: see cli.hpp and heavy.hpp. Compiled once per
// executable, with HESTIA_FULL_BINARY 0 or 1.
#include <iostream>

#include "cli.hpp"

int main(int argc, char** argv) {
  using hestia::controller::Binary;
  return hestia::controller::run_cli(argc, argv, std::cout, std::cerr,
                                     HESTIA_FULL_BINARY ? Binary::Full : Binary::Light);
}
