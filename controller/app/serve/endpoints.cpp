// The endpoints beyond the service's own: see endpoints.hpp.
#include "endpoints.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <cerrno>
#include <cstring>
#include <mutex>

#include "answers.hpp"
#include "hazard_shapes.hpp"
#include "hestia/kb/hazard_shape_json.hpp"
#include "temp_dir.hpp"
#include "hestia/controller/route.hpp"
#include "time_text.hpp"

extern char** environ;

namespace hestia::controller::serve {

namespace fs = std::filesystem;

void send_json(httplib::Response& res, int status, const json& body) {
  res.status = status;
  // A client's bytes that are not UTF-8 (a message may quote them) are
  // replaced, not thrown about: dump() would throw type_error 316.
  res.set_content(body.dump(-1, ' ', false, json::error_handler_t::replace) + "\n", "application/json");
}

namespace {

const char* type_name(FieldType t) {
  switch (t) {
    case FieldType::String: return "a string";
    case FieldType::Number: return "a number";
    case FieldType::Object: return "an object";
    case FieldType::Array: return "a list";
  }
  return "?";
}

bool has_type(const json& v, FieldType t) {
  switch (t) {
    case FieldType::String: return v.is_string();
    case FieldType::Number: return v.is_number();
    case FieldType::Object: return v.is_object();
    case FieldType::Array: return v.is_array();
  }
  return false;
}

// `hint`: what to send instead (an example body, or the fields there are).
UsageError invalid_body(const std::string& field, const std::string& message, const std::string& hint) {
  return UsageError(message, hint, "invalid_body", {{"field", field}});
}

// A required query parameter; UsageError naming it and the endpoint.
std::string param(const httplib::Request& req, const char* name, const std::string& example) {
  const std::string v = req.get_param_value(name);
  if (v.empty())
    throw UsageError(req.method + " " + req.path + " needs the parameter " + name, "e.g. " + example, "usage",
                     {{"parameter", name}});
  return v;
}

}  // namespace

json object_body(const httplib::Request& req, const std::vector<Field>& fields, const std::string& example,
                 const std::vector<std::string>& more) {
  json body;
  try {
    body = json::parse(req.body);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number like 1e400
    throw UsageError(std::string("the request body is not JSON: ") + e.what(), "send e.g. " + example,
                     "invalid_json");
  }
  if (!body.is_object()) throw invalid_body("", "the request body must be a JSON object, not " + body.dump(), "send e.g. " + example);
  for (const auto& f : fields) {
    const auto it = body.find(f.name);
    if (it == body.end()) {
      if (f.required) throw invalid_body(f.name, "the body needs the field \"" + f.name + "\"", "send e.g. " + example);
      continue;
    }
    if (!has_type(*it, f.type))
      throw invalid_body(f.name, "\"" + f.name + "\" must be " + type_name(f.type) + ", not " + it->dump(),
                         "send e.g. " + example);
  }
  for (const auto& [key, value] : body.items()) {
    bool known = std::find(more.begin(), more.end(), key) != more.end();
    for (const auto& f : fields) known = known || f.name == key;
    if (!known) {
      std::string names;
      for (const auto& f : fields) names += (names.empty() ? "" : ", ") + f.name;
      for (const auto& m : more) names += ", " + m;
      throw invalid_body(key, "unknown field \"" + key + "\"", "the fields are " + names + ", e.g. " + example);
    }
  }
  return body;
}

std::string token_source(const TokenInfo& who, const json& body) {
  std::string source = "token:" + who.name;
  if (body.contains("source") && !body["source"].get<std::string>().empty())
    source += "/" + body["source"].get<std::string>();
  return source;
}

namespace endpoints {

void waypoints(House& h, const httplib::Request& req, httplib::Response& res) {
  const std::string example = "/api/v1/waypoints?from=kitchen&to=bedroom";
  const std::string from = param(req, "from", example), to = param(req, "to", example);
  send_json(res, 200, waypoints_json(from, to, route_targets(h.kb.engine(), from, to)));
}

void hazards(House& h, const httplib::Request&, httplib::Response& res) {
  send_json(res, 200, hazards_json(h.kb, kb::KnowledgeBase::now(), std::nullopt, /*expire=*/false));
}

void post_hazard(House& h, const httplib::Request& req, httplib::Response& res, const TokenInfo& who) {
  const std::string example =
      R"({"id":"bag_1","kind":"obstacle","room":"corridor","shape":"circle","center":[3.0,0.2],"radius":0.3,)"
      R"("confidence":0.9,"source":"tablet"})";
  // The shape's own fields sit in the hazard object (docs/json.md);
  // shape_from_json checks them.
  const json body = object_body(req,
                                {{"id", FieldType::String, true},
                                 {"kind", FieldType::String, true},
                                 {"room", FieldType::String, true},
                                 {"shape", FieldType::String, true},
                                 {"confidence", FieldType::Number},
                                 {"source", FieldType::String}},
                                example, {"center", "radius", "points", "size", "yaw"});
  kb::HazardRecord rec;
  rec.id = body["id"].get<std::string>();
  rec.kind = body["kind"].get<std::string>();
  rec.room = body["room"].get<std::string>();
  for (const char* f : {"id", "kind", "room"})
    if (body[f].get<std::string>().empty()) throw invalid_body(f, std::string("\"") + f + "\" must not be empty", "send e.g. " + example);
  // Only the fields of the shape given: a "size" on a circle is a mistake
  // the client should hear of, not a field silently dropped.
  const std::map<std::string, std::vector<std::string>> shape_fields{
      {"circle", {"center", "radius"}}, {"polygon", {"points"}}, {"box", {"center", "size", "yaw"}},
      {"sphere", {"center", "radius"}}};
  if (const auto it = shape_fields.find(body["shape"].get<std::string>()); it != shape_fields.end())
    for (const char* f : {"center", "radius", "points", "size", "yaw"})
      if (body.contains(f) && std::find(it->second.begin(), it->second.end(), f) == it->second.end())
        throw invalid_body(f, std::string("a ") + it->first + " has no \"" + f + "\"",
                           "send e.g. " + example + " (docs/json.md lists each shape's fields)");
  try {
    rec.shape = kb::shape_from_json(body);
  } catch (const kb::ShapeError& e) {
    throw invalid_body("shape", e.what(), "send e.g. " + example);
  }
  rec.confidence = body.contains("confidence") ? body["confidence"].get<double>() : 1.0;
  if (!(rec.confidence >= 0 && rec.confidence <= 1))
    throw invalid_body("confidence", "\"confidence\" must be from 0 to 1, not " + body["confidence"].dump(),
                       "send e.g. " + example);
  rec.source = token_source(who, body);
  rec.time = kb::KnowledgeBase::now();
  const std::int64_t seq = h.kb.add_hazard(rec);  // checked against the facts, committed, then believed
  json answer = observed_hazard_json(rec);
  answer["seq"] = seq;
  send_json(res, 201, answer);
}

void delete_hazard(House& h, const httplib::Request& req, httplib::Response& res, const TokenInfo& who) {
  const std::string id = req.matches[1];
  for (const auto& z : kb::api::marked_hazards(h.kb.engine()))
    if (z.id == id)
      throw InputError("hazard_marked", "the hazard '" + id + "' is marked in the house's facts (hazard/4)",
                       "remove it from the facts file; only observed hazards can be deleted", {{"hazard", id}}, 409);
  const std::string source = "token:" + who.name;
  const double now = kb::KnowledgeBase::now();
  const std::int64_t seq = h.kb.remove_hazard(id, source, now);  // 0: there was none, nothing written
  if (seq == 0) {
    std::vector<std::string> ids;
    for (const auto& r : h.kb.store()->hazards()) ids.push_back(r.id);
    std::vector<std::string> close;
    for (const auto& i : ids)
      if (edit_distance(i, id) <= 2) close.push_back(i);
    throw InputError("unknown_hazard", "no observed hazard '" + id + "'", "GET /api/v1/hazards lists them",
                     {{"hazard", id}, {"suggestions", close}}, 404);
  }
  send_json(res, 200, {{"id", id}, {"removed", true}, {"source", source}, {"time", iso_time(now)}, {"seq", seq}});
}

void people(House& h, httplib::Response& res, bool biometric) { send_json(res, 200, people_json(h.kb, biometric)); }

void tasks(House& h, const httplib::Request& req, httplib::Response& res) {
  double now = kb::KnowledgeBase::now();
  if (req.has_param("now")) {
    try {
      now = parse_time(req.get_param_value("now"), now);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what(), "now: epoch seconds, 2026-12-13T09:00:00Z, or an age such as 2h", "usage",
                       {{"parameter", "now"}});
    }
  }
  send_json(res, 200, tasks_json(h.kb, now));
}

void log(House& h, const httplib::Request& req, httplib::Response& res) {
  double since = -std::numeric_limits<double>::infinity();
  if (req.has_param("since")) {
    try {
      since = parse_time(req.get_param_value("since"), kb::KnowledgeBase::now());
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what(), "since: epoch seconds, 2026-12-13T09:00:00Z, or an age such as 2h", "usage",
                       {{"parameter", "since"}});
    }
  }
  std::size_t limit = kLogDefault;
  if (req.has_param("limit")) {
    const std::string t = req.get_param_value("limit");
    if (t.empty() || t.size() > 6 || t.find_first_not_of("0123456789") != std::string::npos || std::stoul(t) < 1 ||
        std::stoul(t) > kLogMax)
      throw UsageError("limit must be a whole number from 1 to " + std::to_string(kLogMax) + ", not '" + t + "'",
                       "page with since= (the time of the last entry you have)", "usage", {{"parameter", "limit"}});
    limit = std::stoul(t);
  }
  send_json(res, 200, log_json(h.kb.store(), since, limit));
}

void query(House& h, const httplib::Request& req, httplib::Response& res) {
  const json body = object_body(req, {{"goal", FieldType::String, true}}, R"x({"goal":"door(D)"})x");
  const kb::QueryLimits limits{kQuerySeconds, kQueryInferences, /*sandboxed=*/true};
  send_json(res, 200, run_query(h.kb.engine(), body["goal"].get<std::string>(), limits, kQueryMaxSolutions).to_json());
}

namespace {

// `name` as a plain file name of a facts file: no folder, no "..", ".pl".
std::string facts_file_name(const std::string& name) {
  if (name.empty() || name.find('/') != std::string::npos || name.find('\\') != std::string::npos ||
      name == "." || name == ".." || name.find('\0') != std::string::npos || fs::path(name).extension() != ".pl")
    throw UsageError("file '" + name + "' is not the plain name of a facts file (NAME.pl, no folder)",
                     "name one of the house's .pl files, e.g. file=house.pl", "invalid_file_name", {{"file", name}});
  return name;
}

}  // namespace

void check_facts(House& h, const httplib::Request& req, httplib::Response& res) {
  const std::string name = req.has_param("file") ? facts_file_name(req.get_param_value("file")) : "posted.pl";
  const TempDir tmp("hestia-serve", "for the facts to check");
  const fs::path text = tmp.path() / name;
  {
    std::ofstream out(text, std::ios::binary);
    out << req.body;
    if (!out.flush()) throw kb::Error("cannot write " + text.string());
  }
  // In place of the house's file of that name, beside its other files, so
  // names they declare are known; a name the house lacks: the text alone.
  std::vector<fs::path> files;
  bool replaced = false;
  for (const auto& f : kb::Engine::expand_facts_paths(h.facts.empty() ? std::vector<fs::path>{kb::Engine::default_house()}
                                                                      : h.facts)) {
    if (req.has_param("file") && f.filename() == name) {
      files.push_back(text);
      replaced = true;
    } else {
      files.push_back(f);
    }
  }
  if (!replaced) files = {text};
  std::vector<kb::Diagnostic> diags = kb::Engine::instance().check_facts(files);
  for (auto& d : diags)
    if (fs::path(d.file) == text) d.file = name;  // the client's name, not the temporary path
  send_json(res, 200, diagnostics_json(diags));
}

namespace {

// Writes `text` to `path` and flushes it to the disk; kb::Error if it fails.
void write_synced(const fs::path& path, const std::string& text) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  bool ok = fd >= 0;
  for (std::size_t done = 0; ok && done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    ok = n > 0;
    if (ok) done += static_cast<std::size_t>(n);
  }
  ok = ok && ::fsync(fd) == 0;
  if (fd >= 0) ok = ::close(fd) == 0 && ok;
  if (!ok) throw kb::Error("cannot write " + path.string() + ": " + std::strerror(errno));
}

void sync_folder(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);  // the renames are durable; a failure here loses nothing written
    ::close(fd);
  }
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

void put_facts(House& h, const httplib::Request& req, httplib::Response& res, const TokenInfo& who) {
  static std::mutex edits;  // one edit of the house at a time
  const std::lock_guard lock(edits);
  const std::string name = facts_file_name(req.matches[1]);
  const std::vector<fs::path> house =
      kb::Engine::expand_facts_paths(h.facts.empty() ? std::vector<fs::path>{kb::Engine::default_house()} : h.facts);
  fs::path target;
  std::string names;
  for (const auto& f : house) {
    names += (names.empty() ? "" : ", ") + f.filename().string();
    if (f.filename() == name) target = f;
  }
  if (target.empty())
    throw InputError("unknown_facts_file", "the house has no facts file '" + name + "'", "its files are " + names,
                     {{"file", name}}, 404);
  const fs::path dir = target.parent_path();
  const fs::path fresh = dir / ("." + name + ".new");
  // Writable is what a write says (access(2) would say yes to root on a
  // read-only mount).
  const int probe = ::open(fresh.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (probe >= 0) ::close(probe);
  if (probe < 0 && (errno == EACCES || errno == EPERM || errno == EROFS))
    throw InputError("house_read_only", "the house's folder " + dir.string() + " is not writable, so " + name +
                                            " cannot be edited here",
                     "serve a copy you own: cp -r " + dir.string() + " ~/my-house && hestia serve --facts ~/my-house",
                     {{"file", name}, {"folder", dir.string()}}, 409);
  // Checked in place: the new text beside the house's other files.
  write_synced(fresh, req.body);
  std::vector<fs::path> files;
  for (const auto& f : house) files.push_back(f == target ? fresh : f);
  std::vector<kb::Diagnostic> diags;
  try {
    diags = kb::Engine::instance().check_facts(files);
  } catch (...) {
    fs::remove(fresh);
    throw;
  }
  bool errors = false;
  for (auto& d : diags) {
    if (fs::path(d.file) == fresh) d.file = name;
    errors = errors || d.severity == kb::Diagnostic::Severity::Error;
  }
  if (errors) {
    fs::remove(fresh);
    throw InputError("invalid_facts", "the new " + name + " has errors; nothing was changed",
                     "fix them (POST /api/v1/facts/check lists them) and send it again",
                     {{"file", name}, {"diagnostics", diagnostics_json(diags)}}, 422);
  }
  // The previous text stays on disk; then the new one takes the name.
  const fs::path prev = dir / (name + ".prev");
  write_synced(prev, read_file(target));
  fs::rename(fresh, target);
  sync_folder(dir);
  const std::vector<kb::Diagnostic> warnings = kb::Engine::instance().load_facts(house);  // checked above
  const double now = kb::KnowledgeBase::now();
  const std::string source = "token:" + who.name;
  const std::int64_t seq = h.kb.log_event("facts_replaced", name, json{{"source", source}, {"previous", prev.filename().string()}}.dump(), now);
  send_json(res, 200, {{"file", name}, {"previous", prev.filename().string()}, {"source", source},
                       {"time", iso_time(now)}, {"seq", seq}, {"warnings", diagnostics_json(warnings)}});
}

namespace {

// Runs this program (`hestia`) with `args`; its stdout, exit code. Killed
// after `seconds`. Throws kb::Error if it cannot start or ran too long.
std::pair<std::string, int> run_self(const std::vector<std::string>& args, int seconds) {
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) throw kb::Error("cannot make a pipe for the house tests");
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, pipe_fds[1], 1);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addclosefrom_np(&fa, 3);  // not the server's sockets, nor its lock
  std::vector<std::string> all{"hestia"};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, "/proc/self/exe", &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(pipe_fds[1]);
  if (rc != 0) {
    ::close(pipe_fds[0]);
    throw kb::Error("cannot start hestia for the house tests");
  }
  std::string out;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  bool timed_out = false;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{pipe_fds[0], POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
    char buf[4096];
    const ssize_t n = ::read(pipe_fds[0], buf, sizeof buf);
    if (n <= 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  ::close(pipe_fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (timed_out)
    throw CommandError("tests_timeout", "the house tests ran over " + std::to_string(seconds) + " s and were stopped",
                       "run them with `hestia test` to see which one hangs", nullptr, kInputError, 503);
  return {out, WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status)};
}

}  // namespace

void tests(House& h, httplib::Response& res) {
  std::vector<std::string> args{"test", "--json"};
  for (const auto& f : h.facts) args.insert(args.end(), {"--facts", f.string()});
  const auto [out, code] = run_self(args, kTestsSeconds);
  const json j = json::parse(out, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || out.empty())
    throw CommandError("tests_failed_to_run", "the house tests did not run (hestia test exited " +
                                                  std::to_string(code) + " without a result)",
                       "run `hestia test --json` with the same facts to see why", nullptr, kInputError, 500);
  // An error object (no tests beside the facts, ...) keeps its meaning.
  if (j.contains("error")) return send_json(res, j["error"] == "no_tests" ? 404 : 422, j);
  send_json(res, 200, j);
}

}  // namespace endpoints
}  // namespace hestia::controller::serve
