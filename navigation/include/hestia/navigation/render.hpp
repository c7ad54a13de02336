// Pictures of the house: the occupancy map with the route graph, doors,
// hazards and planned paths drawn over it, written as PNG.
//
// Contract
// - Input is plain data (the controller reads the knowledge base); world
//   coordinates in metres in the map frame, drawn through the map's
//   world<->cell transform, so north is up when the map's yaw is 0.
// - Colours: free floor white, obstacles black, unknown grey; hazards shaded
//   orange; route-graph edges thin blue; doors green (open), red (closed),
//   amber (unknown), each with its name in small dark red; other nodes small
//   blue dots; room names in black at their waypoints; planned paths thick
//   magenta with their poses as dots; segmented rooms (room_labels) tinted
//   with one pastel colour per label.
// - render() never throws for odd data (points outside the map are clipped);
//   write_png() throws MapError naming the file when it cannot be written.
// - Thread safety: pure functions.
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "hestia/navigation/map.hpp"
#include "hestia/navigation/planner.hpp"

namespace hestia::navigation {

struct SceneNode {
  enum class Kind { Room, Door, Other };
  std::string name;
  Kind kind = Kind::Other;
  double x = 0, y = 0;
  std::string door_state;  // doors: open | closed | unknown
};

struct SceneEdge {
  std::string a, b;  // node names; edges whose ends have no node are skipped
};

struct Scene {
  std::vector<SceneNode> nodes;
  std::vector<SceneEdge> edges;
  std::vector<Hazard> hazards;
  std::vector<Segment> segments;
  // Optional: CV_32SC1 of the map's size; cells with label k > 0 are tinted
  // with colour k (hestia map rooms). Ignored when empty or of another size.
  cv::Mat room_labels;
};

struct RenderOptions {
  int scale = 2;      // output pixels per map cell, >= 1
  bool crop = true;   // crop to the known part of the map (plus a margin)
  double margin_m = 0.5;
};

// A BGR image of the scene over the map.
cv::Mat render(const OccupancyMap& map, const Scene& scene, const RenderOptions& options = {});

// A blank (all free) map covering the scene's nodes and hazards with a
// margin (1.5 m more on the east, for the names), for drawing a house that
// has no map.
OccupancyMap blank_map_for(const Scene& scene, double resolution = 0.05, double margin_m = 1.0);

void write_png(const std::filesystem::path& file, const cv::Mat& image);

}  // namespace hestia::navigation
