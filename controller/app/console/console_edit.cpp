// The interactive front end of `hestia console`: libedit (BSD licence)
// through its readline-compatible API.
#include <editline/readline.h>
#include <pthread.h>
#include <semaphore.h>
#include <signal.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "console_internal.hpp"
#include "hestia/kb/engine.hpp"

namespace hestia::controller::console {
namespace {

namespace fs = std::filesystem;

// Completion candidates: set before each readline() call; libedit's
// callbacks are plain functions. The first word of a line completes to a
// command or a predicate (`rou` -> `route` and `route(`); later words of a
// command to node, door and person names; later words of a goal (and goal
// continuation lines) to predicates and names.
std::vector<std::string> g_commands;  // commands, then predicates
std::vector<std::string> g_names;
std::vector<std::string> g_goal_words;  // predicates, then names
bool g_continuing = false;              // reading a goal's continuation line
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
  const std::string before =
      std::string(rl_line_buffer ? rl_line_buffer : "").substr(0, start > 0 ? static_cast<std::size_t>(start) : 0);
  const bool first_word = !g_continuing && trim(before).empty();
  if (first_word)
    g_candidates = &g_commands;
  else
    g_candidates = !g_continuing && classify(before + "x") == LineKind::Command ? &g_names : &g_goal_words;
  char** m = rl_completion_matches(text, next_candidate);
  // `route(` is followed by its arguments, not by a blank. (m[0] is what
  // replaces the word: the one match, or the matches' common prefix.)
  rl_completion_append_character = m && m[0] && *m[0] && m[0][std::strlen(m[0]) - 1] == '(' ? '\0' : ' ';
  return m;
}

// Names inside goals are words of letters, digits and `_`.
char g_word_breaks[] = " \t\n\"\\'`@$><=;|&{}()[],+-*/^:";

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
void on_sigint(int) {
  g_interrupted = 1;
  Interrupter::notify();
}

// One history entry for a goal typed over several lines: joined by blanks,
// so that Up recalls it as one editable line, unless a line break matters
// in it (a `%` comment, or a quoted text that may span lines).
std::string history_text(const std::vector<std::string>& lines) {
  std::string joined;
  bool keep_breaks = false;
  for (const auto& l : lines)
    if (l.find_first_of("%'\"`") != std::string::npos) keep_breaks = true;
  for (const auto& l : lines) {
    const std::string t = keep_breaks ? l : trim(l);
    if (t.empty()) continue;
    joined += (joined.empty() ? "" : keep_breaks ? "\n" : " ") + t;
  }
  return joined;
}

// The interrupter's state is process-wide: notify() runs in a signal
// handler and finds it through these.
sem_t g_wake;
std::atomic<bool> g_armed{false};

}  // namespace

struct Interrupter::Impl {
  int goal_thread = 0;  // the Prolog thread that runs goals
  std::mutex mutex;       // armed state and sends, between the two threads
  bool armed = false, sent = false;
  std::atomic<bool> stopping{false};
  std::thread watcher;

  void watch() {
    while (!stopping) {
      if (sem_wait(&g_wake) != 0) continue;  // EINTR
      if (stopping) break;
      std::lock_guard lock(mutex);
      if (!armed || sent) continue;
      try {
        kb::Engine::instance().interrupt(goal_thread);
        sent = true;
      } catch (const kb::Error&) {  // the thread is gone: nothing to stop
      }
    }
  }
};

Interrupter::Interrupter() : impl_(std::make_unique<Impl>()) {
  impl_->goal_thread = kb::Engine::instance().thread_id();
  sem_init(&g_wake, 0, 0);
  // The watcher never takes SIGINT itself (the handler must run where it can
  // interrupt a read at the prompt): it starts with SIGINT blocked.
  sigset_t block, old;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  pthread_sigmask(SIG_BLOCK, &block, &old);
  impl_->watcher = std::thread([this] { impl_->watch(); });
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
}

Interrupter::~Interrupter() {
  g_armed = false;
  impl_->stopping = true;
  sem_post(&g_wake);
  impl_->watcher.join();
  sem_destroy(&g_wake);
}

void Interrupter::arm() {
  std::lock_guard lock(impl_->mutex);
  impl_->armed = true;
  impl_->sent = false;
  // A Ctrl-C pressed before this goal started counts for nothing.
  while (sem_trywait(&g_wake) == 0) {
  }
  g_armed = true;
}

bool Interrupter::disarm() {
  bool sent;
  {
    std::lock_guard lock(impl_->mutex);
    g_armed = false;
    impl_->armed = false;
    sent = impl_->sent;
    impl_->sent = false;
  }
  // The throw may still wait for this thread's next Prolog call: take it
  // now, where it is expected.
  if (sent) kb::Engine::instance().take_interrupt();
  return sent;
}

void Interrupter::notify() {
  if (g_armed) sem_post(&g_wake);
}

int run_interactive(Session& s, const ConsoleArgs& a, std::ostream& out) {
  std::vector<std::string> predicates;
  auto refresh_words = [&](bool facts_changed) {
    if (facts_changed) predicates = s.predicates();
    g_names = s.names();
    g_commands.clear();
    for (const auto& c : commands())
      if (std::string(c.name) != "GOAL.") g_commands.push_back(c.name);
    g_commands.insert(g_commands.end(), predicates.begin(), predicates.end());
    g_goal_words = predicates;
    g_goal_words.insert(g_goal_words.end(), g_names.begin(), g_names.end());
  };
  refresh_words(true);
  Interrupter interrupter;
  s.interrupter = &interrupter;

  const fs::path hist = history_path(a);
  std::error_code ec;
  fs::create_directories(hist.parent_path(), ec);
  const std::string hist_s = hist.string();
  rl_readline_name = "hestia";
  rl_attempted_completion_function = complete;
  rl_basic_word_break_characters = g_word_breaks;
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

  // Ctrl-C never ends the session (as in psql): at the prompt it abandons
  // the line being typed (and a goal being continued); during a goal it
  // stops the goal (Interrupter); while an answer waits for `;` it is
  // Enter. Ctrl-D or `quit` leaves, with exit code 0.
  struct sigaction sa {};
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  out << "Hestia console. `help` lists the commands; Prolog goals end with `.`; Ctrl-D leaves.\n" << std::flush;
  std::string pending;
  std::vector<std::string> pending_lines;  // the goal's lines, for its history entry
  int ctrl_c_in_a_row = 0;
  auto remember = [&](const std::string& text) {
    if (trim(text).empty()) return;
    add_history(text.c_str());
    write_history(hist_s.c_str());
  };
  for (;;) {
    out << std::flush;
    g_interrupted = 0;
    g_continuing = !pending.empty();
    char* raw = readline(pending.empty() ? "hestia> " : "|    ");
    if (!raw && g_interrupted) {  // Ctrl-C: drop the line (and a goal being typed)
      out << "\n";
      // The second Ctrl-C in a row (nothing typed is left to drop) says
      // how to leave instead of leaving.
      if (++ctrl_c_in_a_row >= 2) out << "(`quit` or Ctrl-D leaves the console)\n";
      pending.clear();
      pending_lines.clear();
      continue;
    }
    if (!raw) {
      out << "\n";
      break;
    }
    ctrl_c_in_a_row = 0;
    std::string line(raw);
    std::free(raw);
    if (!pending.empty()) {
      pending += "\n" + line;
      pending_lines.push_back(line);
      if (goal_complete(pending)) {
        remember(history_text(pending_lines));
        pending_lines.clear();
        s.goal(pending);
        pending.clear();
      }
      continue;
    }
    const LineKind kind = classify(line);
    if (kind != LineKind::Goal || goal_complete(line)) remember(line);
    bool go_on = true;
    switch (kind) {
      case LineKind::Blank:
        break;
      case LineKind::Command: {
        const std::string first = trim(line).substr(0, trim(line).find_first_of(" \t"));
        go_on = s.command(line);
        if (first == "reload" || first == "open" || first == "close") refresh_words(first == "reload");
        break;
      }
      case LineKind::Goal:
        if (goal_complete(line)) {
          s.goal(line);
        } else {
          pending = line;
          pending_lines = {line};
        }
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
  s.interrupter = nullptr;
  // A person at a terminal saw each error as it came; leaving is a success
  // (scripts, on a pipe, get exit code 1 for a failed command instead).
  return kOk;
}

}  // namespace hestia::controller::console
