#include "limits.hpp"

#include <fcntl.h>
#include <linux/tcp.h>  // struct tcp_info with tcpi_bytes_received (glibc's netinet/tcp.h lacks it)
#include <netinet/in.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "errors.hpp"

namespace hestia::controller::serve {
namespace {

// The connection the calling thread serves (a Watched scope), if any.
struct Current {
  ConnectionWatch* watch = nullptr;
  std::uint64_t id = 0;
};
thread_local Current current;

// Bytes the server has read from the socket: what the kernel received
// less what waits unread (a client may send its body with its headers,
// before httplib has read them); 0 if the kernel cannot say. Received is
// asked first: a byte coming in between makes this smaller, never larger.
std::uint64_t bytes_read(int fd) {
  tcp_info info{};
  socklen_t len = sizeof info;
  if (::getsockopt(fd, IPPROTO_TCP, TCP_INFO, &info, &len) != 0) return 0;
  int unread = 0;
  if (::ioctl(fd, FIONREAD, &unread) != 0 || unread < 0) return 0;
  const auto waiting = static_cast<std::uint64_t>(unread);
  return info.tcpi_bytes_received > waiting ? info.tcpi_bytes_received - waiting : 0;
}

constexpr std::uint64_t kNoBudget = ~std::uint64_t{0};

}  // namespace

ConnectionWatch::ConnectionWatch(Options o) : o_(o), thread_([this] { run(); }) {}

ConnectionWatch::~ConnectionWatch() {
  {
    std::lock_guard lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
  for (auto& [id, c] : conns_) ::close(c.fd);
}

ConnectionWatch::Watched::Watched(ConnectionWatch& w, int fd) : w_(w) {
  Conn c;
  c.fd = ::fcntl(fd, F_DUPFD_CLOEXEC, 0);
  std::lock_guard lock(w_.mu_);
  id_ = w_.next_id_++;
  if (c.fd >= 0) {
    w_.arm(c, Clock::now() + w_.o_.deadline, w_.o_.header_bytes);
    w_.conns_.emplace(id_, c);
  }
  current = {&w_, id_};
}

ConnectionWatch::Watched::~Watched() {
  current = {};
  std::lock_guard lock(w_.mu_);
  const auto it = w_.conns_.find(id_);
  if (it == w_.conns_.end()) return;
  ::close(it->second.fd);
  w_.conns_.erase(it);
}

void ConnectionWatch::arm(Conn& c, Clock::time_point deadline, std::uint64_t budget) {
  c.phase = Phase::Reading;
  c.deadline = deadline;
  c.base = bytes_read(c.fd);
  c.budget = budget;
}

void ConnectionWatch::headers_read(std::uint64_t body_bytes) {
  if (!current.watch) return;
  ConnectionWatch& w = *current.watch;
  std::lock_guard lock(w.mu_);
  const auto it = w.conns_.find(current.id);
  if (it == w.conns_.end() || it->second.phase != Phase::Reading) return;
  // The same deadline; a new budget from here for the body.
  Conn& c = it->second;
  c.base = bytes_read(c.fd);
  c.budget = body_bytes > kNoBudget - w.o_.header_bytes ? kNoBudget : body_bytes + w.o_.header_bytes;
}

void ConnectionWatch::request_read() {
  if (!current.watch) return;
  ConnectionWatch& w = *current.watch;
  std::lock_guard lock(w.mu_);
  const auto it = w.conns_.find(current.id);
  if (it != w.conns_.end()) it->second.phase = Phase::Answering;
}

void ConnectionWatch::answered(bool streaming) {
  if (!current.watch) return;
  ConnectionWatch& w = *current.watch;
  std::lock_guard lock(w.mu_);
  const auto it = w.conns_.find(current.id);
  if (it == w.conns_.end()) return;
  if (it->second.closing)
    w.arm(it->second, Clock::now() + std::chrono::seconds(1), 0);
  else if (streaming)
    it->second.phase = Phase::Streaming;
  else
    w.arm(it->second, Clock::now() + w.o_.keep_alive + w.o_.deadline, w.o_.header_bytes);
}

void ConnectionWatch::close_after_answer() {
  if (!current.watch) return;
  ConnectionWatch& w = *current.watch;
  std::lock_guard lock(w.mu_);
  const auto it = w.conns_.find(current.id);
  if (it != w.conns_.end()) it->second.closing = true;
}

std::uint64_t ConnectionWatch::cut() const {
  std::lock_guard lock(mu_);
  return cut_;
}

void ConnectionWatch::run() {
  std::unique_lock lock(mu_);
  while (!stop_) {
    cv_.wait_for(lock, o_.tick, [this] { return stop_; });
    const auto now = Clock::now();
    for (auto& [id, c] : conns_) {
      if (c.shut || c.phase != Phase::Reading) continue;
      const std::uint64_t got = bytes_read(c.fd);
      if (now > c.deadline || (got > c.base && got - c.base > c.budget)) {
        // Both ways: the worker's read returns 0 and it closes the connection.
        ::shutdown(c.fd, SHUT_RDWR);
        c.shut = true;
        ++cut_;
      }
    }
  }
}

RateLimiter::RateLimiter(double per_second, double burst) : rate_(per_second), burst_(std::max(burst, 1.0)) {}

std::optional<double> RateLimiter::take(const std::string& key) {
  if (rate_ <= 0) return std::nullopt;
  const auto now = std::chrono::steady_clock::now();
  std::lock_guard lock(mu_);
  auto [it, fresh] = buckets_.try_emplace(key, Bucket{burst_, now});
  Bucket& b = it->second;
  if (!fresh) {
    b.tokens = std::min(burst_, b.tokens + rate_ * std::chrono::duration<double>(now - b.at).count());
    b.at = now;
  }
  if (b.tokens >= 1) {
    b.tokens -= 1;
    return std::nullopt;
  }
  return (1 - b.tokens) / rate_;
}

double parse_rate(const std::string& text) {
  if (text == "off") return 0;
  const std::string hint = "give requests a second as N/s, e.g. --rate-limit 2000/s, or --rate-limit off";
  const auto slash = text.find('/');
  if (slash == std::string::npos || text.substr(slash) != "/s")
    throw UsageError("--rate-limit '" + text + "' is not N/s", hint);
  std::size_t used = 0;
  double n = 0;
  try {
    n = std::stod(text.substr(0, slash), &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != slash || !(n > 0) || !std::isfinite(n))
    throw UsageError("--rate-limit '" + text + "': '" + text.substr(0, slash) + "' is not a number above 0", hint);
  return n;
}

}  // namespace hestia::controller::serve
