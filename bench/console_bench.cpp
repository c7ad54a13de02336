// Start-up of `hestia console` to its first prompt (in a pseudo-terminal,
// as a user sees it) against `swipl -q -g halt`, in the same run.
// Target (issue 4): console start-up <= 2x swipl's.
//
//   console_bench --benchmark_min_time=2
#include <benchmark/benchmark.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

extern char** environ;

namespace {

std::string temp_dir() {
  static const std::string d = [] {
    auto p = std::filesystem::temp_directory_path() / ("hestia_console_bench_" + std::to_string(::getpid()));
    std::filesystem::create_directories(p);
    return p.string();
  }();
  return d;
}

// Runs the console in a pty until "hestia> " appears, then ends it.
void BM_ConsoleToFirstPrompt(benchmark::State& state) {
  const std::string dir = temp_dir();
  std::vector<std::string> args{HESTIA_BIN, "console", "--state", dir + "/state.db", "--history", dir + "/hist"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  for (auto _ : state) {
    int fd = -1;
    const pid_t pid = forkpty(&fd, nullptr, nullptr, nullptr);
    if (pid == 0) {
      execv(argv[0], argv.data());
      _exit(127);
    }
    std::string seen;
    bool ok = false;
    while (!ok) {
      pollfd p{fd, POLLIN, 0};
      if (poll(&p, 1, 10000) <= 0) break;
      char buf[4096];
      const ssize_t n = read(fd, buf, sizeof buf);
      if (n <= 0) break;
      seen.append(buf, static_cast<std::size_t>(n));
      ok = seen.find("hestia> ") != std::string::npos;
    }
    state.PauseTiming();
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    close(fd);
    if (!ok) state.SkipWithError("no prompt");
    state.ResumeTiming();
  }
}
BENCHMARK(BM_ConsoleToFirstPrompt)->Unit(benchmark::kMillisecond)->UseRealTime();

// swipl -q -g halt: start, run nothing, exit.
void BM_SwiplQuietHalt(benchmark::State& state) {
  std::vector<std::string> args{"swipl", "-q", "-g", "halt"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  for (auto _ : state) {
    pid_t pid = 0;
    if (posix_spawnp(&pid, "swipl", nullptr, nullptr, argv.data(), environ) != 0) {
      state.SkipWithError("cannot run swipl");
      break;
    }
    int status = 0;
    waitpid(pid, &status, 0);
  }
}
BENCHMARK(BM_SwiplQuietHalt)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
