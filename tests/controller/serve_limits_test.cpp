// The limits of `hestia serve` in process (controller/app/serve/limits.hpp):
// --rate-limit's text, the token buckets, and the connection watch on real
// loopback TCP sockets (the watch reads the kernel's TCP_INFO).
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "errors.hpp"
#include "serve/limits.hpp"

namespace {

using hestia::controller::UsageError;
using hestia::controller::serve::ConnectionWatch;
using hestia::controller::serve::parse_rate;
using hestia::controller::serve::RateLimiter;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

TEST(ServeLimits, RateTextIsNPerSecondOrOff) {
  EXPECT_EQ(parse_rate("2000/s"), 2000);
  EXPECT_EQ(parse_rate("0.5/s"), 0.5);
  EXPECT_EQ(parse_rate("off"), 0);
  for (const char* bad : {"2000", "x/s", "-1/s", "0/s", "10/m", "/s", "1e999/s", "5 /s"}) {
    try {
      parse_rate(bad);
      ADD_FAILURE() << bad << " was taken";
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}

TEST(ServeLimits, ABucketAllowsItsBurstThenItsRatePerKey) {
  RateLimiter r(10, 3);
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(r.take("a")) << i;
  const auto wait = r.take("a");
  ASSERT_TRUE(wait);
  EXPECT_GT(*wait, 0.05);
  EXPECT_LE(*wait, 0.1);
  EXPECT_FALSE(r.take("b"));  // a bucket of its own
  std::this_thread::sleep_for(120ms);
  EXPECT_FALSE(r.take("a"));
  EXPECT_TRUE(r.take("a"));
  RateLimiter off(0, 0);
  for (int i = 0; i < 10000; ++i) ASSERT_FALSE(off.take("a"));
}

// A connected loopback pair: `client` and the accepted `server` end.
struct Pair {
  int client = -1, server = -1;
  Pair() {
    const int l = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof a;
    ::bind(l, reinterpret_cast<sockaddr*>(&a), sizeof a);
    ::listen(l, 1);
    ::getsockname(l, reinterpret_cast<sockaddr*>(&a), &len);
    client = ::socket(AF_INET, SOCK_STREAM, 0);
    ::connect(client, reinterpret_cast<sockaddr*>(&a), sizeof a);
    server = ::accept(l, nullptr, nullptr);
    ::close(l);
  }
  ~Pair() {
    ::close(client);
    ::close(server);
  }
  // Whether the server end reads end-of-file (it was shut down) within `wait`.
  bool server_cut_within(std::chrono::milliseconds wait) const {
    const auto end = Clock::now() + wait;
    while (Clock::now() < end) {
      pollfd p{server, POLLIN, 0};
      if (::poll(&p, 1, 10) <= 0) continue;
      char buf[8192];
      if (::recv(server, buf, sizeof buf, 0) <= 0) return true;
    }
    return false;
  }
};

ConnectionWatch::Options quick() {
  ConnectionWatch::Options o;
  o.deadline = 300ms;
  o.keep_alive = 100ms;
  o.header_bytes = 1000;
  o.tick = 5ms;
  return o;
}

// quick(), with a deadline the byte tests do not reach.
ConnectionWatch::Options patient() {
  ConnectionWatch::Options o = quick();
  o.deadline = 10s;
  return o;
}

// Sends `n` bytes from the client end.
void send_from_client(const Pair& p, std::size_t n) {
  const std::string bytes(n, 'x');
  ASSERT_EQ(::send(p.client, bytes.data(), bytes.size(), 0), static_cast<ssize_t>(n));
}

TEST(ServeLimits, AConnectionNotReadByItsDeadlineIsCut) {
  ConnectionWatch w(quick());
  Pair p;
  const auto t0 = Clock::now();
  const ConnectionWatch::Watched scope(w, p.server);
  EXPECT_TRUE(p.server_cut_within(2s));
  const auto took = Clock::now() - t0;
  EXPECT_GE(took, 290ms);
  EXPECT_LT(took, 1s);
  EXPECT_EQ(w.cut(), 1u);
}

TEST(ServeLimits, ARequestReadIsNotCutWhileAnsweredNorAStream) {
  ConnectionWatch w(quick());
  Pair p;
  const ConnectionWatch::Watched scope(w, p.server);
  ConnectionWatch::request_read();
  EXPECT_FALSE(p.server_cut_within(600ms));
  ConnectionWatch::answered(/*streaming=*/true);
  EXPECT_FALSE(p.server_cut_within(600ms));
  EXPECT_EQ(w.cut(), 0u);
}

TEST(ServeLimits, TheNextRequestOnAKeptConnectionHasADeadlineAgain) {
  ConnectionWatch w(quick());
  Pair p;
  const ConnectionWatch::Watched scope(w, p.server);
  ConnectionWatch::request_read();
  std::this_thread::sleep_for(500ms);
  const auto t0 = Clock::now();
  ConnectionWatch::answered(false);
  EXPECT_TRUE(p.server_cut_within(2s));
  EXPECT_GE(Clock::now() - t0, 390ms);  // keep-alive + deadline
}

TEST(ServeLimits, BytesReadOverTheBudgetAreCutNotBytesWaitingUnread) {
  ConnectionWatch w(patient());
  Pair p;
  const ConnectionWatch::Watched scope(w, p.server);
  send_from_client(p, 5000);
  // Unread in the kernel: not the server's doing yet.
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(w.cut(), 0u);
  // Read: 5000 > 1000 bytes of headers.
  char buf[8192];
  std::size_t got = 0;
  while (got < 5000) {
    const ssize_t n = ::recv(p.server, buf, sizeof buf, 0);
    ASSERT_GT(n, 0);
    got += static_cast<std::size_t>(n);
  }
  EXPECT_TRUE(p.server_cut_within(1s));
  EXPECT_EQ(w.cut(), 1u);
}

TEST(ServeLimits, ABodyMayHaveItsOwnBudgetOnceTheHeadersAreIn) {
  ConnectionWatch w(patient());
  Pair p;
  const ConnectionWatch::Watched scope(w, p.server);
  ConnectionWatch::headers_read(100000);
  send_from_client(p, 50000);
  EXPECT_FALSE(p.server_cut_within(300ms));  // reads it all, within the budget
  EXPECT_EQ(w.cut(), 0u);
}

TEST(ServeLimits, CalledOffAWatchedThreadTheyDoNothing) {
  ConnectionWatch::request_read();
  ConnectionWatch::headers_read(1);
  ConnectionWatch::answered(false);
  ConnectionWatch::close_after_answer();
}

}  // namespace
