// The interactive front end of `hestia console`: libedit (BSD licence)
// through its readline-compatible API.
#include <editline/readline.h>
#include <signal.h>
#include <termios.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>
#include <vector>

#include "console_internal.hpp"

namespace hestia::controller::console {
namespace {

namespace fs = std::filesystem;

// Completion candidates: set before each readline() call; libedit's
// callbacks are plain functions.
std::vector<std::string> g_commands;
std::vector<std::string> g_names;
const std::vector<std::string>* g_candidates = nullptr;

char* next_candidate(const char* text, int state) {
  static std::size_t index;
  if (state == 0) index = 0;
  const std::size_t n = std::strlen(text);
  while (g_candidates && index < g_candidates->size()) {
    const std::string& c = (*g_candidates)[index++];
    if (c.compare(0, n, text) == 0) return strdup(c.c_str());
  }
  return nullptr;
}

char** complete(const char* text, int start, int /*end*/) {
  rl_attempted_completion_over = 1;  // never fall back to file names
  bool first_word = true;
  for (int i = 0; i < start && rl_line_buffer && rl_line_buffer[i]; ++i)
    if (rl_line_buffer[i] != ' ' && rl_line_buffer[i] != '\t') first_word = false;
  g_candidates = first_word ? &g_commands : &g_names;
  return rl_completion_matches(text, next_candidate);
}

fs::path history_path(const ConsoleArgs& a) {
  if (!a.history_file.empty()) return a.history_file;
  const char* xdg = std::getenv("XDG_DATA_HOME");
  const char* home = std::getenv("HOME");
  fs::path base = xdg && *xdg ? fs::path(xdg) : home && *home ? fs::path(home) / ".local" / "share" : fs::path(".");
  return base / "hestia" / "console_history";
}

// One key from the terminal, without waiting for Enter.
int read_key() {
  termios old{};
  if (tcgetattr(STDIN_FILENO, &old) != 0) return '\n';
  termios raw = old;
  raw.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));
  raw.c_cc[VMIN] = 1;
  raw.c_cc[VTIME] = 0;
  tcsetattr(STDIN_FILENO, TCSANOW, &raw);
  unsigned char c = '\n';
  const ssize_t n = ::read(STDIN_FILENO, &c, 1);
  tcsetattr(STDIN_FILENO, TCSANOW, &old);
  return n == 1 ? c : '\n';
}

volatile sig_atomic_t g_interrupted = 0;
void on_sigint(int) { g_interrupted = 1; }

}  // namespace

int run_interactive(Session& s, const ConsoleArgs& a, std::ostream& out) {
  g_commands.clear();
  for (const auto& c : commands())
    if (std::string(c.name) != "GOAL.") g_commands.push_back(c.name);
  g_names = s.names();

  const fs::path hist = history_path(a);
  std::error_code ec;
  fs::create_directories(hist.parent_path(), ec);
  const std::string hist_s = hist.string();
  rl_readline_name = "hestia";
  rl_attempted_completion_function = complete;
  using_history();
  stifle_history(1000);
  read_history(hist_s.c_str());

  s.want_more = [&out] {
    for (;;) {
      const int k = read_key();
      if (k == ';' || k == 'n' || k == ' ' || k == '\t') return true;
      if (k == '\n' || k == '\r' || k == '.' || k == 'c' || k == 'a' || k == 4) return false;
      out << "\n(`;` next solution, Enter stop) " << std::flush;
    }
  };

  // Ctrl-C would end the process (and its Prolog engine) mid-goal: it only
  // abandons the line being typed; goals are stopped by their limits, and
  // Ctrl-D or `quit` leaves.
  struct sigaction sa {};
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  out << "Hestia console. `help` lists the commands; Prolog goals end with `.`; Ctrl-D leaves.\n" << std::flush;
  std::string pending;
  for (;;) {
    out << std::flush;
    g_interrupted = 0;
    char* raw = readline(pending.empty() ? "hestia> " : "|    ");
    if (!raw && g_interrupted) {  // Ctrl-C: drop the line (and a goal being typed)
      out << "\n";
      pending.clear();
      continue;
    }
    if (!raw) {
      out << "\n";
      break;
    }
    std::string line(raw);
    std::free(raw);
    if (!trim(line).empty()) {
      add_history(line.c_str());
      write_history(hist_s.c_str());
    }
    if (!pending.empty()) {
      pending += "\n" + line;
      if (goal_complete(pending)) {
        s.goal(pending);
        pending.clear();
      }
      continue;
    }
    bool go_on = true;
    switch (classify(line)) {
      case LineKind::Blank:
        break;
      case LineKind::Command: {
        const std::string first = trim(line).substr(0, trim(line).find_first_of(" \t"));
        go_on = s.command(line);
        if (first == "reload" || first == "open" || first == "close") g_names = s.names();
        break;
      }
      case LineKind::Goal:
        if (goal_complete(line))
          s.goal(line);
        else
          pending = line;
        break;
      case LineKind::Unknown: {
        const std::string t = trim(line);
        s.input_error("unknown_command",
                      "unknown command '" + t.substr(0, t.find_first_of(" \t")) + "'; `help` lists the commands");
        break;
      }
    }
    if (!go_on) break;
  }
  write_history(hist_s.c_str());
  return s.any_failed() ? kInputError : kOk;
}

}  // namespace hestia::controller::console
