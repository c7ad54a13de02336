// Runs one plunit file inside the real embedded engine, so that the rule
// modules see the foreign predicates the hestia binary registers. One
// ctest entry per .plt file: a failure shows the file:line plunit prints.
//
// usage: plunit_runner FILE.plt   (exit 0: all passed, 1: failures/errors)
#include <iostream>

#include "hestia/kb/engine.hpp"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: plunit_runner FILE.plt\n";
    return 1;
  }
  using hestia::kb::Engine;
  using hestia::kb::Value;
  try {
    Engine& kb = Engine::instance();
    kb.holds("set_prolog_flag(hestia_default_house, H)",
             {{"H", Value::atom(Engine::default_house().string())}});
    // Under a sanitizer freed memory is held back (ASan's quarantine), so
    // tests of the resident size have nothing to measure there.
    kb.holds(kSanitized ? "create_prolog_flag(hestia_sanitized, true, [])"
                        : "create_prolog_flag(hestia_sanitized, false, [])");
    // The .plt files load their helpers (tests/kb/prolog/testing.pl) as
    // hestia_tests(testing): test code stays out of the rules folder.
    kb.holds("assertz(user:file_search_path(hestia_tests, D))", {{"D", Value::atom(HESTIA_TEST_PROLOG_DIR)}});
    kb.holds("use_module(library(plunit)), api:load_rules(F)", {{"F", Value::atom(argv[1])}});
    if (!kb.holds("run_tests")) {
      std::cerr << argv[1] << ": some tests failed (see above)\n";
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << argv[1] << ": " << e.what() << "\n";
    return 1;
  }
}
