// Fuzz target: a goal typed at the console or given to `hestia query`:
// parsed, checked by the sandbox and run under limits (0.2 s, 10^5
// inferences), at most 100 solutions. Promise checked: a sandboxed goal
// changes nothing.
#include "fuzz_support.hpp"

#include <string_view>

int hestia_fuzz_one(const std::uint8_t* data, std::size_t size) {
  using namespace hestia;
  kb::Engine& e = fuzz::fuzz_engine();
  static fuzz::KbSnapshot before = fuzz::kb_snapshot(e);
  const std::string_view goal(reinterpret_cast<const char*>(data), size);
  try {
    kb::Query q = e.query(goal, {}, kb::QueryLimits{fuzz::kGoalSeconds, fuzz::kGoalInferences, true});
    for (int i = 0; i < 100 && q.next(); ++i) {
    }
  } catch (const kb::Error&) {
  }
  if (!fuzz::kb_unchanged(e, before)) fuzz::broken_promise("a sandboxed goal changed the knowledge base: " + fuzz::kb_change(e, before));
  return 0;
}
