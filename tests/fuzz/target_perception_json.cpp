// Fuzz target: the JSON that `hestia perceive` reads: SOD detections (a
// JSON file) and the frame lines of `perceive objects` (JSONL). The first
// byte chooses: even, the rest is a detections file; odd, a JSONL file whose
// every line is read as a frame, as perceive objects does.
#include "fuzz_support.hpp"

#include <algorithm>
#include <string>
#include <string_view>

#include "hestia/perception/detections_io.hpp"

int hestia_fuzz_one(const std::uint8_t* data, std::size_t size) {
  namespace hp = hestia::perception;
  if (size == 0) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    if ((data[0] & 1) == 0) {
      (void)hp::parse_detections(text, "detections.json");
    } else {
      int line = 0;
      for (std::size_t start = 0; start <= text.size();) {
        const std::size_t end = std::min(text.find('\n', start), text.size());
        (void)hp::parse_frame_line(text.substr(start, end - start), "frames.jsonl", ++line, (data[0] & 2) != 0);
        start = end + 1;
      }
    }
  } catch (const hp::InputFormatError&) {
  }
  return 0;
}
