// Door state from depth: is a doorway closed, open, or not seen well enough?
//
// The doorway is a vertical rectangle: centred on (x, y) on the floor, its
// plane's normal pointing along yaw (the way a robot at the door's waypoint
// faces), `width` wide and `height` high. Every ray from the sensor to a
// point of the cloud that crosses the doorway rectangle is evidence:
// - the point lies in the doorway's plane (within slab): a surface fills it
//   (closed evidence);
// - the point lies beyond the plane: the ray went through (open evidence);
// - the point lies before the plane: something in front hides the doorway
//   (occluded, no evidence).
// The decision: unknown when fewer than min_evidence rays are evidence;
// else closed when the closed share is at least decide_share, open when the
// open share is, and unknown in between (a door ajar, or clutter). The
// confidence is the larger share (0 when there is too little evidence).
//
// Contract: units metres and radians, map frame; the cloud is in the sensor
// frame given by the pose. Never throws for bad data (empty, NaN: unknown);
// std::invalid_argument for invalid parameters or doorway (naming it).
#pragma once

#include <cstddef>
#include <string>

#include "hestia/perception/cloud.hpp"

namespace hestia::perception {

struct Doorway {
  double x = 0, y = 0, yaw = 0;  // the waypoint of the door: map frame
  double width = 0.9;            // clear opening, metres
  double height = 2.0;           // metres
};

struct DoorParams {
  double slab = 0.08;         // m: half thickness of the doorway plane (a leaf, its frame, noise)
  double margin = 0.05;       // m: kept from the jambs, floor and lintel
  std::size_t min_evidence = 200;  // rays at full resolution
  double decide_share = 0.7;  // share of the evidence needed for closed or open
  int stride = 0;             // as OgtParams::stride
};

struct DoorObservation {
  std::string state;  // open | closed | unknown
  double confidence = 0;
  std::size_t closed_rays = 0, open_rays = 0, occluded_rays = 0;  // at full resolution
  std::string reason;  // for people
};

DoorObservation observe_door(const Cloud& cloud, const SensorPose& pose, const Doorway& door,
                             const DoorParams& params = {});

}  // namespace hestia::perception
