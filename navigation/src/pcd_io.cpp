// The one translation unit of hestia::navigation that includes PCL (its
// headers cost seconds of compile time each).
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <fstream>
#include <sstream>
#include <string>

#include "hestia/navigation/octomap.hpp"

namespace hestia::navigation {

std::vector<Point3> to_points(const pcl::PointCloud<pcl::PointXYZ>& cloud) {
  std::vector<Point3> out;
  out.reserve(cloud.size());
  for (const auto& p : cloud.points) out.push_back({p.x, p.y, p.z});
  return out;
}

namespace {

// PCL 1.13's reader crashes on some files that are not PCD at all (a text
// file without FIELDS), so the header is checked here first: the lines up
// to DATA must name the fields x, y and z, and the data format.
void check_header(const std::filesystem::path& pcd) {
  std::ifstream in(pcd, std::ios::binary);
  std::string line;
  bool x = false, y = false, z = false, data = false;
  int lineno = 0;
  while (lineno < 64 && std::getline(in, line)) {
    ++lineno;
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key.empty() || key[0] == '#') continue;
    if (key == "FIELDS") {
      for (std::string f; words >> f;) x = x || f == "x", y = y || f == "y", z = z || f == "z";
    } else if (key == "DATA") {
      std::string kind;
      words >> kind;
      if (kind != "ascii" && kind != "binary" && kind != "binary_compressed")
        throw MapError(pcd, "line " + std::to_string(lineno) + ": DATA must be ascii, binary or binary_compressed");
      data = true;
      break;
    } else if (key != "VERSION" && key != "SIZE" && key != "TYPE" && key != "COUNT" && key != "WIDTH" &&
               key != "HEIGHT" && key != "VIEWPOINT" && key != "POINTS") {
      throw MapError(pcd, "line " + std::to_string(lineno) + ": not a PCD header line ('" + key +
                              "'); a PCD file starts with VERSION, FIELDS, SIZE, TYPE, ... DATA");
    }
  }
  if (!data) throw MapError(pcd, "not a PCD file: no DATA line in its header");
  if (!x || !y || !z) throw MapError(pcd, "the PCD file has no x, y, z fields: it is not a point cloud");
}

}  // namespace

std::vector<Point3> read_pcd(const std::filesystem::path& pcd) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(pcd, ec))
    throw MapError(pcd, "no such point cloud file: check the path (a PCD file)");
  check_header(pcd);
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  int rc = -1;
  try {
    // PCL prints its own complaint to stderr before returning an error.
    rc = reader.read(pcd.string(), blob);
  } catch (const std::exception& e) {
    throw MapError(pcd, std::string("cannot read the PCD file: ") + e.what());
  }
  if (rc < 0) throw MapError(pcd, "not a readable PCD file (ascii, binary or binary_compressed with fields x y z)");
  bool has_x = false, has_y = false, has_z = false;
  for (const auto& f : blob.fields) {
    has_x = has_x || f.name == "x";
    has_y = has_y || f.name == "y";
    has_z = has_z || f.name == "z";
  }
  if (!has_x || !has_y || !has_z) throw MapError(pcd, "the PCD file has no x, y, z fields: it is not a point cloud");
  pcl::PointCloud<pcl::PointXYZ> cloud;
  pcl::fromPCLPointCloud2(blob, cloud);
  return to_points(cloud);
}

}  // namespace hestia::navigation
