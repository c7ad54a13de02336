// The house for pictures and metric plans (internal to the `hestia`
// application; hestia-full only: it needs hestia::navigation, so OpenCV and
// OMPL). The knowledge base is read here and handed to hestia::navigation
// as plain structs. plan, map, demo and run --png share it.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "command.hpp"
#include "hestia/controller/scheduler.hpp"
#include "hestia/navigation/map.hpp"
#include "hestia/navigation/planner.hpp"
#include "hestia/navigation/render.hpp"

namespace hestia::controller {

// The occupancy map of a map_server YAML; a bad file throws InputError
// (map_error, with the file).
navigation::OccupancyMap load_map(const std::string& path);
// --map, else the house's map/1 fact (a path already resolved against the
// facts file that names it), else empty.
std::string map_path(kb::Engine& e, const std::string& option);
std::optional<navigation::Waypoint> waypoint_of(kb::Engine& e, const std::string& node);
// Every node with a waypoint, its type and (doors) state; every connection;
// the hazards (shapes that are not circle, polygon, box or sphere are
// ignored with a warning).
navigation::Scene scene_of(Command& c, kb::Engine& e);
// The same, its warnings to `warn` (the server's log: no Command there).
navigation::Scene scene_of(std::ostream& warn, kb::Engine& e);
// Renders and writes the picture; its size in pixels into width, height.
void write_picture(Command& c, const navigation::OccupancyMap& map, const navigation::Scene& scene,
                   const std::string& png, int& width, int& height);

// A path the robot drove, for pictures: poses (x, y, yaw) in metres and
// radians, map frame.
struct DrivenPath {
  std::string from, to;
  std::vector<std::array<double, 3>> poses;
};

// Draws the house (the facts' map/1, else a blank canvas) with doors by
// state, hazards and `paths` into `png`, as `hestia map` does. Returns the
// picture's width and height in pixels; throws InputError (map_error, png_error).
std::pair<int, int> draw_house(Command& c, const std::vector<DrivenPath>& paths, const std::string& png);
// draw_house() with the legs a played script drove (`run --png`, `demo`).
std::pair<int, int> draw_run(Command& c, const RunSummary& run, const std::string& png);

}  // namespace hestia::controller
