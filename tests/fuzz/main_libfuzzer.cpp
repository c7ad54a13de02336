// The libFuzzer entry point of a fuzz target (HESTIA_FUZZ=ON builds).
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hestia_fuzz_one(data, size);
  return 0;
}
