#include "fuzz_support.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <iostream>
#include <string>
#include <system_error>
#include <vector>

#include "hestia/kb/api.hpp"

namespace hestia::fuzz {
namespace {

struct ScratchDir {
  std::filesystem::path path;
  ScratchDir() {
    std::error_code ec;
    std::filesystem::path base = std::filesystem::is_directory("/dev/shm", ec) ? "/dev/shm" : "/tmp";
    if (const char* t = std::getenv("HESTIA_FUZZ_SCRATCH"); t && *t) base = t;
    path = base / ("hestia-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(path, ec);
    if (ec) {
      std::cerr << "hestia fuzz: cannot create the scratch folder " << path << ": " << ec.message() << "\n";
      std::abort();
    }
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

}  // namespace

const std::filesystem::path& scratch_dir() {
  static const ScratchDir dir;
  return dir.path;
}

ScratchFile::ScratchFile(const std::string& name) : path_(scratch_dir() / name) {}

const std::filesystem::path& ScratchFile::write(const std::uint8_t* data, std::size_t size) const {
  std::ofstream out(path_, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::cerr << "hestia fuzz: cannot write " << path_ << "\n";
    std::abort();
  }
  return path_;
}

const std::filesystem::path& ScratchFile::write(std::string_view text) const {
  return write(reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
}

namespace {
// The check every Prolog target relies on, checked once per process (so
// every fuzz.replay.* run fails if it stops seeing a change): a fact added
// is seen, the same fact removed again is not a change.
void self_check(kb::Engine& e) {
  KbSnapshot s = kb_snapshot(e);
  e.assertz("doors:state(fuzz_self_check, open)");
  const bool seen = !kb_unchanged(e, s);
  e.retract("doors:state(fuzz_self_check, open)");
  if (!seen || !kb_unchanged(e, s) || !kb_unchanged(e, s)) {
    std::cerr << "hestia fuzz: the knowledge-base check (kb_unchanged) does not work: "
              << (seen ? "an undone change is reported" : "an added fact is not seen") << "\n";
    std::abort();
  }
}
}  // namespace

kb::Engine& fuzz_engine() {
  static kb::Engine& e = [] () -> kb::Engine& {
    kb::Engine& engine = kb::Engine::instance();
    engine.load_facts({kb::Engine::default_house()});
    watch_kb(engine);
    return engine;
  }();
  return e;
}

void watch_kb(kb::Engine& e) {
  e.consult(std::filesystem::path(HESTIA_FUZZ_DIR) / "kb_watch.pl");
  e.holds("fuzz_kb_watch:watch_dynamic");
  self_check(e);
}

double& hang_limit_s() {
  static double limit = 1.0;
  return limit;
}

std::string kb_fingerprint(kb::Engine& e) {
  namespace api = kb::api;
  std::string out;
  for (const auto& n : api::nodes(e)) out += n + ",";
  out += "|";
  for (const auto& c : api::connections(e)) out += c.from + ">" + c.to + ":" + c.direction + ":" + c.cost.to_prolog() + ",";
  out += "|";
  for (const auto& d : api::door_states(e)) out += d.door + "=" + d.state + ",";
  out += "|" + api::robot_state_snapshot(e).to_prolog();
  out += "|" + e.first("fuzz_kb_watch:kb_clauses_hash(H)")->get<std::string>("H");
  return out;
}

namespace {
std::int64_t kb_generation(kb::Engine& e) {
  return e.first("fuzz_kb_watch:kb_generation(G)")->get<std::int64_t>("G");
}
}  // namespace

KbSnapshot kb_snapshot(kb::Engine& e) { return {kb_generation(e), kb_fingerprint(e)}; }

bool kb_unchanged(kb::Engine& e, KbSnapshot& s) {
  const std::int64_t now = kb_generation(e);
  if (now == s.generation) return true;
  if (kb_fingerprint(e) != s.content) return false;
  s.generation = now;
  return true;
}

namespace {
std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts(1);
  for (char c : s) {
    if (c == sep) parts.emplace_back();
    else parts.back() += c;
  }
  return parts;
}
}  // namespace

std::string kb_change(kb::Engine& e, const KbSnapshot& before) {
  static const char* const kSections[] = {"nodes", "connections", "doors", "robot state", "clauses hash"};
  const auto a = split(before.content, '|'), b = split(kb_fingerprint(e), '|');
  auto cut = [](const std::string& x) { return x.size() > 200 ? x.substr(0, 200) + "..." : x; };
  for (std::size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
    const std::string x = i < a.size() ? a[i] : "", y = i < b.size() ? b[i] : "";
    if (x == y) continue;
    if (i == 4) {  // the clauses: name the predicates whose clauses differ
      auto ea = split(x, ';'), eb = split(y, ';');
      std::sort(ea.begin(), ea.end());
      std::sort(eb.begin(), eb.end());
      std::vector<std::string> diff;
      std::set_symmetric_difference(ea.begin(), ea.end(), eb.begin(), eb.end(), std::back_inserter(diff));
      std::string names;
      for (const std::string& d : diff) {
        const std::string pred = d.substr(0, d.find('='));
        if (names.find(pred) == std::string::npos) names += (names.empty() ? "" : ", ") + pred;
      }
      return "the clauses of " + cut(names) + " changed";
    }
    return std::string(i < std::size(kSections) ? kSections[i] : "section") + " was [" + cut(x) + "], now [" +
           cut(y) + "]";
  }
  return "the same content, another generation";
}

void broken_promise(const std::string& what) {
  std::cerr << "hestia fuzz: broken promise: " << what << "\n";
  std::abort();
}

}  // namespace hestia::fuzz
