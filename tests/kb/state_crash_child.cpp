// state_crash_child DB N [PREFIX]
//
// The writer half of the crash test (state_crash_test.cpp,
// state_stress.sh): opens the state store DB and sets doors PREFIX_a,
// PREFIX_b, PREFIX_c (PREFIX defaults to "door") in turn, N times in all,
// alternating closed and open for each door. After each set_door() has
// returned (the change is committed) it prints one line
//   ack <seq> <door> <state>
// to stdout and flushes, so the parent knows exactly which changes were
// acknowledged before it kills this process. Exits 0 after N changes, 2 on
// an error (message on stderr).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "hestia/kb/state_store.hpp"

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4) {
    std::fprintf(stderr, "usage: %s DB N [PREFIX]\n", argv[0]);
    return 2;
  }
  try {
    const long n = std::strtol(argv[2], nullptr, 10);
    const std::string prefix = argc == 4 ? argv[3] : "door";
    hestia::kb::StateStore store(argv[1]);
    static const char* const kSuffix[] = {"_a", "_b", "_c"};
    for (long i = 0; i < n; ++i) {
      const std::string door = prefix + kSuffix[i % 3];
      const char* state = (i / 3) % 2 == 0 ? "closed" : "open";
      const double now =
          std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
              .count();
      const auto seq = store.set_door({door, state, "crash_test", now});
      std::printf("ack %lld %s %s\n", static_cast<long long>(seq), door.c_str(), state);
      std::fflush(stdout);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "state_crash_child: %s\n", e.what());
    return 2;
  }
}
