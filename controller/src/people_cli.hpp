// hestia people enroll | identify | list | forget: the CLI11 registration
// (internal to hestia::controller). Only CLI11, the standard library and
// command.hpp here, so that the command can move to a second executable
// with OpenCV without touching `hestia`'s start-up.
#pragma once

#include "cli_fwd.hpp"
#include <iosfwd>
#include <string>
#include <vector>

#include "command.hpp"

namespace hestia::controller {

struct PeopleArgs {
  KbOptions kb;
  std::string action;               // enroll | identify | list | forget
  std::string person;               // enroll, forget: the person's id
  std::string name;                 // enroll --name: the name people read (default: the id)
  std::vector<std::string> images;  // enroll, identify
  std::string video;                // enroll --video
  int frameskip = 10;               // enroll --frameskip: use 1 frame in N
  int max_frames = 3000;            // enroll --max-frames: frames read at most
  bool aligned = false;             // --aligned: each image is one face (or body) crop, no detection
  bool body = false;                // --body: full bodies (HOG) instead of faces
  std::string model;                // --model: an ONNX embedding model instead of LBP
  std::string cascade;              // --cascade: face cascade XML (default: Debian's opencv-data)
  std::string c1 = "cluster-ratio"; // --c1: cluster-ratio | cluster | lof | distance
  std::string room;                 // identify --room: record person_seen(Person, Room, Time)
  bool keep_images = false;         // enroll --keep-images: store the aligned crops too
};

// Registers `people` and its four subcommands on `app`, binding them to `a`.
CLI::App* add_people_subcommand(CLI::App& app, PeopleArgs& a);

int cmd_people(const PeopleArgs& a, std::ostream& out, std::ostream& err);

}  // namespace hestia::controller
