// Pictures of the house: the occupancy map with the route graph, doors,
// hazards and planned paths drawn over it, and a key below it, written as
// PNG.
//
// Contract
// - Input is plain data (the controller reads the knowledge base); world
//   coordinates in metres in the map frame, drawn through the map's
//   world<->cell transform: the map's image rows and columns, as
//   map_server shows them.
// - Colours: free floor white, obstacles black, unknown grey; hazards shaded
//   orange; route-graph edges thin blue; doors green (open), red (closed),
//   amber (unknown), each with its name in small dark red; other nodes small
//   blue dots; room names in black at their waypoints; planned paths thick
//   magenta with their poses as dots; segmented rooms (room_labels) tinted
//   with one pastel colour per label. A picture with a path marks its start
//   (teal disc, "S": the first pose of the first segment) and its goal
//   (black disc, "G": the last pose of the last segment).
// - The key (RenderOptions::key) is a panel below the map: one entry per
//   colour or mark that this picture really uses (a map without unknown
//   cells has no "unknown" entry), a scale bar of a round length in metres
//   (0.1, 0.2, 0.5, 1, 2, 5, 10, ... m, labelled, exactly length /
//   resolution * scale pixels long) and, when north is known, an arrow
//   pointing north. North is Scene::north, else the map YAML's `north`
//   (MapMetadata::north); without either there is no arrow: a map's frame
//   says nothing about the compass (docs/navigation.md).
// - Text is UTF-8, drawn with FreeType (OpenCV's freetype module) in
//   RenderOptions::font_file, DejaVu Sans by default (Debian's
//   fonts-dejavu-core), so `salón` or `María` come out as written. When the
//   font cannot be loaded, text falls back to OpenCV's Hershey font, which
//   has ASCII only (each other character drawn as '?'), and the picture
//   carries a warning saying so and what to install.
// - draw()/render() never throw for odd data (points outside the map are
//   clipped); write_png() throws MapError naming the file when it cannot be
//   written.
// - Thread safety: pure functions (each call loads its own font face).
#pragma once

#include <filesystem>
#include <iosfwd>
#include <opencv2/core.hpp>
#include <optional>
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
  // Direction of north in the map frame (radians, counter-clockwise from
  // +x), overriding the map's own (MapMetadata::north).
  std::optional<double> north;
};

// The Debian path of DejaVu Sans (package fonts-dejavu-core).
inline constexpr const char* kDefaultFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

struct RenderOptions {
  int scale = 2;      // output pixels per map cell, >= 1
  bool crop = true;   // crop to the known part of the map (plus a margin)
  double margin_m = 0.5;
  bool key = true;    // the key panel below the map (legend, scale bar, north)
  std::filesystem::path font_file = kDefaultFont;  // a TrueType font for names
};

// One entry of the key: what a colour or mark means, and where its sample
// is drawn (image pixels).
struct LegendEntry {
  enum class Mark { Area, Line, Dot, Square, Start, Goal };
  std::string label;
  Mark mark = Mark::Area;
  cv::Scalar colour;  // BGR
  cv::Rect sample;
};

struct Picture {
  cv::Mat image;          // BGR, CV_8UC3
  cv::Rect map_area;      // the map drawing (top-left of the image)
  cv::Rect key_area;      // the key panel below it (empty without a key)
  std::vector<LegendEntry> legend;
  double scale_bar_m = 0;  // the scale bar's length in metres (0: no key)
  cv::Rect scale_bar;      // the bar itself, scale_bar_m / resolution * scale px wide
  std::optional<cv::Point> north_from, north_to;  // the north arrow's tail and tip
  bool freetype = false;   // names drawn with FreeType (else Hershey, ASCII only)
  std::vector<std::string> warnings;  // e.g. the font could not be loaded
};

// The scene over the map, with its key and where each part was drawn.
Picture draw(const OccupancyMap& map, const Scene& scene, const RenderOptions& options = {});

// draw()'s image alone; its warnings are written to `warnings` (a command's
// error stream), one line each, as "hestia: warning: ...".
cv::Mat render(const OccupancyMap& map, const Scene& scene, const RenderOptions& options, std::ostream& warnings);
// The same with the warnings on std::cerr (tools and tests).
cv::Mat render(const OccupancyMap& map, const Scene& scene, const RenderOptions& options = {});

// A blank (all free) map covering the scene's nodes and hazards with a
// margin (1.5 m more on the east, for the names), for drawing a house that
// has no map.
OccupancyMap blank_map_for(const Scene& scene, double resolution = 0.05, double margin_m = 1.0);

void write_png(const std::filesystem::path& file, const cv::Mat& image);

}  // namespace hestia::navigation
