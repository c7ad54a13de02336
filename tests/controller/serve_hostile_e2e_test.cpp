// Hostile requests against the real `hestia serve` (issue #15, Test): raw
// TCP bytes on a free port, table-driven, one test per group of cases.
// Each case must get a clear 4xx with a JSON body {"error", "message"}, or
// be cut off (the server closes the connection without an answer); after
// every case the server answers GET /api/v1/health and the state file and
// the house's folder are as they were. Also here: CORS, HTTPS with a
// throwaway certificate, and SIGKILL while clients change doors.
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "serve_process.hpp"
#include "temp_dir_fixture.hpp"

namespace {

using hestia::testing::run_program;
using hestia::testing::Server;
using nlohmann::json;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// What came back on a raw connection.
struct Answer {
  int status = 0;  // 0: no answer (cut off, or nothing within the wait)
  std::string head, body;
  bool closed = false;  // the server closed the connection
  double seconds = 0;   // from the first byte sent to the answer or the close
};

// One raw connection to 127.0.0.1:port.
class Raw {
 public:
  explicit Raw(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      ::close(fd_);
      fd_ = -1;
    }
  }
  ~Raw() {
    if (fd_ >= 0) ::close(fd_);
  }
  Raw(const Raw&) = delete;
  Raw& operator=(const Raw&) = delete;
  bool ok() const { return fd_ >= 0; }

  // Sends all of `bytes` (false once the server closed its end), `gap` between bytes if not zero.
  bool send(const std::string& bytes, std::chrono::milliseconds gap = {}) {
    if (gap.count() == 0) return send_some(bytes.data(), bytes.size());
    for (char c : bytes) {
      if (!send_some(&c, 1)) return false;
      std::this_thread::sleep_for(gap);
    }
    return true;
  }
  // Reads one answer (head, then Content-Length bytes of body), or until
  // the server closes, or `wait` passes.
  Answer read(std::chrono::milliseconds wait = std::chrono::seconds(8)) {
    Answer a;
    const auto start = Clock::now(), end = start + wait;
    std::string text;
    std::size_t need = std::string::npos;
    while (Clock::now() < end) {
      if (need == std::string::npos) {
        const auto blank = text.find("\r\n\r\n");
        if (blank != std::string::npos) {
          a.head = text.substr(0, blank);
          need = blank + 4 + content_length(a.head);
        }
      }
      if (need != std::string::npos && text.size() >= need) break;
      pollfd p{fd_, POLLIN, 0};
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now()).count();
      if (::poll(&p, 1, static_cast<int>(std::max<long>(left, 1))) <= 0) continue;
      char buf[65536];
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) {
        a.closed = true;
        break;
      }
      text.append(buf, static_cast<std::size_t>(n));
    }
    a.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    if (!a.head.empty() && a.head.compare(0, 9, "HTTP/1.1 ") == 0) {
      a.status = std::stoi(a.head.substr(9, 3));
      a.body = text.substr(a.head.size() + 4);
    }
    return a;
  }
  // Whether the server closes the connection within `wait` (reading and
  // dropping whatever it sends before).
  bool closed_within(std::chrono::milliseconds wait) {
    const auto end = Clock::now() + wait;
    while (Clock::now() < end) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      char buf[4096];
      if (::recv(fd_, buf, sizeof buf, 0) <= 0) return true;
    }
    return false;
  }

 private:
  bool send_some(const char* p, std::size_t n) {
    while (n > 0) {
      const ssize_t k = ::send(fd_, p, n, MSG_NOSIGNAL);
      if (k <= 0) return false;
      p += k;
      n -= static_cast<std::size_t>(k);
    }
    return true;
  }
  static std::size_t content_length(const std::string& head) {
    std::string lower = head;
    for (auto& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const auto at = lower.find("\r\ncontent-length:");
    return at == std::string::npos ? 0 : std::stoul(head.substr(at + 17));
  }
  int fd_ = -1;
};

// The rows of every table of a state file (read-only, beside the server):
// all but the event log whole, and of the event log the records a client
// of the API made (their detail names a token). Records the server's own
// controller loop writes on the clock are no client's doing.
std::string state_fingerprint(const std::string& path) {
  sqlite3* db = nullptr;
  std::string out;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    return "cannot open " + path;
  }
  sqlite3_busy_timeout(db, 5000);
  std::vector<std::string> tables;
  auto each = [&](const std::string& sql, const std::function<void(sqlite3_stmt*)>& row) {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr) != SQLITE_OK) {
      out += "cannot prepare " + sql + ": " + sqlite3_errmsg(db) + "\n";
      return;
    }
    while (sqlite3_step(st) == SQLITE_ROW) row(st);
    sqlite3_finalize(st);
  };
  each("SELECT name FROM sqlite_master WHERE type = 'table' AND name != 'sqlite_sequence' ORDER BY name",
       [&](sqlite3_stmt* st) { tables.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(st, 0))); });
  for (const auto& t : tables) {
    out += "table " + t + "\n";
    const std::string where = t == "event" ? " WHERE detail LIKE '%token:%'" : "";
    each("SELECT * FROM \"" + t + "\"" + where + " ORDER BY 1", [&](sqlite3_stmt* st) {
      for (int i = 0; i < sqlite3_column_count(st); ++i) {
        const auto* v = sqlite3_column_blob(st, i);
        out.append(v ? static_cast<const char*>(v) : "NULL", v ? static_cast<std::size_t>(sqlite3_column_bytes(st, i)) : 4);
        out += '|';
      }
      out += '\n';
    });
  }
  sqlite3_close(db);
  return out;
}

// (seq, subject) of every record of a state file's event log.
std::vector<std::pair<std::int64_t, std::string>> log_records(const std::string& path) {
  std::vector<std::pair<std::int64_t, std::string>> out;
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_busy_timeout(db, 5000);
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db, "SELECT seq, subject FROM event ORDER BY seq", -1, &st, nullptr) == SQLITE_OK) {
      while (sqlite3_step(st) == SQLITE_ROW)
        out.emplace_back(sqlite3_column_int64(st, 0), reinterpret_cast<const char*>(sqlite3_column_text(st, 1)));
      sqlite3_finalize(st);
    }
  }
  sqlite3_close(db);
  return out;
}

// Every file under `dir` (not recursing into the test's own xdg, cli
// folders and the server's output), with its bytes.
std::string folder_fingerprint(const fs::path& dir) {
  std::set<std::string> lines;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    if (rel.rfind("xdg", 0) == 0 || rel.rfind("cli", 0) == 0 || rel.rfind("serve.", 0) == 0 ||
        rel.rfind("state.db", 0) == 0 || rel.rfind("tls", 0) == 0)
      continue;
    std::string content;
    if (e.is_regular_file()) content = hestia::testing::slurp(e.path());
    lines.insert(rel + "\n" + content);
  }
  std::string out;
  for (const auto& l : lines) out += l + "\n--\n";
  return out;
}

// A hostile case: raw bytes (sent at once, or a byte per `gap`), and what
// must come back: `status` with the JSON error `error` (empty: any code),
// or 0: cut off (closed without an answer). `or_cut`: either is right.
struct Case {
  std::string name;
  std::string bytes;
  int status;
  std::string error = {};
  bool or_cut = false;
  std::chrono::milliseconds gap{0};
};

class ServeHostile : public hestia::testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    state_ = (dir_ / "state.db").string();
    fs::create_directories(dir_ / "cli");
    fs::create_directories(dir_ / "house");
    for (const char* f : {"thesis_house.pl", "thesis_house.plt"})
      fs::copy_file(fs::path(HESTIA_FACTS_DIR) / f, dir_ / "house" / f);
  }
  hestia::testing::Run cli(std::vector<std::string> args) {
    args.insert(args.end(), {"--state", state_, "--facts", (dir_ / "house").string()});
    return run_program(HESTIA_BIN, std::move(args), dir_ / "cli");
  }
  std::string token(const std::string& name, const std::string& role) {
    const auto r = cli({"token", "create", name, "--role", role});
    EXPECT_EQ(r.code, 0) << r.err;
    std::string t = r.out;
    while (!t.empty() && t.back() == '\n') t.pop_back();
    return t;
  }
  // Makes the three tokens, one door change (so the log holds a client's
  // record), and starts the server with a 2 s request deadline.
  void start(std::vector<std::string> more = {}) {
    viewer_ = token("tablet", "viewer");
    robot_ = token("base", "robot");
    caretaker_ = token("nurse", "caretaker");
    std::vector<std::string> args{"--state", state_, "--facts", (dir_ / "house").string(), "--request-deadline",
                                  "2"};
    args.insert(args.end(), more.begin(), more.end());
    server_ = std::make_unique<Server>(dir_, args);
    port_ = server_->wait_port();
    ASSERT_GT(port_, 0) << server_->err();
    httplib::Client c("127.0.0.1", port_);
    c.set_bearer_token_auth(robot_);
    const auto r = c.Put("/api/v1/doors/door_two", R"({"state":"closed"})", "application/json");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    state_before_ = state_fingerprint(state_);
    folder_before_ = folder_fingerprint(dir_);
  }
  // A request's bytes: `method` `path`, the headers, a body with its length.
  static std::string request(const std::string& method, const std::string& path, const std::string& token,
                             const std::string& body = {}, const std::string& headers = {}) {
    std::string r = method + " " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\n";
    if (!token.empty()) r += "Authorization: Bearer " + token + "\r\n";
    if (!body.empty() || method == "PUT" || method == "POST")
      r += "Content-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) + "\r\n";
    return r + headers + "\r\n" + body;
  }
  // Runs each case on a fresh connection, then checks the server is up and
  // nothing changed.
  void run(const std::vector<Case>& cases) {
    for (const auto& c : cases) {
      SCOPED_TRACE("case " + c.name);
      Raw raw(port_);
      ASSERT_TRUE(raw.ok());
      raw.send(c.bytes, c.gap);
      const Answer a = raw.read();
      if (c.or_cut && a.status == 0) {
        EXPECT_TRUE(a.closed) << "neither an answer nor a close within the wait";
      } else if (c.status == 0) {
        EXPECT_EQ(a.status, 0) << a.head << "\n" << a.body;
        EXPECT_TRUE(a.closed) << "not closed within the wait";
      } else {
        EXPECT_EQ(a.status, c.status) << a.head << "\n" << a.body;
        if (a.status >= 400 && a.status < 500) {
          const json j = json::parse(a.body, nullptr, false);
          ASSERT_TRUE(j.is_object()) << a.body;
          EXPECT_TRUE(j.contains("error") && j["error"].is_string()) << j;
          EXPECT_TRUE(j.contains("message") && j["message"].is_string()) << j;
          if (!c.error.empty()) {
            EXPECT_EQ(j.value("error", ""), c.error) << j;
          }
          EXPECT_NE(a.head.find("Content-Type: application/json"), std::string::npos) << a.head;
        }
      }
      still_serving_unchanged();
    }
  }
  // One request on a connection of its own: the answer.
  Answer exchange(const std::string& bytes) {
    Raw raw(port_);
    raw.send(bytes);
    return raw.read();
  }
  // A browser's CORS preflight from `origin` for `method` on `path`.
  Answer preflight(const std::string& origin, const std::string& method = "PUT",
                   const std::string& path = "/api/v1/doors/door_one") {
    return exchange("OPTIONS " + path + " HTTP/1.1\r\nHost: x\r\nOrigin: " + origin +
                    "\r\nAccess-Control-Request-Method: " + method +
                    "\r\nAccess-Control-Request-Headers: authorization\r\n\r\n");
  }
  void still_serving_unchanged() {
    httplib::Client h("127.0.0.1", port_);
    h.set_read_timeout(5, 0);
    const auto r = h.Get("/api/v1/health");
    ASSERT_TRUE(r) << "no answer to health";
    EXPECT_EQ(r->status, 200);
    EXPECT_EQ(state_fingerprint(state_), state_before_) << "the state file changed";
    EXPECT_EQ(folder_fingerprint(dir_), folder_before_) << "a file changed";
  }

  std::string state_, viewer_, robot_, caretaker_, state_before_, folder_before_;
  std::unique_ptr<Server> server_;
  int port_ = 0;
};

const std::string kGoodFacts = "room(attic).\n";

TEST_F(ServeHostile, MalformedRequestLinesAre400Or414) {
  start();
  run({
      {"garbage", "GARBAGE\r\n\r\n", 400, "bad_request"},
      {"method only", "GET\r\n\r\n", 400, "bad_request"},
      {"no version", "GET /api/v1/health\r\n\r\n", 400, "bad_request"},
      {"unknown version", "GET /api/v1/health HTTP/9.9\r\nHost: x\r\n\r\n", 400, "bad_request"},
      {"unknown method", "BREW /api/v1/health HTTP/1.1\r\nHost: x\r\n\r\n", 400, "bad_request"},
      {"TRACE", "TRACE /api/v1/health HTTP/1.1\r\nHost: x\r\n\r\n", 400, "bad_request"},
      {"empty line", "\r\n\r\n", 400, "bad_request"},
      {"NUL in the path", std::string("GET /api/v1/he\0alth HTTP/1.1\r\nHost: x\r\n\r\n", 41), 400, {}},
      {"a 9000-byte path", "GET /" + std::string(9000, 'a') + " HTTP/1.1\r\nHost: x\r\n\r\n", 414, "uri_too_long"},
      {"no slash", "GET api/v1/health HTTP/1.1\r\nHost: x\r\n\r\n", 404, "not_found"},
      {"binary noise", std::string("\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03\r\n\r\n", 15), 400, {}},
  });
}

TEST_F(ServeHostile, HugeAndManyHeadersAre400OrCutOff) {
  start();
  std::string many;
  for (int i = 0; i < 4000; ++i) many += "X-Header-" + std::to_string(i) + ": value\r\n";
  run({
      {"one 9000-byte header", request("GET", "/api/v1/health", "", "", "X-Big: " + std::string(9000, 'b') + "\r\n"),
       400, "bad_request"},
      {"4000 headers (100 KB)", request("GET", "/api/v1/health", "", "", many), 431, "headers_too_large", true},
      {"200 headers", request("GET", "/api/v1/health", "", "", many.substr(0, many.find("X-Header-200:"))), 431,
       "headers_too_large"},
      {"a 10 KB bearer token", request("GET", "/api/v1/doors", std::string(7000, 't')), 401, "unauthorized"},
      {"Content-Length not a number", request("GET", "/api/v1/doors", viewer_, "", "Content-Length: abc\r\n"), 400,
       "bad_request"},
      {"Content-Length negative", request("GET", "/api/v1/doors", viewer_, "", "Content-Length: -1\r\n"), 400,
       "bad_request"},
  });
}

TEST_F(ServeHostile, SlowAndSilentClientsAreCutOffAtTheDeadline) {
  start();
  using std::chrono::milliseconds;
  // The deadline is 2 s: 40 bytes a byte every 100 ms would take 4 s.
  run({
      {"headers a byte per 100 ms", "GET /api/v1/health HTTP/1.1\r\nHost: x\r\nX-Slow: 12345\r\n\r\n", 0, {}, false,
       milliseconds(100)},
      {"body a byte per 100 ms", request("PUT", "/api/v1/doors/door_one", robot_, R"({"state":"open","source":"slow"})"),
       0, {}, false, milliseconds(60)},
      {"a body shorter than its Content-Length",
       "PUT /api/v1/doors/door_one HTTP/1.1\r\nHost: x\r\nContent-Length: 40\r\n\r\n{\"state\":", 0},
  });
  // A byte a second (the issue's slow client): cut off at the deadline, not after the whole request.
  {
    Raw raw(port_);
    const auto t0 = Clock::now();
    std::atomic<bool> done{false};
    std::thread slow([&] {
      const std::string line = "GET /api/v1/health HTTP/1.1\r\nHost: x\r\n\r\n";
      for (std::size_t i = 0; i < line.size() && !done; ++i) {
        if (!raw.send(line.substr(i, 1))) break;
        std::this_thread::sleep_for(std::chrono::seconds(1));
      }
    });
    EXPECT_TRUE(raw.closed_within(std::chrono::seconds(6)));
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    done = true;
    slow.join();
    EXPECT_GT(s, 1.5);
    EXPECT_LT(s, 4.0) << "cut off after " << s << " s, the deadline is 2 s";
    still_serving_unchanged();
  }
  // Connected and silent: closed at the deadline.
  {
    Raw raw(port_);
    EXPECT_TRUE(raw.closed_within(std::chrono::seconds(4)));
    still_serving_unchanged();
  }
  // Kept alive after an answer, then a slow second request: cut off too.
  {
    Raw raw(port_);
    raw.send("GET /api/v1/health HTTP/1.1\r\nHost: x\r\n\r\n");
    EXPECT_EQ(raw.read().status, 200);
    raw.send("GET /api/v1/health HTTP/1.1\r\nHost: x\r\n", milliseconds(150));
    EXPECT_TRUE(raw.closed_within(std::chrono::seconds(6)));
    still_serving_unchanged();
  }
}

TEST_F(ServeHostile, HugeBodiesAre413OrCutOff) {
  start();
  std::string chunked_100k, chunked_4m;
  for (int i = 0; i < 100; ++i) chunked_100k += "400\r\n" + std::string(1024, ' ') + "\r\n";
  chunked_100k += "0\r\n\r\n";
  for (int i = 0; i < 4096; ++i) chunked_4m += "400\r\n" + std::string(1024, ' ') + "\r\n";
  chunked_4m += "0\r\n\r\n";
  const std::string te = "Transfer-Encoding: chunked\r\nContent-Type: application/json\r\n";
  auto head = [&](const std::string& method, const std::string& path, const std::string& token) {
    return method + " " + path + " HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " + token + "\r\n";
  };
  run({
      {"1 GB declared to PUT /doors",
       head("PUT", "/api/v1/doors/door_one", robot_) + "Content-Length: 1000000000\r\n\r\n", 413,
       "payload_too_large"},
      {"1 GB declared to POST /query", head("POST", "/api/v1/query", viewer_) + "Content-Length: 1073741824\r\n\r\n",
       413, "payload_too_large"},
      {"1 GB declared to PUT /facts",
       head("PUT", "/api/v1/facts/thesis_house.pl", caretaker_) + "Content-Length: 1000000000\r\n\r\n", 413,
       "payload_too_large"},
      {"1 GB declared without a token", "POST /api/v1/hazards HTTP/1.1\r\nHost: x\r\nContent-Length: 1000000000\r\n\r\n",
       413, "payload_too_large"},
      {"100 KB chunked to PUT /doors", head("PUT", "/api/v1/doors/door_one", robot_) + te + "\r\n" + chunked_100k, 413,
       "payload_too_large"},
      {"4 MB chunked to POST /hazards", head("POST", "/api/v1/hazards", robot_) + te + "\r\n" + chunked_4m, 413,
       "payload_too_large", true},
      {"bad chunk size", head("PUT", "/api/v1/doors/door_one", robot_) + te + "\r\nzz\r\nabc\r\n0\r\n\r\n", 400, {}},
  });
}

TEST_F(ServeHostile, InvalidJsonIs400) {
  start();
  const std::string door = "/api/v1/doors/door_one";
  std::string deep(5000, '[');
  deep += std::string(5000, ']');
  run({
      {"truncated", request("PUT", door, robot_, R"({"state":)"), 400, "invalid_json"},
      {"empty body", request("PUT", door, robot_, ""), 400, {}},
      {"a list", request("PUT", door, robot_, "[]"), 400, "invalid_body"},
      {"null", request("PUT", door, robot_, "null"), 400, "invalid_body"},
      {"a number too big", request("PUT", door, robot_, R"({"state":1e400})"), 400, "invalid_json"},
      {"5000 nested lists", request("PUT", door, robot_, deep), 400, {}},
      {"invalid UTF-8", request("PUT", door, robot_, "{\"state\":\"\xff\xfe\"}"), 400, "invalid_json"},
      {"trailing garbage", request("PUT", door, robot_, R"({"state":"open"} x)"), 400, "invalid_json"},
      {"query truncated", request("POST", "/api/v1/query", viewer_, R"({"goal":)"), 400, "invalid_json"},
      {"hazard not JSON", request("POST", "/api/v1/hazards", robot_, "hazard please"), 400, "invalid_json"},
  });
}

TEST_F(ServeHostile, WrongTypesAndUnknownFieldsAre400NamingTheField) {
  start();
  const std::string door = "/api/v1/doors/door_one";
  const std::string hazard =
      R"({"id":"box_9","kind":"obstacle","room":"corridor","shape":"circle","center":[3,0],"radius":0.2)";
  run({
      {"state a number", request("PUT", door, robot_, R"({"state":1})"), 400, "invalid_body"},
      {"state true", request("PUT", door, robot_, R"({"state":true})"), 400, "invalid_body"},
      {"state null", request("PUT", door, robot_, R"({"state":null})"), 400, "invalid_body"},
      {"state ajar", request("PUT", door, robot_, R"({"state":"ajar"})"), 400, "invalid_body"},
      {"source a number", request("PUT", door, robot_, R"({"state":"open","source":5})"), 400, "invalid_body"},
      {"goal a number", request("POST", "/api/v1/query", viewer_, R"({"goal":42})"), 400, "invalid_body"},
      {"goal a list", request("POST", "/api/v1/query", viewer_, R"j({"goal":["door(D)"]})j"), 400, "invalid_body"},
      {"radius a string", request("POST", "/api/v1/hazards", robot_, hazard.substr(0, hazard.size() - 3) + "\"big\"}"),
       400, "invalid_body"},
      {"door: unknown field", request("PUT", door, robot_, R"({"state":"open","evil":1})"), 400, "invalid_body"},
      {"query: unknown field", request("POST", "/api/v1/query", viewer_, R"j({"goal":"door(D)","shell":"id"})j"), 400,
       "invalid_body"},
      {"hazard: unknown field", request("POST", "/api/v1/hazards", robot_, hazard + R"(,"owner":"me"})"), 400,
       "invalid_body"},
      {"unknown door", request("PUT", "/api/v1/doors/door_nine", robot_, R"({"state":"open"})"), 404, "unknown_door"},
  });
}

TEST_F(ServeHostile, PathTraversalInFactsIsRefused) {
  start();
  // Whatever each is refused with (400 naming the file, or 404 where the
  // path matches no route), it is a 4xx and writes nothing.
  for (const std::string file :
       {"../evil.pl", "..%2fevil.pl", "%2e%2e/evil.pl", "%2e%2e%2fevil.pl", "%2E%2E%2Fhouse%2Fevil.pl",
        "/etc/passwd", "%2fetc%2fpasswd", "evil%00.pl", "thesis_house.pl%00.txt", "..%5cevil.pl",
        "thesis_house.pl/../../evil.pl", "./../evil.pl", "....//evil.pl", "evil.sh", "%2e%2e"}) {
    SCOPED_TRACE("case " + file);
    const Answer a = exchange(request("PUT", "/api/v1/facts/" + file, caretaker_, kGoodFacts));
    EXPECT_GE(a.status, 400) << a.head << a.body;
    EXPECT_LT(a.status, 500) << a.head << a.body;
    const json j = json::parse(a.body, nullptr, false);
    EXPECT_TRUE(j.is_object() && j.contains("error") && j.contains("message")) << a.body;
    still_serving_unchanged();
  }
  EXPECT_FALSE(fs::exists(dir_ / "evil.pl"));
}

TEST_F(ServeHostile, GoalsThatTryToEscapeTheSandboxAre403) {
  start();
  // A goal whose callee the sandbox cannot derive is refused before it runs.
  std::vector<Case> cases{
      {"call of a built goal", request("POST", "/api/v1/query", viewer_, R"j({"goal":"G = shell(x), call(G)"})j"), 422,
       "instantiation_error"},
      {"call of a parsed goal",
       request("POST", "/api/v1/query", viewer_, R"j({"goal":"atom_to_term('shell(x)', T, _), call(T)"})j"), 422,
       "instantiation_error"}};
  for (const std::string goal :
       {"shell('touch escaped')", "process_create(path(sh), ['-c', 'touch escaped'], [])",
        "call(shell, 'touch escaped')", "consult('/etc/passwd')",
        "open('escaped', write, S)", "assertz(room(evil))", "retract(room(kitchen))", "setenv(hestia, evil)",
        "catch(shell(x), _, true)", "halt(0)",
        "open(pipe('touch escaped'), read, S)", "asserta((door(D) :- shell(x)))"})
    cases.push_back({goal, request("POST", "/api/v1/query", viewer_, json{{"goal", goal}}.dump()), 403,
                     "permission_error"});
  run(cases);
  EXPECT_FALSE(fs::exists(dir_ / "escaped"));
  EXPECT_FALSE(fs::exists(dir_ / "cli" / "escaped"));
}

TEST_F(ServeHostile, BadTokensAre401AndWrongRoles403) {
  start();
  const auto revoked = token("gone", "caretaker");
  ASSERT_EQ(cli({"token", "revoke", "gone"}).code, 0);
  const std::string door = "/api/v1/doors/door_one";
  const std::string open = R"({"state":"open"})";
  auto with = [&](const std::string& authorization) {
    return "GET /api/v1/doors HTTP/1.1\r\nHost: x\r\nAuthorization: " + authorization + "\r\n\r\n";
  };
  run({
      {"no Authorization", request("GET", "/api/v1/doors", ""), 401, "unauthorized"},
      {"Bearer and nothing", with("Bearer "), 401, "unauthorized"},
      {"a wrong token", with("Bearer 0123456789abcdef"), 401, "unauthorized"},
      {"Basic credentials", with("Basic dXNlcjpwYXNz"), 401, "unauthorized"},
      {"lower-case bearer", with("bearer " + viewer_), 401, "unauthorized"},
      {"a token and more", with("Bearer " + viewer_ + "x"), 401, "unauthorized"},
      {"a revoked token", with("Bearer " + revoked), 401, "unauthorized"},
      {"viewer changes a door", request("PUT", door, viewer_, open), 403, "forbidden"},
      {"viewer posts a hazard", request("POST", "/api/v1/hazards", viewer_, "{}"), 403, "forbidden"},
      {"robot deletes a hazard", request("DELETE", "/api/v1/hazards/h1", robot_), 403, "forbidden"},
      {"robot edits the facts", request("PUT", "/api/v1/facts/thesis_house.pl", robot_, kGoodFacts), 403, "forbidden"},
      {"viewer edits the facts", request("PUT", "/api/v1/facts/thesis_house.pl", viewer_, kGoodFacts), 403,
       "forbidden"},
  });
}

TEST_F(ServeHostile, ATokenOverItsRateIs429WithRetryAfter) {
  start({"--rate-limit", "5/s", "--rate-burst", "5"});
  int limited = 0;
  std::string retry;
  for (int i = 0; i < 12; ++i) {
    const Answer a = exchange(request("GET", "/api/v1/doors", viewer_));
    if (a.status == 429) {
      ++limited;
      const json j = json::parse(a.body, nullptr, false);
      EXPECT_EQ(j.value("error", ""), "rate_limited") << a.body;
      EXPECT_TRUE(j.contains("message")) << a.body;
      const auto at = a.head.find("Retry-After: ");
      ASSERT_NE(at, std::string::npos) << a.head;
      retry = a.head.substr(at + 13, a.head.find("\r\n", at) - at - 13);
    } else {
      EXPECT_EQ(a.status, 200) << a.body;
    }
  }
  EXPECT_GE(limited, 5);
  EXPECT_GE(std::stoi(retry), 1);
  // Another token has its own bucket; health needs none.
  EXPECT_EQ(exchange(request("GET", "/api/v1/doors", robot_)).status, 200);
  still_serving_unchanged();
  // A second later the token may again.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  EXPECT_EQ(exchange(request("GET", "/api/v1/doors", viewer_)).status, 200);
}

// The default rate (2000/s) sustains one token's 1000 requests a second.
// A smaller burst (500, enough for a client that stalls a quarter second
// and catches up) makes the rate itself do it: with the default burst (one
// second's worth) 2500 requests would pass even at a rate of 500/s; with
// this one they would not.
TEST_F(ServeHostile, TheDefaultRateDoesNotThrottleAThousandRequestsASecond) {
  start({"--rate-burst", "500"});
  constexpr int kClients = 2, kEach = 1250;  // 2.5 s at 500 a second each
  std::atomic<int> ok{0}, limited{0};
  const auto t0 = Clock::now();
  std::vector<std::thread> clients;
  for (int k = 0; k < kClients; ++k)
    clients.emplace_back([&] {
      httplib::Client c("127.0.0.1", port_);
      c.set_bearer_token_auth(viewer_);
      c.set_keep_alive(true);
      for (int i = 0; i < kEach; ++i) {
        std::this_thread::sleep_until(t0 + std::chrono::microseconds(2000 * i));
        const auto r = c.Get("/api/v1/doors");
        ok += r && r->status == 200;
        limited += r && r->status == 429;
      }
    });
  for (auto& t : clients) t.join();
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_EQ(limited, 0) << "throttled at " << kClients * kEach / s << " requests a second";
  EXPECT_EQ(ok, kClients * kEach);
  // (On a machine too busy for 1000 a second the rate is lower, and this proves less.)
  RecordProperty("requests_per_second", std::to_string(kClients * kEach / s));
}

TEST_F(ServeHostile, CorsIsOffUnlessAnOriginIsConfigured) {
  start();
  const Answer a = preflight("https://tablet.example", "GET", "/api/v1/doors");
  EXPECT_GE(a.status, 400) << a.head;
  EXPECT_EQ(a.head.find("Access-Control-Allow-Origin"), std::string::npos) << a.head;
  const Answer g = exchange(request("GET", "/api/v1/doors", viewer_, "", "Origin: https://tablet.example\r\n"));
  EXPECT_EQ(g.status, 200);
  EXPECT_EQ(g.head.find("Access-Control-Allow-Origin"), std::string::npos) << g.head;
}

TEST_F(ServeHostile, CorsAnswersTheConfiguredOriginOnly) {
  start({"--cors-origin", "https://tablet.example", "--cors-origin", "http://localhost:3000"});
  const Answer ok = preflight("https://tablet.example");
  EXPECT_EQ(ok.status, 204) << ok.head;
  EXPECT_NE(ok.head.find("Access-Control-Allow-Origin: https://tablet.example"), std::string::npos) << ok.head;
  EXPECT_NE(ok.head.find("Access-Control-Allow-Methods: GET, PUT, POST, DELETE"), std::string::npos) << ok.head;
  EXPECT_NE(ok.head.find("Access-Control-Allow-Headers: Authorization"), std::string::npos) << ok.head;
  const Answer other = preflight("https://evil.example");
  EXPECT_GE(other.status, 400) << other.head;
  EXPECT_EQ(other.head.find("Access-Control-Allow-Origin"), std::string::npos) << other.head;
  const Answer g = exchange(request("GET", "/api/v1/doors", viewer_, "", "Origin: http://localhost:3000\r\n"));
  EXPECT_EQ(g.status, 200);
  EXPECT_NE(g.head.find("Access-Control-Allow-Origin: http://localhost:3000"), std::string::npos) << g.head;
  EXPECT_NE(g.head.find("Vary: Origin"), std::string::npos) << g.head;
  // An error answer carries it too, so a browser script can read the error.
  const Answer b = exchange(request("GET", "/api/v1/doors", "", "", "Origin: https://tablet.example\r\n"));
  EXPECT_EQ(b.status, 401);
  EXPECT_NE(b.head.find("Access-Control-Allow-Origin: https://tablet.example"), std::string::npos) << b.head;
}

// HTTPS with a throwaway self-signed certificate for 127.0.0.1, made by
// the openssl binary; the client verifies the server against it.
class ServeTls : public ServeHostile {
 protected:
  void make_certificate() {
    fs::create_directories(dir_ / "tls");
    cert_ = (dir_ / "tls" / "cert.pem").string();
    key_ = (dir_ / "tls" / "key.pem").string();
    const auto r = run_program("/usr/bin/openssl",
                               {"req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes",
                                "-keyout", key_, "-out", cert_, "-days", "2", "-subj", "/CN=127.0.0.1", "-addext",
                                "subjectAltName=IP:127.0.0.1"},
                               dir_ / "tls");
    ASSERT_EQ(r.code, 0) << r.err;
  }
  std::string cert_, key_;
};

TEST_F(ServeTls, HttpsWithAVerifiedCertificateAndNoPlainHttp) {
  make_certificate();
  viewer_ = token("tablet", "viewer");
  server_ = std::make_unique<Server>(
      dir_, std::vector<std::string>{"--state", state_, "--facts", (dir_ / "house").string(), "--tls-cert", cert_,
                                     "--tls-key", key_});
  port_ = server_->wait_port();
  ASSERT_GT(port_, 0) << server_->err();
  EXPECT_NE(server_->err().find("on https://127.0.0.1:"), std::string::npos) << server_->err();
  httplib::SSLClient c("127.0.0.1", port_);
  c.set_ca_cert_path(cert_.c_str());
  c.enable_server_certificate_verification(true);
  c.set_bearer_token_auth(viewer_);
  auto r = c.Get("/api/v1/doors");
  ASSERT_TRUE(r) << httplib::to_string(r.error());
  EXPECT_EQ(r->status, 200) << r->body;
  EXPECT_TRUE(json::parse(r->body).contains("doors"));
  // A client that trusts another certificate refuses this server.
  httplib::SSLClient wrong("127.0.0.1", port_);
  wrong.set_ca_cert_path("/etc/ssl/certs/ca-certificates.crt");
  wrong.enable_server_certificate_verification(true);
  EXPECT_FALSE(wrong.Get("/api/v1/health"));
  // Plain HTTP to the TLS port gets no answer.
  httplib::Client plain("127.0.0.1", port_);
  plain.set_read_timeout(3, 0);
  const auto p = plain.Get("/api/v1/health");
  EXPECT_TRUE(!p || p->status >= 400);
  // The deadline holds under TLS too: a silent connection is closed.
  Raw raw(port_);
  EXPECT_TRUE(raw.closed_within(std::chrono::seconds(14)));
  r = c.Get("/api/v1/health");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
}

TEST_F(ServeTls, BadCertificateOptionsAreClearErrors) {
  make_certificate();
  auto serve = [&](std::vector<std::string> args) {
    if (args.front() != "--listen") args.insert(args.begin(), {"--listen", "127.0.0.1:0"});
    args.insert(args.begin(), {"serve", "--state", state_});
    return run_program(HESTIA_BIN, args, dir_ / "cli");
  };
  auto r = serve({"--tls-cert", cert_});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--tls-key is missing"), std::string::npos) << r.err;
  r = serve({"--tls-cert", (dir_ / "none.pem").string(), "--tls-key", key_});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("is not a readable file"), std::string::npos) << r.err;
  r = serve({"--tls-cert", key_, "--tls-key", cert_});  // swapped
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("OpenSSL refused them"), std::string::npos) << r.err;
  r = serve({"--listen", "0.0.0.0:0"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--tls-cert"), std::string::npos) << r.err;
}

// SIGKILL while clients change doors; restarted on the same state file,
// every change that got a 2xx is there: the door's state (the last
// acknowledged change of each door) and its log record.
TEST_F(ServeHostile, SigkillLosesNoAcknowledgedDoorChange) {
  start();
  const std::vector<std::string> doors{"door_one", "door_two", "door_three", "door_four"};
  struct Ack {
    std::string door, state;
    std::int64_t seq;
  };
  std::mutex mu;
  std::vector<Ack> acks;
  std::atomic<bool> stop{false};
  std::vector<std::thread> clients;
  for (std::size_t k = 0; k < doors.size(); ++k)
    clients.emplace_back([&, k] {
      httplib::Client c("127.0.0.1", port_);
      c.set_bearer_token_auth(robot_);
      c.set_read_timeout(5, 0);
      for (int i = 0; !stop; ++i) {
        const std::string state = i % 2 ? "open" : "closed";
        const auto r = c.Put("/api/v1/doors/" + doors[k], json{{"state", state}}.dump(), "application/json");
        if (!r) break;  // the server is gone
        if (r->status / 100 == 2) {
          std::lock_guard lock(mu);
          acks.push_back({doors[k], state, json::parse(r->body)["seq"].get<std::int64_t>()});
        }
      }
    });
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  EXPECT_EQ(server_->stop(SIGKILL), 128 + SIGKILL);
  stop = true;
  for (auto& t : clients) t.join();
  ASSERT_GT(acks.size(), 10u) << "too few changes before the kill";

  // Restart on the same state file.
  server_ = std::make_unique<Server>(
      dir_, std::vector<std::string>{"--state", state_, "--facts", (dir_ / "house").string()});
  port_ = server_->wait_port();
  ASSERT_GT(port_, 0) << server_->err();
  httplib::Client c("127.0.0.1", port_);
  c.set_bearer_token_auth(viewer_);
  const auto d = c.Get("/api/v1/doors");
  ASSERT_TRUE(d);
  ASSERT_EQ(d->status, 200) << d->body;
  std::map<std::string, std::string> now;
  const json listed = json::parse(d->body);
  for (const auto& door : listed["doors"])
    now[door["door"].get<std::string>()] = door["state"].get<std::string>();
  // The log as the state file holds it: the newest record of each door.
  std::map<std::string, std::int64_t> newest;
  std::set<std::int64_t> seqs;
  for (const auto& [seq, subject] : log_records(state_)) {
    seqs.insert(seq);
    newest[subject] = std::max(newest[subject], seq);
  }
  std::map<std::string, Ack> last;
  for (const auto& a : acks) {
    EXPECT_TRUE(seqs.count(a.seq)) << a.door << " " << a.state << " seq " << a.seq << " is not in the log";
    if (!last.count(a.door) || last[a.door].seq < a.seq) last[a.door] = a;
  }
  for (const auto& [door, a] : last) {
    EXPECT_GE(newest[door], a.seq) << door;
    // A change committed after the last acknowledged one (killed before
    // its answer) may stand instead.
    if (newest[door] == a.seq) {
      EXPECT_EQ(now[door], a.state) << door << " in " << d->body;
    }
  }
}

}  // namespace
