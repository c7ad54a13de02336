// A `hestia serve` child process for the service's end-to-end tests and
// benchmarks: the real binary (HESTIA_BIN) on a free port (port 0, read
// back from its start line), XDG_DATA_HOME inside the test's folder; and a
// client of its event stream (GET /api/v1/events) on a thread of its own.
#pragma once

#include <httplib.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <regex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "run_hestia.hpp"

namespace hestia::testing {

// A `hestia serve` child process, killed (SIGKILL) if still running when destroyed.
class Server {
 public:
  Server(const std::filesystem::path& dir, std::vector<std::string> args) : err_(dir / "serve.err") {
    args.insert(args.begin(), {HESTIA_BIN, "serve", "--listen", "127.0.0.1:0"});
    // The controller loop only where a test asks for it (--sim, --robot,
    // --controller): the house's tasks on the real clock would add
    // decisions and poses to the log and the stream whenever a test runs
    // near one of the thesis house's task times.
    bool loop_asked = false;
    for (const auto& a : args) loop_asked |= a == "--sim" || a == "--robot" || a == "--controller";
    if (!loop_asked) args.insert(args.end(), {"--controller", "off"});
    // And from the light binary unless a test asks for the heavy routes:
    // hestia-full's start (its 314 libraries) costs each server seconds
    // under load and under ASan.
    bool heavy_asked = false;
    for (const auto& a : args) heavy_asked |= a == "--heavy-routes";
    if (!heavy_asked) args.insert(args.end(), {"--heavy-routes", "off"});
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, (dir / "serve.out").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_addopen(&fa, 2, err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    std::string xdg = "XDG_DATA_HOME=" + (dir / "xdg").string();
    std::vector<std::string> env_store;
    for (char** e = environ; *e; ++e)
      if (std::string_view(*e).substr(0, 14) != "XDG_DATA_HOME=") env_store.emplace_back(*e);
    env_store.push_back(xdg);
    std::vector<char*> envp;
    for (auto& e : env_store) envp.push_back(e.data());
    envp.push_back(nullptr);
    if (posix_spawn(&pid_, HESTIA_BIN, &fa, nullptr, argv.data(), envp.data()) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
  }
  ~Server() {
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  // The port from "hestia: serving ... on http(s)://127.0.0.1:PORT (Ctrl-C
  // stops)", or 0 if the process ended or 60 s passed first. (The server
  // runs in hestia-full, whose libraries took 15 s to load on this machine
  // at a load average of 20: docs/benchmarks.md.)
  int wait_port() {
    static const std::regex line(R"(serving .* on https?://127\.0\.0\.1:([0-9]+) \(Ctrl-C stops\))");
    for (int i = 0; i < 6000; ++i) {
      std::smatch m;
      const std::string text = slurp(err_);
      if (std::regex_search(text, m, line)) return std::stoi(m[1]);
      if (exited_now()) return 0;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return 0;
  }
  // Sends `sig` and waits (up to 10 s) for the exit code; -1 if it did not end.
  int stop(int sig = SIGTERM) {
    ::kill(pid_, sig);
    for (int i = 0; i < 1000; ++i) {
      if (exited_now()) return code_;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return -1;
  }
  int wait_exit() { return stop(0); }
  std::string err() const { return slurp(err_); }
  pid_t pid() const { return pid_; }  // for /proc/PID (the load benchmark's CPU and memory)

 private:
  bool exited_now() {
    if (reaped_) return true;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) != pid_) return false;
    reaped_ = true;
    code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return true;
  }
  std::filesystem::path err_;
  pid_t pid_ = -1;
  bool reaped_ = false;
  int code_ = -1;
};

// One Server-Sent Event as a client sees it: its fields, and when the
// client had it whole.
struct SseEvent {
  std::string id, event, data;
  std::chrono::steady_clock::time_point at;
  std::chrono::system_clock::time_point wall;  // `at` on the wall clock, to compare with a record's time
};

// GET `path` (default /api/v1/events) read as a stream on a thread of its
// own: the status, the raw text so far and the events parsed from it.
// Destroying it closes the connection.
class EventStream {
 public:
  using Clock = std::chrono::steady_clock;

  EventStream(int port, const std::string& token, httplib::Headers headers = {},
              std::string path = "/api/v1/events")
      : client_("127.0.0.1", port) {
    client_.set_read_timeout(30, 0);
    if (!token.empty()) client_.set_bearer_token_auth(token.c_str());
    thread_ = std::thread([this, headers = std::move(headers), path = std::move(path)] {
      const auto r = client_.Get(
          path.c_str(), headers,
          [this](const httplib::Response& res) {
            std::lock_guard lock(mu_);
            status_ = res.status;
            content_type_ = res.get_header_value("Content-Type");
            cv_.notify_all();
            return true;
          },
          [this](const char* data, std::size_t n) {
            take(std::string(data, n));
            return true;
          });
      std::lock_guard lock(mu_);
      ended_ = true;
      cv_.notify_all();
    });
  }
  ~EventStream() {
    client_.stop();
    thread_.join();
  }
  EventStream(const EventStream&) = delete;
  EventStream& operator=(const EventStream&) = delete;

  // The HTTP status once the headers came (0 if not within `timeout`).
  int status(std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
    std::unique_lock lock(mu_);
    cv_.wait_for(lock, timeout, [&] { return status_ != 0 || ended_; });
    return status_;
  }
  std::string content_type() {
    std::lock_guard lock(mu_);
    return content_type_;
  }
  // The first event after the first `skip` that satisfies `pred`, waiting
  // up to `timeout` for it.
  std::optional<SseEvent> wait_for(const std::function<bool(const SseEvent&)>& pred,
                                   std::chrono::milliseconds timeout, std::size_t skip = 0) {
    std::unique_lock lock(mu_);
    std::optional<SseEvent> found;
    cv_.wait_for(lock, timeout, [&] {
      for (std::size_t i = skip; i < events_.size(); ++i)
        if (pred(events_[i])) {
          found = events_[i];
          return true;
        }
      return ended_;
    });
    return found;
  }
  // Waits until `n` events came (or the stream ended, or `timeout`); all so far.
  std::vector<SseEvent> wait_count(std::size_t n, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mu_);
    cv_.wait_for(lock, timeout, [&] { return events_.size() >= n || ended_; });
    return events_;
  }
  // Waits until the raw text holds `needle`; true if it does.
  bool wait_text(const std::string& needle, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mu_);
    return cv_.wait_for(lock, timeout, [&] { return text_.find(needle) != std::string::npos; });
  }
  // Waits until the server ended the response; true if it did.
  bool wait_end(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mu_);
    return cv_.wait_for(lock, timeout, [&] { return ended_; });
  }
  std::vector<SseEvent> events() {
    std::lock_guard lock(mu_);
    return events_;
  }
  std::string text() {
    std::lock_guard lock(mu_);
    return text_;
  }

 private:
  // Appends a chunk and parses every frame it completes (frames end with
  // an empty line; ": ..." lines are comments; a frame with data is an event).
  void take(const std::string& chunk) {
    const auto now = Clock::now();
    const auto wall = std::chrono::system_clock::now();
    std::lock_guard lock(mu_);
    text_ += chunk;
    for (std::size_t end; (end = text_.find("\n\n", parsed_)) != std::string::npos; parsed_ = end + 2) {
      SseEvent ev;
      ev.at = now;
      ev.wall = wall;
      bool data = false;
      std::size_t pos = parsed_;
      while (pos < end) {
        const std::size_t nl = std::min(text_.find('\n', pos), end);
        const std::string line = text_.substr(pos, nl - pos);
        pos = nl + 1;
        const auto colon = line.find(':');
        if (colon == 0 || colon == std::string::npos) continue;
        const std::string field = line.substr(0, colon);
        std::string value = line.substr(colon + 1);
        if (!value.empty() && value[0] == ' ') value.erase(0, 1);
        if (field == "id") ev.id = value;
        if (field == "event") ev.event = value;
        if (field == "data") {
          ev.data += (data ? "\n" : "") + value;
          data = true;
        }
      }
      if (data) events_.push_back(ev);
    }
    cv_.notify_all();
  }

  httplib::Client client_;
  std::thread thread_;
  std::mutex mu_;
  std::condition_variable cv_;
  int status_ = 0;
  bool ended_ = false;
  std::string content_type_, text_;
  std::size_t parsed_ = 0;
  std::vector<SseEvent> events_;
};

}  // namespace hestia::testing
