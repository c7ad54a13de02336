// The libFuzzer entry point of a fuzz target (HESTIA_FUZZ=ON builds).
//
// Hangs are caught here, not by libFuzzer's -timeout: that one is a
// SIGALRM every second, and SWI-Prolog turns a SIGALRM that lands in its
// code into a Prolog exception, or a crash when it lands in malloc (seen in
// the first runs). scripts/fuzz.sh runs with -timeout=0 and this watchdog
// thread aborts when one input has used more than HESTIA_FUZZ_HANG_S
// seconds (default 1, or what the target set: hang_limit_s()) of the process's CPU time, or 20 times that in wall
// time (an input that blocks); libFuzzer's SIGABRT handler then saves the
// input. CPU time, because on a shared machine (CI, helpers building) wall
// time per input varies tenfold with the load.
#include <signal.h>

#include <time.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "fuzz_support.hpp"

namespace {

double seconds_of(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

// When the running input started, on both clocks; wall 0: none running.
std::atomic<double> g_wall{0}, g_cpu{0};

void watchdog(double limit_s) {
  for (;;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const double wall = g_wall.load(), cpu = g_cpu.load();
    if (wall == 0) continue;
    const double used = seconds_of(CLOCK_PROCESS_CPUTIME_ID) - cpu;
    const double waited = seconds_of(CLOCK_MONOTONIC) - wall;
    if (used > limit_s || waited > 20 * limit_s) {
      std::fprintf(stderr, "hestia fuzz: hang: one input used %.2f s of CPU (limit %.1f s) in %.2f s\n", used,
                   limit_s, waited);
      std::abort();
    }
  }
}

}  // namespace

// Start-up (the engine and the default house, the face cascade) happens
// here, on an empty input, before the watchdog starts: under ASan on a busy
// machine it takes longer than a second, and it is not what is fuzzed.
// SWI-Prolog installs its own handlers for the fatal signals when it
// starts, and libFuzzer, which installs its handlers after this, leaves a
// signal alone that already has one: a crash would then be reported by
// Prolog and the input lost. So the handlers from before the engine start
// are put back (Prolog keeps SIGUSR2, its thread-signal alert).
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  static const int fatal[] = {SIGABRT, SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGINT, SIGTERM, SIGXFSZ, SIGALRM};
  struct sigaction before[sizeof fatal / sizeof fatal[0]];
  for (std::size_t i = 0; i < sizeof fatal / sizeof fatal[0]; ++i) sigaction(fatal[i], nullptr, &before[i]);
  hestia_fuzz_one(nullptr, 0);
  for (std::size_t i = 0; i < sizeof fatal / sizeof fatal[0]; ++i) sigaction(fatal[i], &before[i], nullptr);
  const char* env = std::getenv("HESTIA_FUZZ_HANG_S");
  const double limit = env && *env ? std::atof(env) : hestia::fuzz::hang_limit_s();
  std::thread(watchdog, limit > 0 ? limit : 1.0).detach();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  g_cpu.store(seconds_of(CLOCK_PROCESS_CPUTIME_ID));
  g_wall.store(seconds_of(CLOCK_MONOTONIC));
  hestia_fuzz_one(data, size);
  g_wall.store(0);
  return 0;
}
