// Occupancy maps in the ROS map_server format (a YAML file naming a PGM or
// PNG image).
//
// Contract
// - Units and frames: metres and radians, in the map frame of ROS REP-103
//   (x east, y north, yaw counter-clockwise from x). `origin` is the pose of
//   the lower-left corner of the image's bottom-left cell in the map frame,
//   as in map_server: row 0 of the image is the TOP of the map (largest y
//   when yaw is 0), column 0 its left (smallest x).
// - Cells are indexed {row, col} as in the image (row 0 at the top). The
//   centre of cell {row, col} is at
//     origin + R(yaw) * ((col + 0.5) * res, (rows - 1 - row + 0.5) * res).
// - Cell values follow nav_msgs/OccupancyGrid: 0 free, 100 occupied, -1
//   unknown; mode `scale` also gives 1..99 between the thresholds.
// - `north` (optional, Hestia's): see MapMetadata::north.
// - Image values: p = (255 - v) / 255 (negate: 0), or v / 255 (negate: 1),
//   with v the mean of the colour channels (alpha ignored; 16-bit images are
//   scaled to 8 bits). p > occupied_thresh: occupied; p < free_thresh: free;
//   otherwise unknown (trinary) or 99 * (p - free) / (occ - free) (scale).
// - Errors: every problem with the YAML or the image is a MapError whose
//   what() names the file, the field (and line:col when known) and what to
//   do. Nothing else is thrown, except std::bad_alloc.
// - Thread safety: an OccupancyMap is an immutable value; const members may
//   be called from any thread.
#pragma once

#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <stdexcept>
#include <string>

namespace hestia::navigation {

class MapError : public std::runtime_error {
 public:
  MapError(const std::filesystem::path& file, const std::string& message);
  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
};

struct Point2 {
  double x = 0, y = 0;
};

struct Pose2 {
  double x = 0, y = 0, yaw = 0;
};

struct CellIndex {
  int row = 0, col = 0;
  bool operator==(const CellIndex&) const = default;
};

enum class CellState { Free, Occupied, Unknown };

// How the image was read (the YAML's fields, with defaults applied).
struct MapMetadata {
  std::filesystem::path yaml;   // the YAML file (empty for a map made in code)
  std::filesystem::path image;  // the image, resolved against the YAML's folder
  double resolution = 0.05;     // metres per cell, > 0
  Pose2 origin;                 // pose of the lower-left corner
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  std::string mode = "trinary";  // trinary | scale
  // Hestia's addition, optional (map_server ignores keys it does not know):
  // `north: YAW`, the direction of geographic north in the map frame
  // (radians, counter-clockwise from +x, within [-2pi, 2pi]; 1.5708 when
  // +y is north, REP-103's ENU convention). Pictures draw a north arrow
  // only when it is given.
  std::optional<double> north;
};

class OccupancyMap {
 public:
  OccupancyMap() = default;
  // `values`: CV_8SC1 of OccupancyGrid values (row 0 at the top). Throws
  // std::invalid_argument for another type or resolution <= 0.
  OccupancyMap(cv::Mat values, MapMetadata meta);

  int rows() const { return values_.rows; }
  int cols() const { return values_.cols; }
  double resolution() const { return meta_.resolution; }
  const Pose2& origin() const { return meta_.origin; }
  const MapMetadata& metadata() const { return meta_; }
  // CV_8SC1, OccupancyGrid values.
  const cv::Mat& values() const { return values_; }

  bool contains(CellIndex c) const { return c.row >= 0 && c.col >= 0 && c.row < rows() && c.col < cols(); }
  // Precondition: contains(c).
  std::int8_t value(CellIndex c) const { return values_.at<std::int8_t>(c.row, c.col); }
  // 0 -> Free, 100 -> Occupied, anything else (unknown, scale values) -> Unknown.
  CellState state(CellIndex c) const;

  // The cell holding the world point (may be outside the map: see contains()).
  CellIndex world_to_cell(double x, double y) const;
  // The world point in continuous image coordinates: (col, row) in cells,
  // (0, 0) the top-left corner of the image, as cv::Point2d for drawing.
  cv::Point2d world_to_image(double x, double y) const;
  // The centre of a cell in the world.
  Point2 cell_center(CellIndex c) const;
  // Axis-aligned bounds of the map in the world: min x, min y, max x, max y.
  void world_bounds(double& min_x, double& min_y, double& max_x, double& max_y) const;

 private:
  cv::Mat values_;
  MapMetadata meta_;
};

// The largest map image Hestia reads: 2^28 cells (819 m a side at 5 cm)
// and 512 MiB of file.
inline constexpr std::uint64_t kMaxMapCells = std::uint64_t{1} << 28;
inline constexpr std::uintmax_t kMaxMapImageBytes = std::uintmax_t{512} << 20;

// Reads a map_server YAML (image, resolution, origin required; negate,
// occupied_thresh, free_thresh, mode optional with the defaults above) and
// its image (PGM, PNG, JPEG or BMP). Throws MapError, naming the YAML, when
// the YAML is wrong or the image is missing, not decodable, larger than
// the bounds above, or declares more pixels than its bytes can hold (a
// file cut short; checked before decoding).
OccupancyMap load_map_yaml(const std::filesystem::path& yaml);

// Writes the map as map_server does (map_saver): `yaml` plus a PGM beside
// it named after it (house.yaml -> house.pgm), trinary: 0 occupied, 254
// free, 205 unknown (scale values > 50 as occupied, others free),
// negate 0, occupied_thresh 0.65, free_thresh 0.196, the map's origin.
// load_map_yaml() of the result gives the same cells. Throws MapError.
void save_map_yaml(const OccupancyMap& map, const std::filesystem::path& yaml);

}  // namespace hestia::navigation
