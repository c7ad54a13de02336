// The server's own log on stderr (`hestia serve --log-format text|json`):
// its start and stop, warnings, what the retention policy pruned, and one
// access line per request.
//
// text: "hestia: MESSAGE" lines as every hestia command writes them, and
//   access lines "hestia: request GET /api/v1/route 200 0.84 ms token=tablet
//   from 127.0.0.1".
// json: one JSON object per line, {"time" (ISO 8601 UTC, ms),"level"
//   (info|warning),"event" (start|stop|warning|retention|request|log),
//   "message"} and, for a request, "method","path","status","duration_ms",
//   "token" (null: none),"remote". Lines written to stream() (e.g. the
//   event feed's warnings) become {"event":"log"} objects, "hestia: warning: "
//   lines {"level":"warning","event":"warning"}.
//
// What is never logged: the bearer token (only the name of the token that
// authenticated), request bodies, query strings (a path only).
//
// Bounds: nothing is queued. Each line is written under one mutex straight
// to the stream and flushed; stream() keeps at most one partial line of at
// most kMaxLine bytes (a longer one is written in pieces). A stderr that
// blocks slows the requests that log, it never grows memory.
//
// Thread safety: every member may be called from any thread; a line is
// never interleaved with another. stream() is meant for one writer at a
// time per line (the event feed writes each warning with one insertion
// chain under its own lock).
#pragma once

#include <chrono>
#include <iosfwd>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

namespace hestia::controller::serve {

enum class LogFormat { Text, Json };

// "text" or "json"; throws UsageError for anything else.
LogFormat parse_log_format(const std::string& text);

struct AccessRecord {
  std::string method, path, remote;
  int status = 0;
  double duration_ms = 0;  // from routing to the response written, milliseconds
  std::string token;       // the token's name; empty: none (health, or refused with 401)
};

class ServerLog {
 public:
  static constexpr std::size_t kMaxLine = 16 * 1024;

  ServerLog(std::ostream& err, LogFormat format);
  ~ServerLog();
  ServerLog(const ServerLog&) = delete;
  ServerLog& operator=(const ServerLog&) = delete;

  LogFormat format() const { return format_; }

  // One line: text "hestia: MESSAGE" (warning: "hestia: warning: MESSAGE"),
  // json {"time","level","event","message", ...fields}.
  void info(const std::string& event, const std::string& message, const nlohmann::ordered_json& fields = {});
  void warn(const std::string& message, const nlohmann::ordered_json& fields = {});
  void access(const AccessRecord& r);

  // A stream whose lines are logged, each as one line() (in json an
  // object; a "hestia: warning: " line a warning). For code that writes
  // "hestia: ..." lines to an ostream (the event feed).
  std::ostream& stream();

 private:
  void line(const std::string& level, const std::string& event, const std::string& message,
            const nlohmann::ordered_json& fields);
  void write_line(const std::string& text);
  class LineBuf;

  std::ostream& err_;
  LogFormat format_;
  std::unique_ptr<LineBuf> buf_;
  std::unique_ptr<std::ostream> stream_;
  struct Lock;
  std::unique_ptr<Lock> lock_;
};

// The access record of the request the calling thread is answering: a
// request's handler runs on one cpp-httplib worker thread from routing to
// its logger, so these are per thread. begin_request() at routing,
// note_token() once the token is known, take_request() in the logger.
void begin_request();
void note_token(const std::string& name);
// The time since begin_request() in ms (0 if it was not called: a request
// refused before routing) and the token noted; resets both.
std::pair<double, std::string> take_request();

}  // namespace hestia::controller::serve
