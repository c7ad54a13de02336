#include "hestia/perception/detections_io.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

namespace hestia::perception {
namespace {

using json = nlohmann::json;

constexpr double kMaxPixel = 1e6;  // keeps a box value well inside int

int pixel(const json& v, bool upper) {
  const double d = v.get<double>();
  return static_cast<int>(upper ? std::ceil(d) : std::floor(d));
}

}  // namespace

std::vector<Detection> parse_detections(std::string_view text, const std::string& file) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number like 1e400
    throw InputFormatError("detections '" + file + "': not valid JSON (" + e.what() + ")");
  }
  if (j.is_object() && j.contains("detections")) j = j["detections"];
  if (!j.is_array())
    throw InputFormatError("detections '" + file +
                           "': expected a list of {\"label\",\"score\",\"box\":[x0,y0,x1,y1]}");
  std::vector<Detection> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const json& d = j[i];
    const std::string where = "detections '" + file + "': item " + std::to_string(i) + ": ";
    if (!d.is_object() || !d.contains("label") || !d["label"].is_string() || d["label"].get<std::string>().empty() ||
        !d.contains("box") || !d["box"].is_array() || d["box"].size() != 4)
      throw InputFormatError(where + "needs a \"label\" (text) and a \"box\" [x0, y0, x1, y1] in pixels");
    for (const auto& v : d["box"]) {
      if (!v.is_number()) throw InputFormatError(where + "box values must be numbers (pixels)");
      const double p = v.get<double>();
      if (!(std::abs(p) <= kMaxPixel))  // also NaN
        throw InputFormatError(where + "box value " + v.dump() + " is outside +-1000000 pixels");
    }
    Detection det;
    det.label = d["label"].get<std::string>();
    det.x0 = pixel(d["box"][0], false);
    det.y0 = pixel(d["box"][1], false);
    det.x1 = pixel(d["box"][2], true);
    det.y1 = pixel(d["box"][3], true);
    if (d.contains("score")) {
      if (!d["score"].is_number() || !(d["score"].get<double>() >= 0) || d["score"].get<double>() > 1)
        throw InputFormatError(where + "score must be a number in [0, 1]");
      det.score = d["score"].get<double>();
    }
    out.push_back(det);
  }
  return out;
}

std::optional<FrameLine> parse_frame_line(std::string_view text, const std::string& file, int line, bool optical) {
  if (text.find_first_not_of(" \t\r") == std::string_view::npos) return std::nullopt;
  const std::string where = file + ":" + std::to_string(line) + ":1: ";
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputFormatError(file + ":" + std::to_string(line) + ":" + std::to_string(e.byte) +
                           ": not valid JSON; each line is one frame object");
  } catch (const json::exception& e) {  // out_of_range: a number like 1e400
    throw InputFormatError(file + ":" + std::to_string(line) + ":1: not valid JSON (" + e.what() + ")");
  }
  if (!j.is_object() || !j.contains("cloud") || !j["cloud"].is_string() || !j.contains("pose") ||
      !j["pose"].is_array() || j["pose"].size() != 6 || !j.contains("labels") || !j["labels"].is_object())
    throw InputFormatError(where +
                           "a frame is {\"frame\": N, \"cloud\": \"file.pcd\", "
                           "\"pose\": [x,y,z,roll,pitch,yaw], \"labels\": {\"label\": probability, ...}}");
  double v[6];
  for (std::size_t i = 0; i < 6; ++i) {
    const json& p = j["pose"][i];
    if (!p.is_number() || !std::isfinite(p.get<double>()))
      throw InputFormatError(where + "pose values must be finite numbers (metres, radians)");
    v[i] = p.get<double>();
  }
  FrameLine f;
  f.cloud = j["cloud"].get<std::string>();
  if (f.cloud.empty()) throw InputFormatError(where + "\"cloud\" must name a .pcd file");
  f.pose = {v[0], v[1], v[2], v[3], v[4], v[5], optical};
  for (auto& [k, p] : j["labels"].items()) {
    if (!p.is_number() || !(p.get<double>() >= 0) || p.get<double>() > 1)
      throw InputFormatError(where + "the probability of '" + k + "' must be a number in [0, 1]");
    f.labels[k] = p.get<double>();
  }
  return f;
}

}  // namespace hestia::perception
