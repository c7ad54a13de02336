// Point clouds as the scene part of hestia::perception sees them: a plain
// array of float points (no PCL types in this header, so that users do not
// compile PCL's templates), read from and written to PCD files.
//
// Contract
// - Units: metres. A point with a non-finite coordinate is "no return"
//   (a hole of an organized cloud) and is skipped by every algorithm.
// - Frames: a cloud is in the frame it was recorded in (the sensor frame,
//   e.g. a camera's optical frame: x right, y down, z forward). A SensorPose
//   maps that frame to the map frame (ROS REP-103: x east, y north, z up).
// - Organized clouds keep their width x height grid (row-major), which the
//   fast paths use; unorganized clouds have height 1.
// - Thread safety: the functions are reentrant; a Cloud is a value.
// - Errors: CloudError (derived from std::runtime_error), whose what()
//   names the file and says what to do. Nothing else is thrown except
//   std::bad_alloc.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace hestia::perception {

struct Point3 {
  float x = 0, y = 0, z = 0;
};

inline bool finite(const Point3& p) {
  // Written out so that -ffast-math could not drop it silently.
  return p.x - p.x == 0.0f && p.y - p.y == 0.0f && p.z - p.z == 0.0f;
}

struct Cloud {
  std::vector<Point3> points;
  std::uint32_t width = 0;   // points per row (organized) or size (unorganized)
  std::uint32_t height = 1;  // rows; 1 for an unorganized cloud
  bool organized() const { return height > 1 && std::size_t{width} * height == points.size(); }
  const Point3& at(std::uint32_t col, std::uint32_t row) const { return points[std::size_t{row} * width + col]; }
};

// A rigid transform from a sensor frame to the map frame: translation in
// metres, rotation as fixed-axis roll, pitch, yaw in radians
// (R = Rz(yaw) * Ry(pitch) * Rx(roll), as ROS and URDF use them).
struct SensorPose {
  double x = 0, y = 0, z = 0, roll = 0, pitch = 0, yaw = 0;
  // The cloud is in a camera optical frame (x right, y down, z forward)
  // while the pose is of the camera body (x forward, y left, z up), as
  // ROS's camera_link vs camera_optical_frame: the optical-to-body rotation
  // is applied before the pose.
  bool optical = false;
};

// 3x4 row-major [R | t] of a pose.
struct Transform {
  double m[3][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}};
  Point3 apply(const Point3& p) const {
    return {static_cast<float>(m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z + m[0][3]),
            static_cast<float>(m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z + m[1][3]),
            static_cast<float>(m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z + m[2][3])};
  }
  Point3 origin() const {
    return {static_cast<float>(m[0][3]), static_cast<float>(m[1][3]), static_cast<float>(m[2][3])};
  }
};

Transform to_transform(const SensorPose& pose);
// The cloud in the map frame; organization and holes are kept.
Cloud transformed(const Cloud& cloud, const SensorPose& pose);

class CloudError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads a PCD file (ASCII, binary or binary_compressed; any fields, of which
// x, y and z are used). Throws CloudError for a missing or unreadable file,
// a malformed header, or a cloud without x, y, z fields.
Cloud load_pcd(const std::filesystem::path& file);
// One unsigned integer field of a PCD file per point (e.g. the "label" of a
// labelled data set such as mOSD), in the order of load_pcd's points. Throws
// CloudError as load_pcd, and when the field is absent or not an integer.
std::vector<std::uint32_t> load_pcd_field(const std::filesystem::path& file, const std::string& field);
// The VIEWPOINT of a PCD file as a pose (identity when absent). Throws as load_pcd.
SensorPose pcd_viewpoint(const std::filesystem::path& file);
// Writes a binary PCD file (x y z). Throws CloudError if it cannot.
void save_pcd(const std::filesystem::path& file, const Cloud& cloud);

}  // namespace hestia::perception
