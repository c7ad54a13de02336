// Running the real hestia binary from tests, as a user would: no shell,
// stdin from /dev/null, stdout and stderr captured separately, and the
// default state file kept inside the test's own folder (XDG_DATA_HOME).
#pragma once

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

extern char** environ;

namespace hestia::testing {

struct Run {
  bool started = false;
  bool exited = false;  // false: killed by a signal
  int code = -1;        // the exit code, or 128 + the signal number
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `bin args...` with its output captured in files under `dir`, stdin
// read from `input` (not a terminal), and XDG_DATA_HOME set to dir/xdg so
// that no test touches the user's state. `extra_env` entries (NAME=value)
// are added to the environment, replacing an inherited NAME.
inline Run run_program(const std::string& bin, std::vector<std::string> args, const std::filesystem::path& dir,
                       const std::filesystem::path& input = "/dev/null",
                       const std::vector<std::string>& extra_env = {}) {
  args.insert(args.begin(), bin);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_store;
  auto overridden = [&](std::string_view e) {
    if (e.substr(0, 14) == "XDG_DATA_HOME=") return true;
    for (const std::string& x : extra_env) {
      const auto eq = x.find('=');
      if (eq != std::string::npos && e.substr(0, eq + 1) == std::string_view(x).substr(0, eq + 1)) return true;
    }
    return false;
  };
  for (char** e = environ; *e; ++e)
    if (!overridden(*e)) env_store.emplace_back(*e);
  env_store.push_back("XDG_DATA_HOME=" + (dir / "xdg").string());
  env_store.insert(env_store.end(), extra_env.begin(), extra_env.end());
  std::vector<char*> envp;
  for (auto& e : env_store) envp.push_back(e.data());
  envp.push_back(nullptr);

  const std::filesystem::path out = dir / "stdout", err = dir / "stderr";
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&fa, 0, input.c_str(), O_RDONLY, 0);
  pid_t pid = 0;
  Run r;
  const int rc = posix_spawn(&pid, bin.c_str(), &fa, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return r;
  r.started = true;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.exited = WIFEXITED(status);
  r.code = r.exited ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

// The terminal column (from 0) at which byte `pos` of the UTF-8 `line`
// is shown, for the tests of tables aligned by display width: every code
// point counts 1, which holds for the precomposed Latin letters of the
// test houses (salón, María, puerta_ñ). npos stays npos.
inline std::size_t display_column(const std::string& line, std::size_t pos) {
  if (pos == std::string::npos) return pos;
  std::size_t col = 0;
  for (std::size_t i = 0; i < pos && i < line.size(); ++i)
    if ((static_cast<unsigned char>(line[i]) & 0xC0) != 0x80) ++col;
  return col;
}

// The lines of `text` that contain `needle`.
inline std::vector<std::string> lines_with(const std::string& text, const std::string& needle) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (l.find(needle) != std::string::npos) out.push_back(l);
  return out;
}

}  // namespace hestia::testing
