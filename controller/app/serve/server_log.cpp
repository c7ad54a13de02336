#include "server_log.hpp"

#include <mutex>
#include <optional>
#include <ostream>
#include <streambuf>

#include "errors.hpp"
#include "time_text.hpp"

namespace hestia::controller::serve {
namespace {

using Clock = std::chrono::steady_clock;
using json = nlohmann::ordered_json;

thread_local std::optional<Clock::time_point> t_started;
thread_local std::string t_token;

double now_s() { return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count(); }

}  // namespace

LogFormat parse_log_format(const std::string& text) {
  if (text == "text") return LogFormat::Text;
  if (text == "json") return LogFormat::Json;
  throw UsageError("--log-format '" + text + "' is not text or json",
                   "text: hestia: lines as other commands write them; json: one JSON object per line");
}

void begin_request() {
  t_started = Clock::now();
  t_token.clear();
}

void note_token(const std::string& name) { t_token = name; }

std::pair<double, std::string> take_request() {
  double ms = 0;
  if (t_started) ms = std::chrono::duration<double, std::milli>(Clock::now() - *t_started).count();
  t_started.reset();
  return {ms, std::exchange(t_token, std::string())};
}

struct ServerLog::Lock {
  std::mutex mu;
};

// Collects what is written to stream() in json mode and logs each line.
class ServerLog::LineBuf : public std::streambuf {
 public:
  explicit LineBuf(ServerLog& log) : log_(log) {}

 protected:
  int_type overflow(int_type ch) override {
    if (traits_type::eq_int_type(ch, traits_type::eof())) return traits_type::not_eof(ch);
    put(traits_type::to_char_type(ch));
    return ch;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    for (std::streamsize i = 0; i < n; ++i) put(s[i]);
    return n;
  }

 private:
  void put(char ch) {
    std::lock_guard lock(mu_);
    if (ch != '\n') {
      pending_ += ch;
      if (pending_.size() < kMaxLine) return;
    }
    std::string text = std::exchange(pending_, std::string());
    if (text.empty()) return;
    static const std::string kWarning = "hestia: warning: ", kPrefix = "hestia: ";
    if (text.rfind(kWarning, 0) == 0)
      log_.line("warning", "warning", text.substr(kWarning.size()), json::object());
    else
      log_.line("info", "log", text.rfind(kPrefix, 0) == 0 ? text.substr(kPrefix.size()) : text, json::object());
  }

  ServerLog& log_;
  std::mutex mu_;
  std::string pending_;
};

ServerLog::ServerLog(std::ostream& err, LogFormat format)
    : err_(err), format_(format), lock_(std::make_unique<Lock>()) {
  // Text too goes through the line buffer: a warning from another thread
  // then never lands inside an access line.
  buf_ = std::make_unique<LineBuf>(*this);
  stream_ = std::make_unique<std::ostream>(buf_.get());
}

ServerLog::~ServerLog() = default;

std::ostream& ServerLog::stream() { return *stream_; }

void ServerLog::write_line(const std::string& text) {
  std::lock_guard lock(lock_->mu);
  err_ << text << '\n';
  err_.flush();
}

void ServerLog::line(const std::string& level, const std::string& event, const std::string& message,
                     const json& fields) {
  if (format_ == LogFormat::Text) {
    write_line(std::string("hestia: ") + (level == "warning" ? "warning: " : "") + message);
    return;
  }
  json j{{"time", iso_time(now_s())}, {"level", level}, {"event", event}, {"message", message}};
  if (fields.is_object())
    for (const auto& [k, v] : fields.items()) j[k] = v;
  write_line(j.dump(-1, ' ', false, json::error_handler_t::replace));
}

void ServerLog::info(const std::string& event, const std::string& message, const json& fields) {
  line("info", event, message, fields);
}

void ServerLog::warn(const std::string& message, const json& fields) { line("warning", "warning", message, fields); }

void ServerLog::access(const AccessRecord& r) {
  char ms[32];
  std::snprintf(ms, sizeof ms, "%.2f", r.duration_ms);
  if (format_ == LogFormat::Text) {
    write_line("hestia: request " + r.method + " " + r.path + " " + std::to_string(r.status) + " " + ms +
               " ms token=" + (r.token.empty() ? "-" : r.token) + " from " + r.remote);
    return;
  }
  json j{{"time", iso_time(now_s())},
         {"level", "info"},
         {"event", "request"},
         {"message", r.method + " " + r.path + " " + std::to_string(r.status)},
         {"method", r.method},
         {"path", r.path},
         {"status", r.status},
         {"duration_ms", std::stod(ms)},
         {"token", r.token.empty() ? json(nullptr) : json(r.token)},
         {"remote", r.remote}};
  write_line(j.dump(-1, ' ', false, json::error_handler_t::replace));
}

}  // namespace hestia::controller::serve
