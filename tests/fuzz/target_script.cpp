// Fuzz target: a task script (api:read_script/3, what `hestia run` and
// `hestia check` read). Promises checked: reading a script changes
// nothing, and whatever is wrong with it comes back as diagnostics: the
// scratch file is always readable, so a kb::Error (a Prolog exception
// escaping read_script/3) is the reader's own failure, a finding.
#include "fuzz_support.hpp"

#include "hestia/kb/api.hpp"

int hestia_fuzz_one(const std::uint8_t* data, std::size_t size) {
  using namespace hestia;
  kb::Engine& e = fuzz::fuzz_engine();
  static const fuzz::ScratchFile file("script.pl");
  static fuzz::KbSnapshot before = fuzz::kb_snapshot(e);
  file.write(data, size);
  try {
    (void)kb::api::read_script(e, file.path().string());
  } catch (const kb::Error& err) {
    fuzz::broken_promise(std::string("the task script reader failed instead of giving diagnostics: ") + err.what());
  }
  if (!fuzz::kb_unchanged(e, before)) fuzz::broken_promise("reading a task script changed the knowledge base: " + fuzz::kb_change(e, before));
  return 0;
}
