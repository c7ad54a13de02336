#include <CLI/CLI.hpp>
#include "people_cli.hpp"

namespace hestia::controller {

namespace {

// The options every subcommand that looks at images shares.
void add_vision_options(CLI::App* cmd, PeopleArgs& a) {
  cmd->add_flag("--aligned", a.aligned,
                "each image is already one face crop (e.g. the AT&T/ORL faces): use it whole, detect nothing");
  cmd->add_flag("--body", a.body, "full bodies (OpenCV HOG people detector) instead of faces");
  cmd->add_option("--model", a.model,
                  "an ONNX embedding model (OpenCV DNN, CPU) instead of the built-in LBP features");
  cmd->add_option("--cascade", a.cascade,
                  "face cascade XML (default: /usr/share/opencv4/haarcascades/"
                  "haarcascade_frontalface_default.xml from opencv-data)");
}

}  // namespace

CLI::App* add_people_subcommand(CLI::App& app, PeopleArgs& a) {
  auto* people = app.add_subcommand("people", "Known people: enrol, identify, list, forget (faces or bodies)");
  people->require_subcommand(1);
  people->footer(
      "Everything learned is kept in the state file (--state); images only with --keep-images.\n"
      "Example: hestia people enroll ana photos/ana_*.jpg && hestia people identify door.jpg --room hall");

  auto* enroll = people->add_subcommand("enroll", "Learn a person from images or a video (no retraining)");
  enroll->add_option("NAME", a.person, "the person's id as the facts name them: lower-case letters, digits, _ "
                                       "(e.g. ana)")
      ->required();
  enroll->add_option("IMAGE", a.images, "images of the person (one face each, or one crop with --aligned)");
  enroll->add_option("--name", a.name, "the name people read, e.g. \"Ana García\" (default: NAME)");
  enroll->add_option("--video", a.video, "a video of the person (every --frameskip-th frame is used)");
  enroll->add_option("--frameskip", a.frameskip, "use one frame in N of the video")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  enroll->add_option("--max-frames", a.max_frames, "read at most this many frames of the video")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  enroll->add_flag("--keep-images", a.keep_images, "also store the aligned crops (PNG) in the state file");
  add_vision_options(enroll, a);
  add_kb_options(enroll, a.kb);
  enroll->callback([&a] { a.action = "enroll"; });
  enroll->footer("Example: hestia people enroll s01 faces/s01/{1..7}.pgm --aligned --state /tmp/state.db");

  auto* identify = people->add_subcommand("identify", "Who is in the image: one result per face found");
  identify->add_option("IMAGE", a.images, "images to look at")->required();
  identify->add_option("--room", a.room, "also record that each known person was seen in this room, now");
  identify->add_option("--c1", a.c1, "the known/unknown detector: cluster-ratio (default), cluster, lof, distance")
      ->check(CLI::IsMember({"cluster-ratio", "cluster", "lof", "distance"}))
      ->capture_default_str();
  add_vision_options(identify, a);
  add_kb_options(identify, a.kb);
  identify->callback([&a] { a.action = "identify"; });
  identify->footer(
      "--json: one object per face and line: {\"image\",\"person\" (null if unknown),\"name\",\"known\",\n"
      "\"score\" (<= 1 known, > 1 unknown),\"distance\",\"box\":[x,y,w,h]}.\n"
      "Exit code 0: someone known was found; 2: no face, or only unknown people.");

  auto* list = people->add_subcommand("list", "The people the robot has enrolled");
  add_kb_options(list, a.kb);
  list->callback([&a] { a.action = "list"; });

  auto* forget = people->add_subcommand("forget", "Erase every trace of a person (samples, facts, sightings, log)");
  forget->add_option("NAME", a.person, "the person's id")->required();
  add_kb_options(forget, a.kb);
  forget->callback([&a] { a.action = "forget"; });
  forget->footer("Only a record that someone was forgotten stays, with no name.");
  return people;
}

}  // namespace hestia::controller
