// What every fuzz target shares (issue #16, docs/fuzzing.md).
//
// Contract
// - A target defines `int hestia_fuzz_one(const std::uint8_t* data,
//   std::size_t size)` and nothing else. It must not throw for any input:
//   an exception the reader is documented to throw (FactsError, CloudError,
//   MapError, PrologError...) is caught there; anything else escaping is a
//   finding (the harness turns it into an abort so libFuzzer records it).
// - Readers that take paths get the input through ScratchFile: a file in a
//   per-process folder under /dev/shm (a tmpfs, so an input costs no disk
//   write), removed when the process exits.
// - fuzz_engine() is the one embedded engine of the process, started once
//   and reused for every input, with the default house loaded and
//   tests/fuzz/kb_watch.pl consulted (what kb_unchanged() asks).
// - Thread safety: none; a fuzzing process runs one input at a time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "hestia/kb/engine.hpp"

namespace hestia::fuzz {

// Limits far below a second, so a looping goal is an expected refusal and
// never a hang (libFuzzer's own -timeout is 1 s above them).
inline constexpr double kGoalSeconds = 0.2;
inline constexpr std::int64_t kGoalInferences = 100'000;

class ScratchFile {
 public:
  // `name` is the file name inside the scratch folder, e.g. "input.pl".
  explicit ScratchFile(const std::string& name);
  const std::filesystem::path& path() const { return path_; }
  // Replaces the file's content with the bytes. Aborts if it cannot (the
  // harness is broken, not the reader).
  const std::filesystem::path& write(const std::uint8_t* data, std::size_t size) const;
  const std::filesystem::path& write(std::string_view text) const;

 private:
  std::filesystem::path path_;
};

// The process's scratch folder (created on first use).
const std::filesystem::path& scratch_dir();

// The engine with the default house loaded, and watch_kb() done.
kb::Engine& fuzz_engine();

// Consults tests/fuzz/kb_watch.pl and lists the dynamic predicates that
// kb_snapshot() and kb_unchanged() watch: call it once the house is loaded
// (fuzz_engine() does; a target that loads its own house calls it after).
// Aborts if the check does not see a change (a self-test).
void watch_kb(kb::Engine& e);

// The CPU seconds one input may use before the watchdog of
// main_libfuzzer.cpp calls it a hang: 1 by default ($HESTIA_FUZZ_HANG_S
// overrides). A target whose reader has limits of its own above that (the
// HTTP target: the service's 2 s query limit) raises it when it starts.
double& hang_limit_s();

// What the house and the robot's state look like, as text: nodes,
// connections, doors, door states and the robot-state snapshot (through
// the typed API), then a SHA-1 of the clauses of every dynamic predicate
// of Hestia's modules (kb_watch.pl). Equal before and after an input
// means the input changed nothing. Costs several queries (about 1 ms
// under ASan): kb_unchanged() asks it only when the generation moved.
std::string kb_fingerprint(kb::Engine& e);

// The knowledge base at one moment: the largest last-modified generation
// of its dynamic predicates (one cheap query; SWI-Prolog moves it on every
// assert, retract, erase or committed transaction that touches one of
// them) and kb_fingerprint().
struct KbSnapshot {
  std::int64_t generation = 0;
  std::string content;
};
KbSnapshot kb_snapshot(kb::Engine& e);

// True if the knowledge base holds what it held at `s`. An unchanged
// generation proves it (no clause of any dynamic predicate was added or
// removed); a moved one (a change made and undone, e.g. a house test's
// state saved and restored) is settled by comparing kb_fingerprint(), and
// if equal, `s` takes the new generation so that the next check is fast.
bool kb_unchanged(kb::Engine& e, KbSnapshot& s);

// What differs between `before`'s fingerprint and the knowledge base's
// now, for a broken promise's message: the first differing section
// (nodes, connections, doors, robot state, clauses hash), before and
// after, each cut to 200 characters.
std::string kb_change(kb::Engine& e, const KbSnapshot& before);

// Called when an input breaks a promise the reader makes (e.g. a rejected
// facts file changed the house): prints what and aborts, so the fuzzer
// keeps the input as a crash.
[[noreturn]] void broken_promise(const std::string& what);

}  // namespace hestia::fuzz

// Defined by each target.
int hestia_fuzz_one(const std::uint8_t* data, std::size_t size);
