// What `hestia perceive hazards | door` and POST /api/v1/observations/cloud
// share (internal to the `hestia` application; hestia-full only:
// hestia::perception::scene, so PCL): reading the cloud and its pose, the
// detection, and the writes into the knowledge base through its one write
// path (kb::KnowledgeBase: committed to the state store first, then
// believed; the server's event feed announces what the store logged).
//
// Thread safety: as kb::KnowledgeBase for the writes. save_hazards() reads
// the stored hazards, merges and writes: two at once on one knowledge base
// could both take the same new id, so callers run one at a time.
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "command.hpp"
#include "hestia/kb/knowledge_base.hpp"
#include "hestia/perception/cloud.hpp"
#include "hestia/perception/detections_io.hpp"
#include "hestia/perception/doors.hpp"
#include "hestia/perception/obstacles.hpp"
#include "hestia/perception/zones.hpp"

namespace hestia::controller {

// The source of the CLI's perception; the server's is "token:NAME/perception".
inline constexpr const char* kPerceptionSource = "perception";
// Whether a stored hazard came from perception (either source): those are
// the zones a new cloud's zones merge with.
bool perceived(const std::string& source);

// The name part of a perceived hazard's or object's id: an atom-safe
// version of its kind or label ("wine glass" -> wine_glass).
std::string id_stem(const std::string& kind);

// `v` with 4 decimals (0.1 mm), -0 as 0: how zones are printed and stored.
std::string zone_number(double v);

// The sensor pose: `pose_text` "x,y,z,roll,pitch,yaw" (metres, radians;
// InputError bad_pose naming `option` otherwise), or when empty the
// VIEWPOINT of the PCD file `cloud`; `optical` as SensorPose::optical.
perception::SensorPose sensor_pose(const std::string& pose_text, const std::string& option, bool optical,
                                   const std::filesystem::path& cloud);
// The cloud of a PCD file; InputError cloud_error with the reader's message
// (which names the file, and the line of a bad header).
perception::Cloud read_cloud(const std::filesystem::path& file);

// What the OGT (and SOD, with detections) found in one cloud: zones in the
// map frame, not yet merged with the known ones.
struct DetectedZones {
  perception::OgtResult ogt;
  std::vector<perception::Zone> zones;
  std::vector<std::string> notes;  // "NAME: why nothing was found", SOD's skipped detections
};
// `cloud_name` and `detections_name` name the inputs in notes and errors.
// Throws InputError bad_option (OGT options), bad_cloud (SOD).
DetectedZones detect_zones(const perception::Cloud& cloud, const perception::SensorPose& pose,
                           const perception::OgtParams& params, bool baseline, const std::string& cloud_name,
                           const std::vector<perception::Detection>& detections = {},
                           const std::string& detections_name = {}, double sod_scale = 1.2);

struct SavedZone {
  perception::Zone zone;  // with its id
  std::string room, status;  // status: new | updated
};
struct SavedZones {
  // The list `hestia perceive hazards --json` prints: each the hazard
  // object of `hestia hazards --json` plus "cloud_points" and "status".
  json list = json::array();
  std::vector<SavedZone> shown;
  std::vector<std::string> removed;  // merged into another zone
  std::vector<std::string> expired;  // observed hazards past their time, removed first
};
// Expired observed hazards removed, the new zones merged with the stored
// perceived ones, and the result written (each hazard by add_hazard /
// remove_hazard, with `source`), unless `dry_run`. `ttl` < 0: the house's
// hazard_ttl/2. Throws InputError no_room (a zone outside every room).
SavedZones save_zones(kb::KnowledgeBase& kb, const DetectedZones& found, double ttl, bool dry_run,
                      const std::string& source);

// A door's doorway from the facts (its waypoint, door_width/2: a missing
// width is noted on `warn` and the default assumed) and its state now.
// Throws what door_state throws for an unknown door, InputError no_waypoint.
struct DoorToSee {
  perception::Doorway doorway;
  std::string previous;
};
DoorToSee door_to_see(kb::Engine& e, const std::string& door, std::ostream& warn);

struct SeenDoor {
  perception::DoorObservation seen;
  std::int64_t seq = 0;  // the event that set the state (0: dry run)
  // What `hestia perceive door --json` prints: {"door","state","previous",
  // "confidence","closed_rays","open_rays","occluded_rays","reason",
  // "source","saved"[,"seq"]}.
  json to_json(const std::string& door, const std::string& previous, const std::string& source, bool saved) const;
};
// The door's state in the cloud, set with `source` unless `dry_run`.
// Throws InputError bad_door.
SeenDoor see_door(kb::KnowledgeBase& kb, const std::string& door, const DoorToSee& d, const perception::Cloud& cloud,
                  const perception::SensorPose& pose, bool dry_run, const std::string& source);

}  // namespace hestia::controller
