// Fuzz target: a caretaker's facts file through the real load path
// (Engine::load_facts: the C++ lexical pre-pass, then the Prolog reader and
// checks). Promises checked: a file that is refused changes nothing, and is
// refused with diagnostics (FactsError). The scratch file always exists and
// is readable, so any other kb::Error (a Prolog exception escaping
// load_house/2, api:load_house failing) is the reader's own failure, which
// the user would see as an internal error instead of FILE:LINE:COL: a
// finding (docs/fuzzing.md, finding 12 was one, seen only in the corpus
// while this target still let such errors pass).
//
// A file that loads replaces the house, and the next input starts from
// that house, not from a reloaded default one: load_facts reads and checks
// only the files it is given (nothing in facts.pl or house_check.pl reads
// the house in force) and replaces every house fact, so what an input does
// does not depend on the house before it. A reload per loaded input was
// most of this target's time (docs/fuzzing.md, "Speed").
#include "fuzz_support.hpp"

int hestia_fuzz_one(const std::uint8_t* data, std::size_t size) {
  using namespace hestia;
  kb::Engine& e = fuzz::fuzz_engine();
  static const fuzz::ScratchFile file("house.pl");
  static fuzz::KbSnapshot before = fuzz::kb_snapshot(e);
  file.write(data, size);
  bool loaded = false;
  try {
    e.load_facts({file.path()});
    loaded = true;
  } catch (const kb::FactsError&) {
  } catch (const kb::Error& err) {
    fuzz::broken_promise(std::string("the facts reader failed instead of giving diagnostics: ") + err.what());
  }
  if (loaded)
    before = fuzz::kb_snapshot(e);  // the house the next input starts from
  else if (!fuzz::kb_unchanged(e, before))
    fuzz::broken_promise("a refused facts file changed the knowledge base: " + fuzz::kb_change(e, before));
  return 0;
}
