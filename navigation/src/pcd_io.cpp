// The one translation unit of hestia::navigation that includes PCL (its
// headers cost seconds of compile time each).
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "hestia/navigation/octomap.hpp"

namespace hestia::navigation {

std::vector<Point3> to_points(const pcl::PointCloud<pcl::PointXYZ>& cloud) {
  std::vector<Point3> out;
  out.reserve(cloud.size());
  for (const auto& p : cloud.points) out.push_back({p.x, p.y, p.z});
  return out;
}

std::vector<Point3> read_pcd(const std::filesystem::path& pcd) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(pcd, ec))
    throw MapError(pcd, "no such point cloud file: check the path (a PCD file)");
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
