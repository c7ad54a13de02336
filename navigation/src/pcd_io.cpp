// The one translation unit of hestia::navigation that includes PCL (its
// headers cost seconds of compile time each).
#include <pcl/common/io.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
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
    } else if (key == "COUNT") {
      // PCL 1.13 drops a field whose COUNT is 0 but not its SIZE and TYPE,
      // and then reads the others misaligned (found by the fuzz target pcd:
      // a 100 TB allocation inside PCDReader::read under ASan).
      for (std::string c; words >> c;)
        if (c.empty() || c.size() > 9 || c.find_first_not_of("0123456789") != std::string::npos || std::stoul(c) == 0)
          throw MapError(pcd, "line " + std::to_string(lineno) + ": COUNT '" + c + "' is not a whole number of 1 or more");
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

// PCL's reader also trusts the sizes the header promises: a
// binary_compressed file whose size word asks for 3.9 GB had it allocate
// and clear that much (found by the fuzz target pcd; regression input
// tests/fuzz/regressions/pcd/compressed_size_4gb.pcd). So the promised data
// is checked against the file before PCL reads it, using PCL's own parse of
// the header.
void check_body_size(const std::filesystem::path& pcd) {
  pcl::PCLPointCloud2 head;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_idx = 0;
  pcl::PCDReader reader;
  int rc = -1;
  try {
    rc = reader.readHeader(pcd.string(), head, origin, orientation, version, data_type, data_idx);
  } catch (const std::exception& e) {
    throw MapError(pcd, std::string("cannot read the PCD header: ") + e.what());
  }
  if (rc < 0) throw MapError(pcd, "not a readable PCD header (ascii, binary or binary_compressed with fields x y z)");
  // The conversion to x, y, z copies 4-byte floats: a field declared with
  // another size (SIZE 3, found by the fuzz target pcd: a heap overflow in
  // pcl::fromPCLPointCloud2) or type must be refused first.
  std::size_t step = 0;
  for (const auto& field : head.fields) {
    const bool xyz = field.name == "x" || field.name == "y" || field.name == "z";
    if (xyz && (field.datatype != pcl::PCLPointField::FLOAT32 || field.count != 1))
      throw MapError(pcd, "field " + field.name + " must be one 4-byte float (TYPE F, SIZE 4, COUNT 1)");
    const std::size_t size = pcl::getFieldSize(field.datatype);
    if (size == 0) throw MapError(pcd, "field " + field.name + " has a SIZE and TYPE that PCD does not define");
    step += size * field.count;
  }
  if (step != head.point_step) throw MapError(pcd, "the fields' sizes do not add up to a point");
  const unsigned long long points = static_cast<unsigned long long>(head.width) * head.height;
  if (points > 100'000'000ULL) throw MapError(pcd, "more than 100 million points: not a camera frame or a scan");
  const unsigned long long bytes = points * head.point_step;
  std::error_code ec;
  const unsigned long long size = std::filesystem::file_size(pcd, ec);
  if (ec || size < data_idx) throw MapError(pcd, "the PCD file is shorter than its header");
  const unsigned long long rest = size - data_idx;
  if (data_type == 1 && rest < bytes)
    throw MapError(pcd, "the binary data is shorter than WIDTH x HEIGHT points of the header's fields");
  if (data_type == 2) {
    std::uint32_t sizes[2] = {0, 0};  // compressed, uncompressed
    std::ifstream in(pcd, std::ios::binary);
    in.seekg(data_idx);
    if (rest < 8 || !in.read(reinterpret_cast<char*>(sizes), sizeof sizes))
      throw MapError(pcd, "the compressed data is missing");
    if (sizes[0] > rest - 8) throw MapError(pcd, "the compressed data is shorter than its size word says");
    if (sizes[1] != bytes) throw MapError(pcd, "the compressed data does not hold WIDTH x HEIGHT points");
  }
}

}  // namespace

std::vector<Point3> read_pcd(const std::filesystem::path& pcd) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(pcd, ec))
    throw MapError(pcd, "no such point cloud file: check the path (a PCD file)");
  check_header(pcd);
  check_body_size(pcd);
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
