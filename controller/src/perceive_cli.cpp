#include <CLI/CLI.hpp>
#include "perceive_cli.hpp"

namespace hestia::controller {

namespace {

void add_pose_options(CLI::App* c, PerceiveArgs& a) {
  c->add_option("--pose", a.pose,
                "sensor pose in the map frame: x,y,z,roll,pitch,yaw (metres, radians; default: the PCD's VIEWPOINT)");
  c->add_flag("--optical", a.optical,
              "the cloud is in a camera optical frame (x right, y down, z forward) and --pose is the camera body's");
  c->add_flag("--dry-run", a.dry_run, "only print: change nothing in the state file");
}

}  // namespace

CLI::App* add_perceive_subcommand(CLI::App& app, PerceiveArgs& a) {
  auto* cmd = app.add_subcommand("perceive", "Hazards, door states and objects from point clouds, into the state file");
  cmd->require_subcommand(1);

  auto* hz = cmd->add_subcommand("hazards", "Obstacles on the floor (OGT) and detected objects (SOD) as hazard zones");
  hz->add_option("CLOUD", a.cloud, "a PCD point cloud (organized or not)")->required();
  add_pose_options(hz, a);
  hz->add_option("--detections", a.detections,
                 "SOD: a JSON file of 2D detections in the registered image: "
                 "[{\"label\":\"knife\",\"score\":0.9,\"box\":[x0,y0,x1,y1]}, ...]");
  hz->add_flag("--baseline", a.baseline, "use the plain PCL pipeline (RANSAC, KdTree clustering) instead of the fast one");
  hz->add_option("--ttl", a.ttl, "seconds an observed hazard lives unless seen again (default: hazard_ttl/2)")
      ->check(CLI::NonNegativeNumber);
  auto& t = a.tuning;
  hz->add_option("--floor-threshold", t.floor_threshold, "m: points this close above the floor are floor")
      ->check(CLI::PositiveNumber)->capture_default_str();
  hz->add_option("--floor-max-offset", t.floor_max_offset, "m: the floor must be this close to z = 0")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  hz->add_option("--floor-max-tilt", t.floor_max_tilt_deg, "degrees: the floor's allowed tilt")
      ->check(CLI::Range(0.0, 89.0))->capture_default_str();
  hz->add_option("--cluster-tolerance", t.cluster_tolerance, "m: points closer than this join a cluster")
      ->check(CLI::PositiveNumber)->capture_default_str();
  hz->add_option("--min-cluster-points", t.min_cluster_points, "smaller clusters are noise")
      ->check(CLI::PositiveNumber)->capture_default_str();
  hz->add_option("--max-height", t.max_height, "m above the floor: higher points are ignored")
      ->check(CLI::PositiveNumber)->capture_default_str();
  hz->add_option("--max-range", t.max_range, "m from the sensor: farther points are ignored")
      ->check(CLI::PositiveNumber)->capture_default_str();
  hz->add_option("--stride", t.stride, "use every Nth row and column (0: automatic)")
      ->check(CLI::Range(0, 16))->capture_default_str();
  hz->add_option("--sod-scale", t.sod_scale, "SOD sphere radius = largest extent / 2 x this")
      ->check(CLI::PositiveNumber)->capture_default_str();
  add_kb_options(hz, a.kb);
  hz->footer("Zones are merged with the observed hazards they overlap and written to the state file\n"
             "(expired ones are removed first). --json: a list of zones, e.g.\n"
             "  {\"id\",\"kind\",\"room\",\"source\",\"shape\":\"box\",\"center\":[x,y,z],\"size\":[sx,sy,sz],\"yaw\"}\n"
             "Exit code 2 when no floor was found and nothing was detected.\n"
             "Example: hestia perceive hazards scan.pcd --pose 1,0,1.2,0,0.7,0 --optical --json");
  hz->callback([&a] { a.which = "hazards"; });

  auto* door = cmd->add_subcommand("door", "Whether a door is open, closed or unknown, from the points in its doorway");
  door->add_option("DOOR", a.door, "the door, e.g. door_one (its waypoint and door_width/2 give the doorway)")
      ->required();
  door->add_option("CLOUD", a.cloud, "a PCD point cloud")->required();
  add_pose_options(door, a);
  add_kb_options(door, a.kb);
  door->footer("The state is set with source perception (unless --dry-run); routing honours it.\n"
               "Example: hestia perceive door door_one scan.pcd --pose -1.5,0,1.2,0,0.2,0 --optical");
  door->callback([&a] { a.which = "door"; });

  auto* obj = cmd->add_subcommand("objects", "A semantic object map from per-frame labels (thesis Algorithms 2-4)");
  obj->add_option("FRAMES", a.frames,
                  "a JSONL file, one frame per line: {\"cloud\":\"f.pcd\",\"pose\":[x,y,z,roll,pitch,yaw],"
                  "\"labels\":{\"microwave\":0.8,...}}")
      ->required();
  obj->add_flag("--optical", a.optical, "the clouds are in a camera optical frame");
  obj->add_flag("--dry-run", a.dry_run, "only print: leave the stored object map as it is");
  add_kb_options(obj, a.kb);
  obj->footer("The map replaces the stored object map (unless --dry-run): objects:object/4 for the rules and the\n"
              "console. Prints object(Id, Label, Room, aabb(MinX,MinY,MinZ,MaxX,MaxY,MaxZ)) facts, map frame, metres\n"
              "(--json: a list of {\"id\",\"label\",\"room\",\"min\",\"max\",\"points\"}). Exit code 2: no object found.");
  obj->callback([&a] { a.which = "objects"; });
  return cmd;
}

}  // namespace hestia::controller
