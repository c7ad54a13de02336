// Fuzz target: a task script (api:read_script/3, what `hestia run` and
// `hestia check` read). Promise checked: reading a script changes nothing.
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
  } catch (const kb::Error&) {
  }
  if (!fuzz::kb_unchanged(e, before)) fuzz::broken_promise("reading a task script changed the knowledge base");
  return 0;
}
