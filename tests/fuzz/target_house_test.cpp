// Fuzz target: a house test file (the reader behind `hestia test`), run
// against the default house under the fuzzing limits. Promise checked:
// house tests leave the knowledge base as they found it.
#include "fuzz_support.hpp"

#include "hestia/kb/api.hpp"

int hestia_fuzz_one(const std::uint8_t* data, std::size_t size) {
  using namespace hestia;
  using kb::Value;
  kb::Engine& e = fuzz::fuzz_engine();
  static const fuzz::ScratchFile file("house.plt");
  static fuzz::KbSnapshot before = fuzz::kb_snapshot(e);
  static const Value limits =
      Value::compound("limits", {Value::real(fuzz::kGoalSeconds), Value::integer(fuzz::kGoalInferences)});
  file.write(data, size);
  try {
    kb::Query q = kb::api::house_test_results(e, file.path().string(), limits, Value::list({}));
    for (int i = 0; i < 200 && q.next(); ++i) {
    }
  } catch (const kb::Error&) {
  }
  if (!fuzz::kb_unchanged(e, before)) fuzz::broken_promise("running house tests changed the knowledge base: " + fuzz::kb_change(e, before));
  return 0;
}
