// Hazard zones: what the hazard detectors of hestia::perception produce,
// and how a new zone is merged with the zones already known.
//
// Contract
// - Units: metres and radians, map frame (REP-103: z up, yaw
//   counter-clockwise from x).
// - A box is a 2D oriented rectangle (centre cx, cy; sides sx along yaw,
//   sy across it) extruded from z = cz - sz/2 to cz + sz/2. Boxes are
//   normalised so that sx >= sy and yaw is in [-pi/2, pi/2).
// - A sphere has centre (cx, cy, cz) and radius.
// - Thread safety: plain values and pure functions.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace hestia::perception {

struct Zone {
  enum class Shape { Box, Sphere };
  std::string id;              // empty for a zone not yet named
  std::string kind;            // "obstacle" (OGT), or a detector class: knife, socket, ...
  Shape shape = Shape::Box;
  double cx = 0, cy = 0, cz = 0;
  double sx = 0, sy = 0, sz = 0, yaw = 0;  // Box
  double radius = 0;                       // Sphere
  double confidence = 1.0;                 // [0, 1]
  std::size_t points = 0;                  // points that support it (0 if unknown)
};

// Brings a box to the normal form above (swaps sides, wraps yaw).
void normalise_box(Zone& box);

// The four footprint corners of a box (counter-clockwise), or of the
// square around a sphere, as x0, y0, x1, y1, ...
std::vector<double> footprint(const Zone& zone);

// True if the two zones' footprints intersect and their height ranges
// overlap (touching counts). Spheres are taken as their bounding boxes.
bool overlaps(const Zone& a, const Zone& b);

// The smallest box (minimum-area rectangle of both footprints, the union of
// both height ranges) holding both zones.
Zone united(const Zone& a, const Zone& b);

struct MergeResult {
  // Every zone after merging: a known zone that absorbed fresh ones keeps
  // its id (the smallest id of the known zones it absorbed), its kind, and
  // the highest confidence; fresh zones that overlapped nothing keep an empty id.
  std::vector<Zone> zones;
  std::vector<std::string> changed;  // ids of known zones whose shape changed or were seen again
  std::vector<std::string> removed;  // ids of known zones absorbed into another
};

// Merges fresh box zones with the known ones they overlap (thesis 4.3.2.1:
// "current dangerous areas are fused with previously detected dangerous
// areas if they overlap"), transitively: a fresh zone that bridges two
// known zones unites all three. Known zones are never merged with each
// other unless a fresh zone joins them. Only zones of the same kind and
// shape are merged. Boxes unite (united()); a fresh sphere that overlaps a
// known one of its class is that object seen again: it keeps the known id
// and takes the fresh geometry.
MergeResult merge_zones(const std::vector<Zone>& known, const std::vector<Zone>& fresh);

}  // namespace hestia::perception
