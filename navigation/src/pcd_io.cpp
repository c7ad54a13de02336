// The one translation unit of hestia::navigation that includes PCL (its
// headers cost seconds of compile time each).
#include <pcl/common/io.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <string>

#include "hestia/navigation/octomap.hpp"
#include "hestia/perception/pcd_header.hpp"

namespace hestia::navigation {

std::vector<Point3> to_points(const pcl::PointCloud<pcl::PointXYZ>& cloud) {
  std::vector<Point3> out;
  out.reserve(cloud.size());
  for (const auto& p : cloud.points) out.push_back({p.x, p.y, p.z});
  return out;
}

namespace {

// PCL's reader trusts the header and can crash on a damaged one, also in
// readHeader() (see pcd_header.hpp; the fuzz target pcd found a SIZE of
// 10^50, COUNT 0, SIZE 3 for a float, a compressed size word of 3.9 GB,
// and text files that are no PCD at all). So the shared check runs first,
// and then what this reader needs of the fields: the conversion to x, y, z
// copies 4-byte floats (a field of another size or type overflowed the heap
// in pcl::fromPCLPointCloud2).
void check_header(const std::filesystem::path& pcd) {
  perception::pcd::Header h;
  try {
    h = perception::pcd::check_header(pcd);
  } catch (const perception::pcd::HeaderError& e) {
    throw MapError(pcd, "line " + std::to_string(e.line()) + ": not a readable PCD file: " + e.problem());
  }
  for (const char* name : {"x", "y", "z"}) {
    const perception::pcd::Field* f = h.field(name);
    if (!f)
      throw MapError(pcd, "line " + std::to_string(h.data_line) +
                              ": the PCD file has no x, y, z fields: it is not a point cloud");
    if (f->type != 'F' || f->size != 4 || f->count != 1)
      throw MapError(pcd, "line " + std::to_string(h.data_line) + ": field " + f->name +
                              " must be one 4-byte float (TYPE F, SIZE 4, COUNT 1)");
  }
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
  // No points (a header without WIDTH or POINTS, found by the fuzz target
  // pcd): PCL's conversion would take the address of element 0 of an empty
  // vector. Data shorter than the header says is refused, not read past.
  const std::size_t n = std::size_t{blob.width} * blob.height;
  if (n == 0) return {};
  if (blob.data.size() < n * blob.point_step) throw MapError(pcd, "the PCD data is shorter than its header says");
  pcl::PointCloud<pcl::PointXYZ> cloud;
  pcl::fromPCLPointCloud2(blob, cloud);
  return to_points(cloud);
}

}  // namespace hestia::navigation
