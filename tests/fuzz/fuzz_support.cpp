#include "fuzz_support.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <system_error>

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

kb::Engine& fuzz_engine() {
  static kb::Engine& e = [] () -> kb::Engine& {
    kb::Engine& engine = kb::Engine::instance();
    engine.load_facts({kb::Engine::default_house()});
    return engine;
  }();
  return e;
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
  return out;
}

void broken_promise(const std::string& what) {
  std::cerr << "hestia fuzz: broken promise: " << what << "\n";
  std::abort();
}

}  // namespace hestia::fuzz
