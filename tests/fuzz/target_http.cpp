// Fuzz target: a raw HTTP request (request line, headers, body) to
// `hestia serve`, through the
// real request handling: run_server (controller/app/serve/server.cpp,
// endpoints.cpp, tokens.cpp) runs once per process on a loopback port, in
// a thread of this process, on a copy of the thesis house and a state file
// in the scratch folder, with a real tokens file holding one token per role.
//
// Each input goes over a fresh loopback connection, completed and ended
// by the harness (framed(), below), which reads the answers to the end.
// Tokens are random per process, so inputs name them by placeholders that
// the harness replaces: TOKEN_VIEWER, TOKEN_ROBOT, TOKEN_CARETAKER.
//
// Promises checked after every input:
// - the answer (if any: a request httplib cannot read may just be closed)
//   is HTTP/1.1 with its whole body, and not 500 (an exception the error
//   boundary did not expect);
// - the server still answers: GET /api/v1/health is 200 on a new
//   connection;
// - an input with no request that may change anything (no PUT, DELETE or
//   PATCH, no POST to the hazards, no percent-encoded path) changed
//   nothing: the knowledge base (kb_unchanged) and the files of the state
//   and the house (name, size, modification time).
// Event streams (GET /api/v1/events) hold their connection open: the server
// runs with max_streams 0, so each is refused at once (503).
// POST /api/v1/tests runs `hestia test` as a child (/proc/self/exe, here
// this fuzzer); its reader has a target of its own (house_test). Inputs
// that could reach it (POST with "tests" or a percent-encoded path) are not
// sent; should one get through, the child refuses to run (see below) and
// its 500 is a finding.
// The service's own limit on a query (2 s, answers.hpp) is above the
// harness's default 1 s hang limit: this target allows 5 s of CPU.
// HESTIA_FUZZ_HTTP_DEBUG=1 prints each exchange (its start) to stderr.
// An input that changes the house or the state changes it for the inputs
// after it (a server is stateful); the check then starts from there.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <mutex>
#include <ostream>
#include <regex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "fuzz_support.hpp"
#include "server_text.hpp"
#include "hestia/kb/knowledge_base.hpp"
#include "serve/server.hpp"
#include "serve/tokens.hpp"

namespace {

namespace fs = std::filesystem;
namespace serve = hestia::controller::serve;

// The server's error stream (its start line, warnings).
hestia::testing::ServerText& server_log() {
  static hestia::testing::ServerText log(65536);
  return log;
}

struct Served {
  fs::path dir;
  int port = 0;
  std::vector<std::pair<std::string, std::string>> tokens;  // placeholder, token
};

Served start_server() {
  Served s;
  s.dir = hestia::fuzz::scratch_dir() / "serve";
  fs::create_directories(s.dir / "house");
  for (const char* f : {"thesis_house.pl", "thesis_house.plt"})
    fs::copy_file(hestia::kb::Engine::facts_dir() / f, s.dir / "house" / f, fs::copy_options::overwrite_existing);
  const fs::path state = s.dir / "state.db";
  {
    serve::TokenStore store(serve::TokenStore::beside(state));
    const double now = hestia::kb::KnowledgeBase::now();
    s.tokens = {{"TOKEN_VIEWER", store.create("viewer", serve::Role::Viewer, now)},
                {"TOKEN_ROBOT", store.create("robot", serve::Role::Robot, now)},
                {"TOKEN_CARETAKER", store.create("caretaker", serve::Role::Caretaker, now)}};
  }
  static hestia::testing::ServerText& log = server_log();
  static std::ostream err(&log), out(&log);
  static serve::ServeOptions o;
  o.kb.facts = {(s.dir / "house").string()};
  o.kb.state = state.string();
  o.listen = "127.0.0.1:0";
  o.workers = 2;
  o.max_streams = 0;
  // A request the harness's framing leaves open (a POST with no length)
  // waits out the read timeout: 5 s made such inputs most of a campaign's
  // time (9 inputs a second); 0.05 s keeps them cheap (a whole request is
  // sent at once, so only one left open waits).
  o.read_timeout_s = 0.05;
  // The controller loop acts on the real clock (a task that falls due
  // writes its decisions to the state), which the read-only check below
  // would take for a request's doing; requests are what this target fuzzes.
  o.controller = false;
  std::thread([] {
    try {
      const int code = serve::run_server(o, out, err);
      err << "hestia fuzz: run_server returned " << code << "\n";
    } catch (const std::exception& e) {
      err << "hestia fuzz: run_server threw: " << e.what() << "\n";
    }
    log.end();
  }).detach();
  s.port = log.wait_port(std::chrono::seconds(60));
  if (s.port == 0) {
    std::cerr << "hestia fuzz: the server did not start:\n" << log.text() << "\n";
    std::abort();
  }
  return s;
}

// Where the first answer in `answer` ends (its head and Content-Length
// bytes of body), or npos if it is not all there yet; `status` its code.
// The answer to a HEAD request ends at its head: its Content-Length is the
// GET's, with no body (RFC 9110 9.3.2; found by fuzzing, round 5).
std::size_t first_answer_end(const std::string& answer, int& status, bool head_request) {
  const std::size_t head_end = answer.find("\r\n\r\n");
  if (head_end == std::string::npos) return std::string::npos;
  status = answer.compare(0, 9, "HTTP/1.1 ") == 0 ? std::atoi(answer.c_str() + 9) : 0;
  std::string head = answer.substr(0, head_end);
  std::transform(head.begin(), head.end(), head.begin(), [](unsigned char c) { return std::tolower(c); });
  const std::size_t cl = head.find("\r\ncontent-length: ");
  const std::size_t end =
      head_end + 4 + (cl == std::string::npos || head_request ? 0 : std::strtoul(head.c_str() + cl + 18, nullptr, 10));
  return end <= answer.size() ? end : std::string::npos;
}

// Whether httplib 0.11 takes `request` for a HEAD request, and so answers
// with no body (Server::parse_request_line): the first line, read up to a
// NUL, must end in CRLF; its first field between spaces, trimmed of spaces
// and tabs, is the method. That holds also for a line that is no request
// line, such as `HEAD` alone, whose 400 answer then has no body (round 6,
// finding 27, a false report of the harness, which had looked for "HEAD ").
bool is_head_request(std::string_view request) {
  std::string_view line = request.substr(0, request.find('\n') + 1);
  line = line.substr(0, line.find('\0'));
  if (line.size() < 2 || !line.ends_with("\r\n")) return false;
  line.remove_suffix(2);
  for (std::size_t at = 0; at <= line.size();) {
    const std::size_t end = std::min(line.find(' ', at), line.size());
    std::string_view field = line.substr(at, end - at);
    const std::size_t first = field.find_first_not_of(" \t");
    if (first != std::string_view::npos) {
      field = field.substr(first, field.find_last_not_of(" \t") - first + 1);
      return field == "HEAD";
    }
    at = end + 1;
  }
  return false;
}

// The server reads a request ahead and, after answering it, drops what
// else it had read (httplib 0.11 does not serve pipelined requests from its
// buffer), and it drops its answer if the client has closed its sending
// side (it peeks first). So an input is one request on its own connection,
// which the harness closes after the first answer; and so that the request
// is not left waiting for bytes (the server would wait out its read
// timeout), the harness completes what the input leaves open: a head
// without its blank line gets one, a body shorter than its Content-Length
// is padded with spaces, a chunked body gets its last chunk. This framing
// is the harness's own rough reading; where it differs from httplib's the
// input just takes up to that timeout (0.05 s here, 5 s in a real server).
std::string framed(std::string in) {
  const std::size_t head_end = in.find("\r\n\r\n");
  if (head_end == std::string::npos) return in + "\r\n\r\n";
  std::string head = in.substr(0, head_end);
  std::transform(head.begin(), head.end(), head.begin(), [](unsigned char c) { return std::tolower(c); });
  if (head.find("transfer-encoding: chunked") != std::string::npos)
    return in.find("\r\n0\r\n\r\n", head_end) == std::string::npos ? in + "\r\n0\r\n\r\n" : in;
  const std::size_t cl = head.find("\r\ncontent-length:");
  const unsigned long length = cl == std::string::npos ? 0 : std::strtoul(head.c_str() + cl + 17, nullptr, 10);
  // Over the 64 KiB limit the server refuses the request before its body.
  if (length <= 70000 && in.size() < head_end + 4 + length) in.append(head_end + 4 + length - in.size(), ' ');
  return in;
}

// Sends `bytes` on a new connection; returns what the server answers up
// to the end of its first answer (or until it closes the connection).
std::string send_and_read(int port, std::string_view bytes) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) hestia::fuzz::broken_promise(std::string("socket: ") + std::strerror(errno));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
    hestia::fuzz::broken_promise(std::string("the server does not accept a connection: ") + std::strerror(errno));
  std::string answer;
  char buf[16384];
  std::size_t sent = 0;
  int status = 0;
  // The server's read timeout (0.05 s) ends any connection it waits on.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  const bool head_request = is_head_request(bytes);
  while (first_answer_end(answer, status, head_request) == std::string::npos) {
    const bool sending = sent < bytes.size();
    pollfd p{fd, static_cast<short>(POLLIN | (sending ? POLLOUT : 0)), 0};
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0 || ::poll(&p, 1, static_cast<int>(left.count())) == 0)
      hestia::fuzz::broken_promise("the server neither answered nor closed the connection within 20 s");
    if (p.revents & (POLLIN | POLLHUP | POLLERR)) {
      const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n <= 0) break;  // closed (or reset, after refusing a request it did not read to the end)
      answer.append(buf, static_cast<std::size_t>(n));
    } else if (p.revents & POLLOUT) {
      const ssize_t n = ::send(fd, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
      sent = n < 0 ? bytes.size() : sent + static_cast<std::size_t>(n);  // n < 0: the server closed first
    }
  }
  ::close(fd);
  if (std::getenv("HESTIA_FUZZ_HTTP_DEBUG"))
    std::cerr << "--> " << bytes.size() << " bytes, <-- " << answer.substr(0, 300) << "\n";
  return answer;
}

// The files of the served folder (the state, its tokens, the house), as
// name, size and modification time; sqlite's shared-memory index and the
// serve lock change on reads and are left out.
std::string files_fingerprint(const fs::path& dir) {
  std::vector<std::string> rows;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string name = e.path().filename().string();
    if (name.ends_with("-shm") || name.ends_with(".lock")) continue;
    rows.push_back(e.path().string() + ":" + std::to_string(e.file_size()) + ":" +
                   std::to_string(e.last_write_time().time_since_epoch().count()));
  }
  std::sort(rows.begin(), rows.end());
  std::string out;
  for (const auto& r : rows) out += r + "\n";
  return out;
}

bool has(std::string_view in, std::string_view w) { return in.find(w) != std::string_view::npos; }

bool may_change(std::string_view in) {
  return has(in, "PUT") || has(in, "DELETE") || has(in, "PATCH") ||
         (has(in, "POST") && (has(in, "hazards") || has(in, "%")));
}

bool may_run_tests(std::string_view in) { return has(in, "POST") && (has(in, "tests") || has(in, "%")); }

// This fuzzer started as `hestia test ...` by POST /api/v1/tests: refuse,
// before libFuzzer reads the arguments as inputs and starts fuzzing.
[[maybe_unused]] const bool refuse_to_be_hestia_test = [] {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string arg0, arg1;
  std::getline(in, arg0, '\0');
  std::getline(in, arg1, '\0');
  if (arg1 == "test") {
    std::cerr << "fuzz_http: started as `hestia test`; the HTTP target does not run house tests\n";
    std::_Exit(3);
  }
  return true;
}();

}  // namespace

int hestia_fuzz_one(const std::uint8_t* data, std::size_t size) {
  using namespace hestia;
  static const Served served = [] {
    fuzz::hang_limit_s() = 5.0;
    return start_server();
  }();
  static kb::Engine& e = [] () -> kb::Engine& {
    kb::Engine& engine = kb::Engine::instance();
    fuzz::watch_kb(engine);
    return engine;
  }();
  static fuzz::KbSnapshot kb_before = fuzz::kb_snapshot(e);
  static std::string files_before = files_fingerprint(served.dir);
  if (size == 0) return 0;
  if (may_run_tests(std::string_view(reinterpret_cast<const char*>(data), size))) return 0;

  std::string request(reinterpret_cast<const char*>(data), size);
  for (const auto& [placeholder, token] : served.tokens)
    for (std::size_t at = 0; (at = request.find(placeholder, at)) != std::string::npos; at += token.size())
      request.replace(at, placeholder.size(), token);

  const std::string sent = framed(request);
  const std::string answer = send_and_read(served.port, sent);
  int status = 0;
  if (!answer.empty() && first_answer_end(answer, status, is_head_request(sent)) == std::string::npos)
    fuzz::broken_promise("the answer is cut short or has no HTTP/1.1 head:\n" + answer.substr(0, 2000));
  if (status == 500) fuzz::broken_promise("a request got 500 (an unexpected exception):\n" + answer.substr(0, 2000));
  if (!answer.empty() && status == 0) fuzz::broken_promise("the answer is not HTTP/1.1:\n" + answer.substr(0, 2000));

  const std::string health =
      send_and_read(served.port, "GET /api/v1/health HTTP/1.1\r\nHost: fuzz\r\nConnection: close\r\n\r\n");
  if (health.compare(0, 12, "HTTP/1.1 200") != 0)
    fuzz::broken_promise("the server stopped answering GET /api/v1/health:\n" + health.substr(0, 2000) +
                         "\nits log:\n" + server_log().text());

  if (may_change(request)) {
    kb_before = fuzz::kb_snapshot(e);
    files_before = files_fingerprint(served.dir);
  } else {
    if (!fuzz::kb_unchanged(e, kb_before)) fuzz::broken_promise("a read-only request changed the knowledge base: " + fuzz::kb_change(e, kb_before));
    if (files_fingerprint(served.dir) != files_before)
      fuzz::broken_promise("a read-only request changed the state or the house files");
  }
  return 0;
}
