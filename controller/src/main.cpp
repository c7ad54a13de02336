// hestia: see controller/include/hestia/controller/cli.hpp.
#include <iostream>

#include "hestia/controller/cli.hpp"

int main(int argc, char** argv) {
  return hestia::controller::run_cli(argc, argv, std::cout, std::cerr);
}
