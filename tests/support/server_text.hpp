// What an in-process `run_server` writes to its stdout or stderr, for the
// tests and fuzz targets that run the server on a thread of their own.
//
// Contract: every write is appended whole under one mutex (as std::cerr's
// are), so the server's threads may write while a test thread reads;
// wait_port() blocks the caller until the start line
// ("... on http://127.0.0.1:PORT ...") has been written, end() was called,
// or the limit passed. Keeps at most `cap` bytes (the rest is dropped), so
// a long fuzzing process's log stays bounded. Throws nothing of its own.
#pragma once

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <regex>
#include <streambuf>
#include <string>

namespace hestia::testing {

class ServerText final : public std::streambuf {
 public:
  explicit ServerText(std::size_t cap = std::string::npos) : cap_(cap) {}

  // The port of the first start line written since the last clear(); 0 if
  // none came within `limit`, or end() was called before it.
  int wait_port(std::chrono::milliseconds limit) {
    static const std::regex url(R"(on http://127\.0\.0\.1:([0-9]+))");
    std::unique_lock lock(mu_);
    std::smatch m;
    cv_.wait_for(lock, limit, [&] { return std::regex_search(text_, m, url) || ended_; });
    return m.empty() ? 0 : std::stoi(m[1]);
  }
  // The server has returned (or failed to start): waiters stop waiting.
  void end() {
    std::lock_guard lock(mu_);
    ended_ = true;
    cv_.notify_all();
  }
  std::string text() const {
    std::lock_guard lock(mu_);
    return text_;
  }
  // For a restart: forget what was written, and that the server ended.
  void clear() {
    std::lock_guard lock(mu_);
    text_.clear();
    ended_ = false;
  }

 protected:
  int_type overflow(int_type c) override {
    if (c == traits_type::eof()) return traits_type::not_eof(c);
    const char ch = traits_type::to_char_type(c);
    xsputn(&ch, 1);
    return c;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    std::lock_guard lock(mu_);
    const std::size_t room = text_.size() < cap_ ? cap_ - text_.size() : 0;
    text_.append(s, std::min(room, static_cast<std::size_t>(n)));
    cv_.notify_all();
    return n;
  }

 private:
  const std::size_t cap_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::string text_;
  bool ended_ = false;
};

}  // namespace hestia::testing
