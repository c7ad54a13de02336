// Readers of the JSON that `hestia perceive` takes from outside: the 2D
// detections of the Superficial Object Detector (a JSON file) and the frame
// list of `perceive objects` (JSONL, one frame per line).
//
// Contract
// - Detections: a JSON array, or an object whose "detections" is one, of
//   {"label": text (not empty), "box": [x0, y0, x1, y1] pixels, "score":
//   number in [0, 1] (optional, default 1)}. Box values are rounded outwards
//   to whole pixels and must lie within +-1e6 (a box far outside any image
//   is a mistake, and would not fit an int).
// - A frame line: {"cloud": "file.pcd", "pose": [x, y, z, roll, pitch, yaw]
//   (metres, radians), "labels": {"label": probability in [0, 1], ...}};
//   other keys (e.g. "frame") are ignored. A line of only blanks is no
//   frame (nullopt). The cloud path is returned as written.
// - Errors: InputFormatError whose message starts with where the problem
//   is ("detections 'F': item I: ..." or "F:LINE:COL: ...") and says what
//   a valid input looks like. Nothing else is thrown except std::bad_alloc.
// - Thread safety: pure functions.
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "hestia/perception/cloud.hpp"
#include "hestia/perception/superficial.hpp"

namespace hestia::perception {

class InputFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// `file` names the input in messages.
std::vector<Detection> parse_detections(std::string_view text, const std::string& file);

struct FrameLine {
  std::string cloud;  // as written; relative to the JSONL file's folder
  SensorPose pose;    // `optical` as given to parse_frame_line
  std::map<std::string, double> labels;
};

// `file` and `line` (1-based) name the line in messages.
std::optional<FrameLine> parse_frame_line(std::string_view text, const std::string& file, int line, bool optical);

}  // namespace hestia::perception
