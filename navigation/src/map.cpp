#include "hestia/navigation/map.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "hestia/perception/image/declared_size.hpp"

namespace hestia::navigation {

MapError::MapError(const std::filesystem::path& file, const std::string& message)
    : std::runtime_error(file.string() + ": " + message), file_(file) {}

OccupancyMap::OccupancyMap(cv::Mat values, MapMetadata meta) : values_(std::move(values)), meta_(std::move(meta)) {
  if (values_.type() != CV_8SC1) throw std::invalid_argument("OccupancyMap: values must be CV_8SC1");
  if (!(meta_.resolution > 0) || !std::isfinite(meta_.resolution))
    throw std::invalid_argument("OccupancyMap: resolution must be > 0");
}

CellState OccupancyMap::state(CellIndex c) const {
  const std::int8_t v = value(c);
  if (v == 0) return CellState::Free;
  if (v == 100) return CellState::Occupied;
  return CellState::Unknown;
}

cv::Point2d OccupancyMap::world_to_image(double x, double y) const {
  const double dx = x - meta_.origin.x, dy = y - meta_.origin.y;
  const double c = std::cos(meta_.origin.yaw), s = std::sin(meta_.origin.yaw);
  const double u = (c * dx + s * dy) / meta_.resolution;   // cells from the left edge
  const double v = (-s * dx + c * dy) / meta_.resolution;  // cells from the bottom edge
  return {u, rows() - v};
}

CellIndex OccupancyMap::world_to_cell(double x, double y) const {
  const cv::Point2d p = world_to_image(x, y);
  return {static_cast<int>(std::floor(p.y)), static_cast<int>(std::floor(p.x))};
}

Point2 OccupancyMap::cell_center(CellIndex cell) const {
  const double u = (cell.col + 0.5) * meta_.resolution;
  const double v = (rows() - 1 - cell.row + 0.5) * meta_.resolution;
  const double c = std::cos(meta_.origin.yaw), s = std::sin(meta_.origin.yaw);
  return {meta_.origin.x + c * u - s * v, meta_.origin.y + s * u + c * v};
}

void OccupancyMap::world_bounds(double& min_x, double& min_y, double& max_x, double& max_y) const {
  const double w = cols() * meta_.resolution, h = rows() * meta_.resolution;
  const double c = std::cos(meta_.origin.yaw), s = std::sin(meta_.origin.yaw);
  min_x = min_y = INFINITY;
  max_x = max_y = -INFINITY;
  for (const auto& [u, v] : {std::pair{0.0, 0.0}, {w, 0.0}, {0.0, h}, {w, h}}) {
    const double x = meta_.origin.x + c * u - s * v, y = meta_.origin.y + s * u + c * v;
    min_x = std::min(min_x, x);
    max_x = std::max(max_x, x);
    min_y = std::min(min_y, y);
    max_y = std::max(max_y, y);
  }
}

namespace {

std::string where(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  if (m.is_null()) return "";
  return " (line " + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) + ")";
}

template <typename T>
T field(const std::filesystem::path& file, const YAML::Node& root, const char* name, const char* expected) {
  const YAML::Node n = root[name];
  if (!n || n.IsNull())
    throw MapError(file, std::string("missing field '") + name + "': add `" + name + ": " + expected +
                             "` (ROS map_server format)");
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    throw MapError(file, std::string("field '") + name + "'" + where(n) + " must be " + expected + ", not '" +
                             (n.IsScalar() ? n.Scalar() : std::string("a list or map")) + "'");
  }
}

template <typename T>
T optional_field(const std::filesystem::path& file, const YAML::Node& root, const char* name, const char* expected,
                 T fallback) {
  if (!root[name] || root[name].IsNull()) return fallback;
  return field<T>(file, root, name, expected);
}

bool number_ok(double v) { return std::isfinite(v); }

}  // namespace

namespace {

// The map's image, bounded before OpenCV decodes it: OpenCV allocates what
// the header declares, so a PGM or PNG cut short in a copy, or damaged,
// would cost up to 2^30 pixels of memory before it failed (fuzz target map).
// 16-bit images come back as 8-bit, white 255.
cv::Mat read_map_image(const std::filesystem::path& yaml, const std::filesystem::path& file) {
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(file, ec);
  if (ec) throw MapError(yaml, "field 'image': cannot read " + file.string() + " (" + ec.message() + ")");
  if (bytes > kMaxMapImageBytes)
    throw MapError(yaml, "field 'image': " + file.string() + " is " + std::to_string(bytes) + " bytes; Hestia reads map images of " +
                             std::to_string(kMaxMapImageBytes >> 20) + " MiB at most (save it as PNG, or crop it)");
  std::vector<unsigned char> data(static_cast<std::size_t>(bytes));
  std::ifstream in(file, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(data.size())))
    throw MapError(yaml, "field 'image': cannot read " + file.string() + "; check its permissions");
  const auto size = perception::image::declared_size(data.data(), data.size());
  if (!size)
    throw MapError(yaml, "field 'image': cannot read " + file.string() + " as an image (use PGM or PNG)");
  if (size->pixels() > kMaxMapCells)
    throw MapError(yaml, "field 'image': " + file.string() + " is a " + size->format + " of " + std::to_string(size->width) +
                             " x " + std::to_string(size->height) + " pixels; Hestia reads maps of " +
                             std::to_string(kMaxMapCells) + " cells at most (coarsen the resolution, or crop it)");
  if (!size->holdable())
    throw MapError(yaml, "field 'image': " + file.string() + " is cut short or damaged: its " + size->format +
                             " header declares " + std::to_string(size->width) + " x " + std::to_string(size->height) +
                             " pixels, and its " + std::to_string(bytes) + " bytes hold at most " +
                             std::to_string(size->most_pixels) + "; copy or save the map again");
  cv::Mat img;
  try {
    img = cv::imdecode(data, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    img.release();
  }
  if (img.empty())
    throw MapError(yaml, "field 'image': cannot read " + file.string() + " as an image (use PGM or PNG)");
  // A PNM sample is a fraction of its maxval, as map_server reads it.
  // OpenCV 4.6 scales only text (P2, P3) 8-bit samples to 255; binary ones
  // (P5, P6) and every 16-bit one come as stored.
  const bool binary_pnm = size->format == "PNM" && (data[1] == '5' || data[1] == '6');
  if (size->format == "PNM" && size->maxval > 0 && (img.depth() == CV_16U || (binary_pnm && size->maxval != 255)))
    img.convertTo(img, CV_8U, 255.0 / static_cast<double>(size->maxval));
  else if (img.depth() == CV_16U)
    img.convertTo(img, CV_8U, 1.0 / 257.0);
  return img;
}

}  // namespace

OccupancyMap load_map_yaml(const std::filesystem::path& yaml) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml.string());
  } catch (const YAML::BadFile&) {
    throw MapError(yaml, "cannot open the map YAML: check the path (pass --map MAP.yaml)");
  } catch (const YAML::Exception& e) {
    throw MapError(yaml, "line " + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                             ": not valid YAML: " + e.msg + "; fix the syntax (ROS map_server format)");
  }
  if (!root.IsMap())
    throw MapError(yaml, "not a map_server YAML: expected a mapping with image, resolution and origin");

  MapMetadata m;
  m.yaml = yaml;
  const auto image = field<std::string>(yaml, root, "image", "the image file, e.g. map.pgm");
  m.resolution = field<double>(yaml, root, "resolution", "metres per cell, e.g. 0.05");
  if (!(m.resolution > 0) || !number_ok(m.resolution))
    throw MapError(yaml, "field 'resolution'" + where(root["resolution"]) +
                             " must be > 0 (metres per cell, e.g. 0.05), not " + root["resolution"].Scalar());
  const auto origin = field<std::vector<double>>(yaml, root, "origin", "[x, y, yaw] in metres and radians");
  if (origin.size() != 3 || !std::all_of(origin.begin(), origin.end(), number_ok))
    throw MapError(yaml, "field 'origin'" + where(root["origin"]) +
                             " must be [x, y, yaw]: three finite numbers (metres, metres, radians)");
  m.origin = {origin[0], origin[1], origin[2]};
  m.negate = optional_field<int>(yaml, root, "negate", "0 or 1", 0) != 0;
  m.occupied_thresh = optional_field<double>(yaml, root, "occupied_thresh", "a number in [0, 1]", 0.65);
  m.free_thresh = optional_field<double>(yaml, root, "free_thresh", "a number in [0, 1]", 0.196);
  for (const auto& [name, v] : {std::pair{"occupied_thresh", m.occupied_thresh}, {"free_thresh", m.free_thresh}})
    if (!(v >= 0 && v <= 1))
      throw MapError(yaml, std::string("field '") + name + "'" + where(root[name]) + " must be in [0, 1], not " +
                               root[name].Scalar());
  if (m.free_thresh >= m.occupied_thresh)
    throw MapError(yaml, "free_thresh (" + root["free_thresh"].Scalar() + ") must be below occupied_thresh (" +
                             root["occupied_thresh"].Scalar() + "), e.g. 0.196 and 0.65");
  m.mode = optional_field<std::string>(yaml, root, "mode", "trinary or scale", "trinary");
  if (m.mode != "trinary" && m.mode != "scale")
    throw MapError(yaml, "field 'mode'" + where(root["mode"]) + " must be trinary or scale, not '" + m.mode +
                             "' (raw is not supported)");

  if (const YAML::Node n = root["north"]; n && !n.IsNull()) {
    const double north = field<double>(yaml, root, "north", "radians counter-clockwise from +x, e.g. 1.5708");
    if (!number_ok(north) || std::abs(north) > 2 * std::numbers::pi + 1e-9)
      throw MapError(yaml, "field 'north'" + where(n) + " must be an angle in radians within [-2pi, 2pi], not " +
                               n.Scalar() + " (degrees? 90 degrees is 1.5708)");
    m.north = north;
  }
  const std::filesystem::path image_path(image);
  m.image = image_path.is_absolute() ? image_path : yaml.parent_path() / image_path;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(m.image, ec))
    throw MapError(yaml, "field 'image'" + where(root["image"]) + ": no such file " + m.image.string() +
                             " (a relative path is read from the YAML's folder)");
  const cv::Mat img = read_map_image(yaml, m.image);
  if (img.depth() != CV_8U)
    throw MapError(yaml, "field 'image': " + m.image.string() + " must be an 8- or 16-bit image");
  cv::Mat grey;
  if (img.channels() == 1) {
    grey = img;
  } else {
    std::vector<cv::Mat> ch;
    cv::split(img, ch);
    const int colour = std::min(3, img.channels());
    cv::Mat sum = cv::Mat::zeros(img.size(), CV_32F);
    for (int i = 0; i < colour; ++i) cv::accumulate(ch[static_cast<std::size_t>(i)], sum);
    sum.convertTo(grey, CV_8U, 1.0 / colour);
  }

  cv::Mat values(grey.size(), CV_8SC1);
  const bool scale = m.mode == "scale";
  for (int r = 0; r < grey.rows; ++r) {
    const auto* src = grey.ptr<std::uint8_t>(r);
    auto* dst = values.ptr<std::int8_t>(r);
    for (int c = 0; c < grey.cols; ++c) {
      const double v = src[c];
      const double p = m.negate ? v / 255.0 : (255.0 - v) / 255.0;
      if (p > m.occupied_thresh)
        dst[c] = 100;
      else if (p < m.free_thresh)
        dst[c] = 0;
      else if (scale)
        dst[c] = static_cast<std::int8_t>(
            std::clamp(1.0 + std::floor(98.0 * (p - m.free_thresh) / (m.occupied_thresh - m.free_thresh)), 1.0, 99.0));
      else
        dst[c] = -1;
    }
  }
  return OccupancyMap(std::move(values), std::move(m));
}

void save_map_yaml(const OccupancyMap& map, const std::filesystem::path& yaml) {
  const std::filesystem::path pgm = std::filesystem::path(yaml).replace_extension(".pgm");
  cv::Mat img(map.rows(), map.cols(), CV_8UC1);
  for (int r = 0; r < map.rows(); ++r)
    for (int c = 0; c < map.cols(); ++c) {
      const std::int8_t v = map.value({r, c});
      img.at<std::uint8_t>(r, c) = v == -1 ? 205 : v > 50 ? 0 : 254;
    }
  bool ok = false;
  try {
    ok = !img.empty() && cv::imwrite(pgm.string(), img);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw MapError(pgm, "cannot write the map image: check that the folder exists and is writable");
  std::ofstream f(yaml);
  char buf[160];
  std::snprintf(buf, sizeof buf, "origin: [%.6f, %.6f, %.6f]\n", map.origin().x, map.origin().y, map.origin().yaw);
  f << "image: " << pgm.filename().string() << "\nresolution: " << std::to_string(map.resolution()) << "\n"
    << buf << "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  if (map.metadata().north) {
    std::snprintf(buf, sizeof buf, "north: %.6f\n", *map.metadata().north);
    f << buf;
  }
  f.close();
  if (!f) throw MapError(yaml, "cannot write the map YAML: check that the folder exists and is writable");
}

}  // namespace hestia::navigation
