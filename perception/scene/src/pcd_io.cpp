// PCD files in and out (PCL's reader and writer), and pose transforms.
#include <pcl/PCLPointCloud2.h>
#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <vector>
#include <system_error>

#include "hestia/perception/cloud.hpp"
#include "hestia/perception/pcd_header.hpp"

namespace hestia::perception {

namespace {

// PCL prints its own errors on stderr; Hestia reports them itself.
struct QuietPcl {
  pcl::console::VERBOSITY_LEVEL old = pcl::console::getVerbosityLevel();
  QuietPcl() { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); }
  ~QuietPcl() { pcl::console::setVerbosityLevel(old); }
};

void check_readable(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec))
    throw CloudError("point cloud '" + file.string() + "': no such file; give the path of a .pcd file");
  if (!std::filesystem::is_regular_file(file, ec))
    throw CloudError("point cloud '" + file.string() + "': not a regular file; give the path of a .pcd file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw CloudError("point cloud '" + file.string() + "': cannot be opened for reading; check its permissions");
}

struct Header {
  pcl::PCLPointCloud2 cloud;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
};

void read(const std::filesystem::path& file, Header& h, bool header_only) {
  check_readable(file);
  // PCL's reader trusts the header and can crash on a damaged one (see
  // pcd_header.hpp): the shared check runs first.
  try {
    (void)pcd::check_header(file);
  } catch (const pcd::HeaderError& e) {
    throw CloudError(std::string(e.what()) + "; check that it is a PCD v0.7 file");
  }
  QuietPcl quiet;
  pcl::PCDReader reader;
  int version = 0, type = 0;
  unsigned int offset = 0;
  int rc = 0;
  try {
    rc = header_only ? reader.readHeader(file.string(), h.cloud, h.origin, h.orientation, version, type, offset)
                     : reader.read(file.string(), h.cloud, h.origin, h.orientation, version);
  } catch (const std::exception& e) {
    throw CloudError("point cloud '" + file.string() + "': not a readable PCD file (" + e.what() +
                     "); check that it is a PCD v0.7 file");
  }
  if (rc < 0)
    throw CloudError("point cloud '" + file.string() +
                     "': not a readable PCD file (bad header or truncated data); check that it is a PCD v0.7 file");
}

}  // namespace

Cloud load_pcd(const std::filesystem::path& file) {
  Header h;
  read(file, h, false);
  int fx = -1, fy = -1, fz = -1;
  for (std::size_t i = 0; i < h.cloud.fields.size(); ++i) {
    const auto& f = h.cloud.fields[i];
    if (f.name == "x") fx = static_cast<int>(i);
    if (f.name == "y") fy = static_cast<int>(i);
    if (f.name == "z") fz = static_cast<int>(i);
  }
  if (fx < 0 || fy < 0 || fz < 0)
    throw CloudError("point cloud '" + file.string() + "': has no x, y and z fields; Hestia needs 3D points");
  for (int fi : {fx, fy, fz}) {
    const auto& f = h.cloud.fields[static_cast<std::size_t>(fi)];
    if (f.datatype != pcl::PCLPointField::FLOAT32 && f.datatype != pcl::PCLPointField::FLOAT64)
      throw CloudError("point cloud '" + file.string() + "': field " + f.name +
                       " is not a floating-point number; Hestia needs float x, y, z");
  }
  Cloud c;
  const std::size_t n = std::size_t{h.cloud.width} * h.cloud.height;
  if (h.cloud.data.size() < n * h.cloud.point_step)
    throw CloudError("point cloud '" + file.string() + "': holds fewer points than its header says; the file is truncated");
  c.points.resize(n);
  c.width = h.cloud.width;
  c.height = h.cloud.height == 0 ? 1 : h.cloud.height;
  auto get = [&](std::size_t i, int fi) -> float {
    const auto& f = h.cloud.fields[static_cast<std::size_t>(fi)];
    const std::uint8_t* p = h.cloud.data.data() + i * h.cloud.point_step + f.offset;
    if (f.datatype == pcl::PCLPointField::FLOAT32) {
      float v;
      std::memcpy(&v, p, sizeof v);
      return v;
    }
    double v;
    std::memcpy(&v, p, sizeof v);
    return static_cast<float>(v);
  };
  for (std::size_t i = 0; i < n; ++i) c.points[i] = {get(i, fx), get(i, fy), get(i, fz)};
  if (c.height == 1) c.width = static_cast<std::uint32_t>(n);
  return c;
}

std::vector<std::uint32_t> load_pcd_field(const std::filesystem::path& file, const std::string& field) {
  Header h;
  read(file, h, false);
  const pcl::PCLPointField* f = nullptr;
  for (const auto& g : h.cloud.fields)
    if (g.name == field) f = &g;
  if (!f)
    throw CloudError("point cloud '" + file.string() + "': has no field '" + field +
                     "'; give a PCD file with that field (see its FIELDS line)");
  using F = pcl::PCLPointField;
  const int size = f->datatype == F::UINT8 || f->datatype == F::INT8     ? 1
                   : f->datatype == F::UINT16 || f->datatype == F::INT16 ? 2
                   : f->datatype == F::UINT32 || f->datatype == F::INT32 ? 4
                                                                         : 0;
  if (size == 0)
    throw CloudError("point cloud '" + file.string() + "': field '" + field + "' is not an integer");
  const std::size_t n = std::size_t{h.cloud.width} * h.cloud.height;
  if (h.cloud.data.size() < n * h.cloud.point_step)
    throw CloudError("point cloud '" + file.string() + "': holds fewer points than its header says; the file is truncated");
  std::vector<std::uint32_t> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    // Little-endian, as PCD data is; signed fields keep their bit pattern.
    std::uint32_t v = 0;
    std::memcpy(&v, h.cloud.data.data() + i * h.cloud.point_step + f->offset, static_cast<std::size_t>(size));
    out[i] = v;
  }
  return out;
}

SensorPose pcd_viewpoint(const std::filesystem::path& file) {
  Header h;
  read(file, h, true);
  SensorPose p;
  p.x = h.origin[0];
  p.y = h.origin[1];
  p.z = h.origin[2];
  const Eigen::Vector3f rpy = h.orientation.normalized().toRotationMatrix().eulerAngles(2, 1, 0);
  p.yaw = rpy[0];
  p.pitch = rpy[1];
  p.roll = rpy[2];
  return p;
}

void save_pcd(const std::filesystem::path& file, const Cloud& cloud) {
  pcl::PCLPointCloud2 c;
  c.width = cloud.organized() ? cloud.width : static_cast<std::uint32_t>(cloud.points.size());
  c.height = cloud.organized() ? cloud.height : 1;
  const char* names[3] = {"x", "y", "z"};
  for (std::uint32_t i = 0; i < 3; ++i) {
    pcl::PCLPointField f;
    f.name = names[i];
    f.offset = 4 * i;
    f.datatype = pcl::PCLPointField::FLOAT32;
    f.count = 1;
    c.fields.push_back(f);
  }
  c.point_step = 12;
  c.row_step = c.point_step * c.width;
  c.is_dense = false;
  c.data.resize(cloud.points.size() * 12);
  for (std::size_t i = 0; i < cloud.points.size(); ++i) std::memcpy(c.data.data() + 12 * i, &cloud.points[i], 12);
  QuietPcl quiet;
  pcl::PCDWriter writer;
  int rc = -1;
  try {
    rc = writer.writeBinary(file.string(), c);
  } catch (const std::exception& e) {
    throw CloudError("point cloud '" + file.string() + "': cannot be written (" + e.what() + ")");
  }
  if (rc < 0) throw CloudError("point cloud '" + file.string() + "': cannot be written; check the folder exists and is writable");
}

Transform to_transform(const SensorPose& p) {
  const double cr = std::cos(p.roll), sr = std::sin(p.roll), cp = std::cos(p.pitch), sp = std::sin(p.pitch),
               cy = std::cos(p.yaw), sy = std::sin(p.yaw);
  const double r[3][3] = {{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
                          {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
                          {-sp, cp * sr, cp * cr}};
  Transform t;
  // Optical (x right, y down, z forward) to body (x forward, y left, z up).
  const double o[3][3] = {{0, 0, 1}, {-1, 0, 0}, {0, -1, 0}};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double v = 0;
      if (p.optical)
        for (int k = 0; k < 3; ++k) v += r[i][k] * o[k][j];
      else
        v = r[i][j];
      t.m[i][j] = v;
    }
  }
  t.m[0][3] = p.x;
  t.m[1][3] = p.y;
  t.m[2][3] = p.z;
  return t;
}

Cloud transformed(const Cloud& cloud, const SensorPose& pose) {
  const Transform t = to_transform(pose);
  Cloud out;
  out.width = cloud.width;
  out.height = cloud.height;
  out.points.resize(cloud.points.size());
  for (std::size_t i = 0; i < cloud.points.size(); ++i) out.points[i] = t.apply(cloud.points[i]);
  return out;
}

}  // namespace hestia::perception
