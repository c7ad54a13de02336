// Real clouds for the OGT tests and benchmark: the labelled mOSD table
// scenes (../shared/data/mosd_learn) and the PCL sample clouds
// (../shared/data/pcl), each with the pose and parameters it is run with,
// and the comparisons the tests assert and the benchmark reports: the fast
// path's zones against the baseline's, and zones against the labels.
//
// Poses: a table scene has no TF, so its pose is the one a robot's TF would
// give if the table were the floor: from the plane fitted to the table's
// points (mOSD: labels 1-9; PCL table scenes: the dominant plane), with
// hestia::perception::pose_from_plane. The PCL room scans are z-up already,
// their floor 0.12 m under the origin: identity pose, floor_max_offset 0.3
// (docs/perception.md).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "hestia/perception/obstacles.hpp"

namespace hestia::testing {

struct RealScene {
  std::string name;  // file name without .pcd
  perception::Cloud cloud;
  perception::SensorPose pose;
  perception::OgtParams params;
  std::vector<std::uint32_t> labels;  // mOSD: per point (0 NaN, 1-9 table, 10 k + part: object k); else empty
};

// The mOSD scenes learn*.pcd of `dir` (sorted by number), and the PCL
// sample clouds of `dir`; empty if the folder is absent. Throws CloudError
// for a damaged file and std::runtime_error if a table plane is not found.
std::vector<std::string> mosd_files(const std::filesystem::path& dir);
RealScene load_mosd(const std::filesystem::path& file);
std::vector<std::string> pcl_files(const std::filesystem::path& dir);
RealScene load_pcl(const std::filesystem::path& file);

// Footprint area of zones, m^2.
double footprint_area(const std::vector<perception::Zone>& zones);

// The fast path's zones against the baseline's (issue #17): each baseline
// zone is matched to the nearest unmatched fast zone; the match holds when
// the centres are within 2 cm + 10 % of the baseline zone's longer side and
// the footprint area is within 10 % (or both sides within 2 cm).
struct ZoneComparison {
  std::size_t fast = 0, baseline = 0, matched = 0;
  // Unmatched fast zones whose footprint holds the centres of two or more
  // baseline zones: objects the baseline keeps apart, merged.
  std::size_t merges = 0;
  double fast_area = 0, baseline_area = 0;
  std::vector<std::string> problems;  // one line per unmatched zone or merge
  bool same() const { return fast == baseline && matched == baseline && merges == 0; }
};
ZoneComparison compare_zones(const std::vector<perception::Zone>& fast, const std::vector<perception::Zone>& baseline);

// Zones against the labels of an mOSD scene (objects: label / 10 >= 2).
// An object is covered when a zone's footprint holds at least half of its
// points that stand above the floor threshold; a zone is "without an object"
// when object points above the threshold are less than half of its points.
struct LabelComparison {
  std::size_t objects = 0, covered = 0, zones_without_object = 0;
  std::vector<std::string> problems;
};
LabelComparison compare_labels(const RealScene& scene, const std::vector<perception::Zone>& zones);

}  // namespace hestia::testing
