// The limits `hestia serve` puts on its clients (issue #15 §4), apart from
// the HTTP library: a deadline and a byte budget for reading each request,
// and a rate limit per token. server.cpp wires them into cpp-httplib.
//
// ConnectionWatch: cpp-httplib's read timeout is per read(2), so a client
// sending a byte a second, or an endless stream of small headers, would hold
// a worker forever. Every accepted connection is registered here by the
// thread that serves it (a Watched scope); one watchdog thread shuts the
// socket down (shutdown(2), which makes the worker's blocked read return)
// when the request in progress has not been read whole by its deadline, or
// when it has read more bytes than its budget (the kernel's count: TCP_INFO's
// tcpi_bytes_received less the bytes still unread, checked every `tick`;
// between two ticks a fast client may get further). The serving thread reports
// progress through the static functions, which act on the connection that
// thread serves (a thread-local) and do nothing on a thread that serves none.
//
// Phases of a connection: reading a request (deadline, byte budget: first
// `header_bytes` for the request line and headers, then the route's body
// limit once the headers are in), answering it (no deadline: a handler, an
// event stream), then waiting for the next request on a kept-alive
// connection (a new deadline: the keep-alive wait plus the request deadline).
//
// Thread safety: every member may be called from any thread.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <unordered_map>

namespace hestia::controller::serve {

class ConnectionWatch {
 public:
  using Clock = std::chrono::steady_clock;
  struct Options {
    std::chrono::milliseconds deadline{10000};  // to read one request, headers and body
    std::chrono::milliseconds keep_alive{2000};  // an idle kept-alive connection's wait for its next request
    std::uint64_t header_bytes = 64 * 1024;      // request line and headers, bytes on the wire
    std::chrono::milliseconds tick{20};          // how often deadlines and byte counts are checked
  };
  explicit ConnectionWatch(Options o);
  ~ConnectionWatch();  // stops the watchdog; connections still registered are left alone
  ConnectionWatch(const ConnectionWatch&) = delete;
  ConnectionWatch& operator=(const ConnectionWatch&) = delete;

  // Registers the connected socket `fd` for the life of the scope, on the
  // thread that serves it; its first request's deadline starts now. The
  // watch keeps a dup(2) of `fd`, so it never shuts down a descriptor
  // number the serving code has closed and the kernel handed out again.
  class Watched {
   public:
    Watched(ConnectionWatch& w, int fd);
    ~Watched();
    Watched(const Watched&) = delete;
    Watched& operator=(const Watched&) = delete;

   private:
    ConnectionWatch& w_;
    std::uint64_t id_;
  };

  // The headers are in; the body may take `body_bytes` more on the wire
  // (bytes of a chunked body's framing count too, so allow for them).
  static void headers_read(std::uint64_t body_bytes);
  // The whole request is in: no deadline while it is answered.
  static void request_read();
  // The answer is written (or, `streaming`, it is an open-ended stream):
  // unless streaming, the next request's deadline starts.
  static void answered(bool streaming);
  // Close this connection once answered: after a refusal that left the
  // request's body unread (it must not be taken for the next request).
  // answered() then gives it a second to write the answer and no byte
  // more to read. (Not shutdown(SHUT_RD) now: httplib would find the
  // socket at its end and write no answer.)
  static void close_after_answer();

  // Connections cut so far (a deadline or a budget passed), for the log.
  std::uint64_t cut() const;

 private:
  enum class Phase { Reading, Answering, Streaming };
  struct Conn {
    int fd = -1;  // the dup
    Phase phase = Phase::Reading;
    Clock::time_point deadline;
    std::uint64_t base = 0, budget = 0;  // bytes read when the budget was set, and its size
    bool shut = false;
    bool closing = false;  // close_after_answer()
  };
  void arm(Conn& c, Clock::time_point deadline, std::uint64_t budget);
  void run();

  Options o_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::uint64_t next_id_ = 1, cut_ = 0;
  std::map<std::uint64_t, Conn> conns_;
  std::thread thread_;
};

// A token bucket per key (a token's name): `per_second` requests a second
// on average, at most `burst` at once. Thread safety: take() from any thread.
class RateLimiter {
 public:
  RateLimiter(double per_second, double burst);  // per_second <= 0: no limit
  // Takes one request for `key`: nullopt if allowed, else the seconds until
  // the next request would be.
  std::optional<double> take(const std::string& key);
  double per_second() const { return rate_; }

 private:
  struct Bucket {
    double tokens;
    std::chrono::steady_clock::time_point at;
  };
  double rate_, burst_;
  std::mutex mu_;
  std::unordered_map<std::string, Bucket> buckets_;
};

// "N/s" (N > 0, a number) or "off" (0), as --rate-limit takes it; throws
// UsageError naming the text otherwise.
double parse_rate(const std::string& text);

}  // namespace hestia::controller::serve
