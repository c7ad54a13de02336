// Fuzz target: a caretaker's facts file through the real load path
// (Engine::load_facts: the C++ lexical pre-pass, then the Prolog reader and
// checks). Promise checked: a file that is refused changes nothing.
#include "fuzz_support.hpp"

int hestia_fuzz_one(const std::uint8_t* data, std::size_t size) {
  using namespace hestia;
  kb::Engine& e = fuzz::fuzz_engine();
  static const fuzz::ScratchFile file("house.pl");
  static const std::string before = fuzz::kb_fingerprint(e);
  file.write(data, size);
  bool loaded = false;
  try {
    e.load_facts({file.path()});
    loaded = true;
  } catch (const kb::FactsError&) {
  } catch (const kb::Error&) {  // e.g. a file the engine cannot read
  }
  if (loaded) e.load_facts({kb::Engine::default_house()});  // back to the house every input starts from
  // One fingerprint per input: it costs four queries, the larger part of an input's time.
  if (fuzz::kb_fingerprint(e) != before)
    fuzz::broken_promise(loaded ? "reloading the default house did not restore it"
                                : "a refused facts file changed the knowledge base");
  return 0;
}
