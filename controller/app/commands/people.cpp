// hestia people: faces (or bodies) found and described by
// hestia::perception::people, what is learned kept by the knowledge base's
// state store (samples) and rules (person/2, person_seen/3).
#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "hestia/kb/api.hpp"
#include "subcommand.hpp"

#if HESTIA_FULL_BINARY
#include <chrono>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <optional>
#include <regex>
#include <set>

#include "answers.hpp"
#include "hestia/kb/resources.hpp"
#include "hestia/perception/people/cohort.hpp"
#include "hestia/perception/people/detect.hpp"
#include "hestia/perception/people/features.hpp"
#include "hestia/perception/people/recognizer.hpp"
#include "text_width.hpp"
#include "time_text.hpp"
#endif

namespace hestia::controller::commands::people {
namespace {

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
  std::string model;                // --model: an ONNX embedding model instead of the built-in features
  std::string features = "auto";    // --features: auto (the face net when its weights are found) | resnet | lbp
  std::string cascade;              // --cascade: face cascade XML (default: Debian's opencv-data)
  std::string c1;                   // --c1: distance | cluster-ratio | cluster | lof (default: per features, docs/people.md)
  std::string room;                 // identify --room: record person_seen(Person, Room, Time)
  std::string cohort;               // identify --cohort: background faces (default: the bundled ones)
  bool keep_images = false;         // enroll --keep-images: store the aligned crops too
};

// The options every subcommand that looks at images shares.
void add_vision_options(CLI::App* cmd, PeopleArgs& a) {
  cmd->add_flag("--aligned", a.aligned,
                "each image is already one face crop (e.g. the AT&T/ORL faces): use it whole, detect nothing");
  cmd->add_flag("--body", a.body, "full bodies (OpenCV HOG people detector) instead of faces");
  cmd->add_option("--model", a.model,
                  "an ONNX embedding model (OpenCV DNN, CPU) instead of the built-in features");
  cmd->add_option("--features", a.features,
                  "face features: resnet (dlib's face-recognition net, share/hestia/people/model), lbp (LBP "
                  "histograms), auto (resnet when its weights are installed, else lbp with a warning); bodies "
                  "always use lbp")
      ->check(CLI::IsMember({"auto", "resnet", "lbp"}))
      ->capture_default_str();
  cmd->add_option("--cascade", a.cascade,
                  "face cascade XML (default: /usr/share/opencv4/haarcascades/"
                  "haarcascade_frontalface_alt2.xml from opencv-data)");
}

}  // namespace

#if HESTIA_FULL_BINARY
namespace pp = hestia::perception::people;
using kb::Value;

namespace {

// Each known person's display name: as the facts declare it
// (person(maria, "María")), else as enrolled (--name), else the id.
// "María (maria)", or the id alone when the name is the id.
std::string person_text(const std::string& id, const std::string& name) {
  return name.empty() || name == id ? id : name + " (" + id + ")";
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

const char* const kFaceModelHint =
    "run scripts/install-deps.sh and re-run cmake (a build tree), or reinstall Hestia's data files "
    "(share/hestia/people/model); --features lbp uses the LBP features instead";

// Where the face net's weights are: $HESTIA_FACE_MODEL_DIR when set (and
// then only there), else resources().people_model (share/hestia/people/model
// of an installed Hestia; in a build tree, where CMake copies them). Empty
// when it lacks either file; `looked` then names the place.
std::filesystem::path face_model_dir(std::string& looked) {
  namespace fs = std::filesystem;
  fs::path dir;
  if (const char* env = std::getenv("HESTIA_FACE_MODEL_DIR"); env && *env) {
    dir = env;
  } else {
    try {
      dir = kb::resources().people_model;
    } catch (const kb::Error& e) {
      looked = e.what();
      return {};
    }
    if (dir.empty()) {
      looked = "this build tree's hestia-resources.txt, which names no people_model (re-run cmake)";
      return {};
    }
  }
  std::error_code ec;
  if (fs::is_regular_file(dir / pp::ResnetExtractor::kWeights, ec) &&
      fs::is_regular_file(dir / pp::ResnetExtractor::kManifest, ec))
    return dir;
  looked = dir.string();
  return {};
}

// The pieces of the pipeline a command needs, built from its options.
struct Pipeline {
  pp::Target target = pp::Target::Face;
  bool aligned = false;
  bool face_net = false;  // the extractor is the face net (ResnetExtractor)
  std::optional<pp::FaceDetector> faces;
  std::optional<pp::BodyDetector> bodies;
  std::unique_ptr<pp::FeatureExtractor> extractor;

  // Warnings (the face net's weights not found) go to `warnings`. A face
  // detector is made even for --aligned photos: each is also cut as the
  // detector would cut it (second_framing()).
  Pipeline(const PeopleArgs& a, std::ostream& warnings)
      : target(a.body ? pp::Target::Body : pp::Target::Face), aligned(a.aligned) {
    if (a.features == "resnet" && (a.body || !a.model.empty()))
      throw UsageError(a.body ? "--features resnet describes faces; --body uses the LBP features"
                              : "--features and --model both choose the features: give one");
    try {
      if (!aligned || target == pp::Target::Face) {
        if (target == pp::Target::Face)
          faces.emplace(a.cascade.empty() ? pp::FaceDetector::default_cascade() : std::filesystem::path(a.cascade));
        else
          bodies.emplace();
      }
    } catch (const pp::PeopleError& e) {
      throw InputError("detector_error", e.what());
    }
    try {
      if (a.model.empty() && target == pp::Target::Face && a.features != "lbp") {
        std::string looked;
        const std::filesystem::path dir = face_model_dir(looked);
        if (!dir.empty()) {
          extractor = std::make_unique<pp::ResnetExtractor>(dir, target);
          face_net = true;
        } else if (a.features == "resnet") {
          throw InputError("model_error", "the face net's weights (" + std::string(pp::ResnetExtractor::kWeights) +
                                              ") were not found in " + looked,
                           kFaceModelHint);
        } else {
          warnings << "hestia: warning: the face net's weights were not found (looked in " << looked
                   << "); using LBP features: " << kFaceModelHint << "\n";
        }
      }
      if (!extractor) extractor = pp::make_extractor(a.model, target);
    } catch (const pp::PeopleError& e) {
      throw InputError("model_error", e.what(), a.model.empty() ? kFaceModelHint : "");
    }
  }

  // The id of samples cut the second way, as the face detector cuts a face
  // in a whole frame (faces only; docs/people.md, "Enrolment through the
  // detector"). Faces in frames, and with the face net --aligned photos,
  // are identified against these ("Every photo through the detector").
  std::string second_id() const { return extractor->id() + kb::kSecondFramingSuffix; }
  // `crop` of `image` cut as the detector would cut it in a frame: an
  // --aligned photo through photo_as_detected; a crop the detector found
  // already is.
  cv::Mat second_framing(const cv::Mat& image, const cv::Mat& crop) const {
    return aligned ? pp::photo_as_detected(image, *faces) : crop;
  }

  // Boxes and crops of every face (body) in the image, largest first; the
  // whole image with --aligned.
  std::vector<std::pair<pp::Box, cv::Mat>> crops(const cv::Mat& image) const {
    std::vector<std::pair<pp::Box, cv::Mat>> out;
    if (aligned) {
      out.emplace_back(pp::Box{0, 0, image.cols, image.rows}, pp::aligned_crop(image, target));
      return out;
    }
    const std::vector<pp::Box> boxes = faces ? faces->detect(image) : bodies->detect(image);
    for (const auto& b : boxes) out.emplace_back(b, pp::align_crop(image, b, target));
    return out;
  }
};

cv::Mat read_image(const std::string& file) {
  try {
    return pp::read_image(file);
  } catch (const pp::PeopleError& e) {
    throw InputError("bad_image", e.what());
  }
}

const char* what_kind(const Pipeline& p) { return p.target == pp::Target::Face ? "face" : "body"; }

// The person's id must be an atom the facts can name.
void check_id(const std::string& id) {
  static const std::regex kId("[a-z][a-z0-9_]{0,63}");
  if (!std::regex_match(id, kId))
    throw InputError("bad_name", "'" + id + "' is not a person id",
                     "use lower-case letters, digits and _, starting with a letter (e.g. ana or ana_garcia), "
                     "and give the full name with --name");
}

// The people enrolled with samples of extractor id `id`.
pp::Recognizer load_model(const kb::StateStore* store, const std::string& id, const pp::RecognizerOptions& opt) {
  pp::Recognizer r(opt);
  if (!store) return r;
  std::map<std::string, std::vector<pp::Feature>> by_person;
  for (auto& s : store->person_samples(id)) by_person[s.person].push_back(std::move(s.feature));
  try {
    for (const auto& [p, fs] : by_person) r.add(p, fs);
  } catch (const pp::PeopleError& e) {
    throw InputError("state_invalid", std::string("the stored samples do not fit together: ") + e.what());
  }
  return r;
}

// Where cohort features are cached between runs (pp::cohort_features):
// $HESTIA_CACHE_DIR ("off": no cache), else $XDG_CACHE_HOME/hestia, else
// ~/.cache/hestia; no cache when none is set. The cache only saves time
// (1.1 s of face-net work per identify), so a folder that cannot be
// written costs nothing but that.
std::filesystem::path cohort_cache_dir() {
  if (const char* d = std::getenv("HESTIA_CACHE_DIR"); d && *d)
    return std::string(d) == "off" ? std::filesystem::path() : std::filesystem::path(d);
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::filesystem::path(x) / "hestia";
  if (const char* h = std::getenv("HOME"); h && *h) return std::filesystem::path(h) / ".cache" / "hestia";
  return {};
}

// The background cohort (faces of people never enrolled): one folder per
// person under `dir`, each image an aligned face crop. A folder named like
// an enrolled person is left out (their own faces are no strangers). No
// cohort for bodies: the bundled one is faces. An explicit --cohort that is
// not a folder is an error; a missing bundled one is no cohort (identify
// then warns).
std::map<std::string, std::vector<pp::Feature>> load_cohort(const PeopleArgs& a, const Pipeline& p,
                                                            const pp::Recognizer& model, bool second_framing) {
  if (p.target != pp::Target::Face) return {};
  const std::filesystem::path dir = a.cohort.empty() ? kb::resources().people_cohort : std::filesystem::path(a.cohort);
  std::error_code ec;
  if (!a.cohort.empty() && !std::filesystem::is_directory(dir, ec))
    throw InputError("bad_cohort", "cohort folder '" + a.cohort + "' does not exist",
                     "give a folder with one sub-folder of face crops per person");
  if (dir.empty() || !std::filesystem::is_directory(dir, ec)) return {};
  std::map<std::string, std::vector<pp::Feature>> cohort;
  try {
    cohort = pp::cohort_features(dir, *p.extractor, p.target, cohort_cache_dir(), nullptr,
                                 second_framing ? &*p.faces : nullptr);
  } catch (const pp::PeopleError& e) {
    throw InputError("bad_image", e.what());
  }
  for (const std::string& who : model.people()) cohort.erase(who);
  return cohort;
}

int enroll(Command& c, const PeopleArgs& a) {
  check_id(a.person);
  if (a.images.empty() && a.video.empty())
    throw UsageError("give images of the person, or --video FILE");
  kb::KnowledgeBase& kb = c.kb(/*writes=*/true);
  const Pipeline p(a, c.err());
  const double now = kb::KnowledgeBase::now();
  // A face gives two samples of one image: as enrolled (an aligned crop, or
  // the detector's box), and cut as the detector cuts faces in whole
  // frames (`twins`, id second_id()), which identify compares frames with.
  std::vector<kb::PersonSample> samples, twins;
  std::vector<pp::Feature> features;
  double extract_ms = 0;
  auto sample = [&](const std::string& id, const cv::Mat& crop, pp::Feature f) {
    kb::PersonSample s;
    s.person = a.person;
    s.extractor = id;
    s.feature = std::move(f);
    s.time = now;
    if (a.keep_images) {
      std::vector<unsigned char> png;
      cv::imencode(".png", crop, png);
      s.image.assign(png.begin(), png.end());
    }
    return s;
  };
  auto add_crop = [&](const cv::Mat& image, const cv::Mat& crop) {
    const auto t0 = std::chrono::steady_clock::now();
    pp::Feature f = p.extractor->extract(crop);
    if (p.target == pp::Target::Face) {
      const cv::Mat second = p.second_framing(image, crop);
      twins.push_back(sample(p.second_id(), second, p.aligned ? p.extractor->extract(second) : f));
    }
    extract_ms += ms_since(t0);
    samples.push_back(sample(p.extractor->id(), crop, f));
    features.push_back(std::move(f));
  };
  std::size_t skipped_images = 0;
  for (const auto& file : a.images) {
    const cv::Mat image = read_image(file);
    const auto crops = p.crops(image);
    if (crops.empty()) {
      c.err() << "hestia: warning: no " << what_kind(p) << " found in image '" << file << "'; skipped"
              << (p.target == pp::Target::Face ? " (if it is already a face crop, pass --aligned)" : "") << "\n";
      ++skipped_images;
      continue;
    }
    if (crops.size() > 1)
      c.err() << "hestia: warning: " << crops.size() << " " << what_kind(p) << (p.target == pp::Target::Face ? "s" : "ies")
              << " in image '" << file << "'; the largest is used\n";
    add_crop(image, crops.front().second);
  }
  std::size_t frames_read = 0, frames_used = 0;
  if (!a.video.empty()) {
    if (!std::filesystem::is_regular_file(a.video))
      throw InputError("bad_video", "video '" + a.video + "' does not exist");
    cv::VideoCapture cap;
    try {
      cap.open(a.video);
    } catch (const cv::Exception&) {
    }
    if (!cap.isOpened())
      throw InputError("bad_video",
                       "video '" + a.video + "' cannot be read (OpenCV videoio: AVI/MJPEG, or what FFmpeg reads)");
    cv::Mat frame;
    while (frames_read < static_cast<std::size_t>(a.max_frames) && cap.read(frame)) {
      if (frames_read++ % static_cast<std::size_t>(a.frameskip) != 0) continue;
      const auto crops = p.crops(frame);
      if (crops.empty()) continue;
      ++frames_used;
      add_crop(frame, crops.front().second);
    }
    if (frames_used == 0 && samples.empty())
      throw InputError("no_face", "no " + std::string(what_kind(p)) + " found in the " +
                                      std::to_string(frames_read) + " frames read of video '" + a.video + "'");
  }
  if (samples.empty())
    throw InputError("no_face",
                     "no " + std::string(what_kind(p)) + " found in " +
                         (a.images.size() == 1 ? "image '" + a.images[0] + "'"
                                               : "any of the " + std::to_string(a.images.size()) + " images"),
                     p.target == pp::Target::Face ? "if they are already face crops, pass --aligned" : "");
  // Near-duplicates of stored samples or of each other add nothing.
  std::vector<pp::Feature> existing;
  if (const kb::StateStore* store = kb.store())
    for (auto& s : store->person_samples(p.extractor->id()))
      if (s.person == a.person) existing.push_back(std::move(s.feature));
  const std::size_t candidates = samples.size();
  {
    const auto keep = pp::novel_samples(features, existing);
    std::vector<kb::PersonSample> ks, kt;
    std::vector<pp::Feature> kf;
    for (std::size_t i : keep) {
      ks.push_back(std::move(samples[i]));
      kf.push_back(std::move(features[i]));
      if (!twins.empty()) kt.push_back(std::move(twins[i]));
    }
    samples = std::move(ks);
    features = std::move(kf);
    twins = std::move(kt);
  }
  const std::size_t duplicates = candidates - samples.size();
  // The model update an enrolment costs: the stored people, then these
  // samples added to them (online, no refit from scratch).
  pp::Recognizer model = load_model(kb.store(), p.extractor->id(), {});
  const auto t0 = std::chrono::steady_clock::now();
  model.add(a.person, features);
  const double update_ms = ms_since(t0);
  const std::string name = a.name.empty() ? a.person : a.name;
  std::int64_t seq = 0;
  if (!samples.empty()) {
    std::vector<kb::PersonSample> both = samples;
    both.insert(both.end(), twins.begin(), twins.end());
    seq = kb.enroll_person({a.person, name, now}, both, "cli");
  }
  const std::size_t total = model.samples(a.person);
  if (c.json_mode()) {
    json j{{"person", a.person},     {"name", name},
           {"samples", samples.size()}, {"duplicates_skipped", duplicates}, {"images_skipped", skipped_images}, {"total_samples", total},
           {"images_kept", a.keep_images}, {"extractor", p.extractor->id()},
           {"second_framing", twins.empty() ? json(nullptr) : json(p.second_id())},
           {"extract_ms", extract_ms},   {"update_ms", update_ms},
           {"seq", seq}};
    if (!a.video.empty()) j["video"] = {{"frames_read", frames_read}, {"frames_used", frames_used}};
    c.out() << j.dump() << "\n";
  } else {
    c.out() << "enrolled " << a.person << (name != a.person ? " (" + name + ")" : "") << ": " << samples.size()
            << (samples.size() == 1 ? " sample" : " samples");
    if (!a.video.empty()) c.out() << " (" << frames_used << " of " << frames_read << " video frames)";
    if (duplicates) c.out() << ", " << duplicates << " near-duplicates skipped";
    c.out() << ", " << total << " in all; model updated in " << std::fixed << std::setprecision(2) << update_ms
            << " ms" << (a.keep_images ? "; crops kept" : "; no images kept") << "\n";
  }
  return kOk;
}

int identify(Command& c, const PeopleArgs& a) {
  kb::KnowledgeBase& kb = c.kb(/*writes=*/!a.room.empty());
  if (!a.room.empty()) {
    kb::api::must_be_node(kb.engine(), a.room);
  }
  const Pipeline p(a, c.err());
  pp::RecognizerOptions opt;
  try {
    opt.c1 = pp::outlier_method_from_string(!a.c1.empty() ? a.c1 : p.face_net ? "cluster-ratio" : "distance");
  } catch (const pp::PeopleError& e) {
    throw UsageError(e.what());
  }
  // Faces are compared with the samples cut as the face detector cuts them
  // (enroll's second framing), the cohort cut so too: faces found in whole
  // frames, and with the face net --aligned photos too, which are then put
  // through the detector (LBP names photos better as aligned crops;
  // docs/people.md, "Every photo through the detector"). Unless someone was
  // enrolled before Hestia kept those: then all are compared as enrolled.
  const bool wants_second = p.target == pp::Target::Face && (!p.aligned || p.face_net);
  bool second = false;
  std::size_t other = 0;
  if (const kb::StateStore* store = kb.store()) {
    std::set<std::string> as_enrolled, as_detected;
    for (const auto& s : store->person_samples()) {
      if (s.extractor == p.extractor->id())
        as_enrolled.insert(s.person);
      else if (s.extractor == p.second_id())
        as_detected.insert(s.person);
      else if (!s.extractor.ends_with(kb::kSecondFramingSuffix))
        ++other;
    }
    if (wants_second && !as_enrolled.empty()) {
      std::vector<std::string> missing;
      std::set_difference(as_enrolled.begin(), as_enrolled.end(), as_detected.begin(), as_detected.end(),
                          std::back_inserter(missing));
      second = missing.empty();
      if (!second) {
        std::string who;
        for (const std::string& m : missing) who += (who.empty() ? "" : ", ") + m;
        c.err() << "hestia: note: " << who << (missing.size() == 1 ? " was" : " were")
                << " enrolled before Hestia cut each photo as its face detector does; faces are named better "
                   "once they are enrolled again (hestia people forget, then enroll)\n";
      }
    }
  }
  // The decision each kind of features was measured best with on the
  // development draws (docs/people.md): the face net, cluster-ratio with
  // the cohort's 0.5th percentile on the second framing (1st as enrolled);
  // LBP, distance with its 2nd.
  if (p.face_net) opt.cohort_far = second ? 0.005 : 0.01;
  pp::Recognizer model = load_model(kb.store(), second ? p.second_id() : p.extractor->id(), opt);
  if (model.samples() == 0) {
    std::string m = "nobody is enrolled with these features (" + p.extractor->id() + ")";
    m += other ? "; " + std::to_string(other) +
                     " samples were made with other options (--features, --model, --body) or an older feature extractor:" +
                     " enrol the people again to use them"
               : "; enrol people first: hestia people enroll NAME IMAGE...";
    throw NoAnswer("nobody_enrolled", m);
  }
  model.set_cohort(load_cohort(a, p, model, second));
  std::map<std::string, std::string> names = display_names(c.kb());
  std::set<std::string> seen;
  std::size_t faces = 0, untrusted = 0;
  for (const auto& file : a.images) {
    const cv::Mat image = read_image(file);
    const auto crops = p.crops(image);
    if (crops.empty()) c.err() << "hestia: no " << what_kind(p) << " found in image '" << file << "'\n";
    for (const auto& [box, crop] : crops) {
      ++faces;
      pp::Identity id = model.identify(p.extractor->extract(second ? p.second_framing(image, crop) : crop));
      if (id.known) seen.insert(*id.person);
      if (!id.warning.empty()) {
        ++untrusted;
        if (model.cohort_people() == 0)
          id.warning += p.target == pp::Target::Face
                            ? "; reinstall Hestia's data files (share/hestia/people/cohort) or give --cohort DIR"
                            : "; bodies have no cohort yet";
      }
      if (c.json_mode()) {
        json j{{"image", file},
               {"person", id.known ? json(*id.person) : json(nullptr)},
               {"name", id.known ? json(names[*id.person]) : json(nullptr)},
               {"known", id.known},
               {"score", std::isfinite(id.score) ? json(id.score) : json(nullptr)},
               {"distance", id.distance},
               {"box", {box.x, box.y, box.w, box.h}},
               {"warning", id.warning.empty() ? json(nullptr) : json(id.warning)}};
        c.out() << j.dump() << "\n";
      } else {
        std::ostringstream who;
        if (id.known)
          who << person_text(*id.person, names[*id.person]);
        else
          who << "unknown (nearest: " << id.nearest << ")";
        c.out() << file << "  [" << box.x << "," << box.y << "," << box.w << "," << box.h << "]  "
                << pad(who.str(), 28) << " score " << std::fixed << std::setprecision(2) << id.score << "\n";
        if (!id.warning.empty()) c.out() << "  warning: " << id.warning << "\n";
      }
    }
  }
  if (!a.room.empty()) {
    const double now = kb::KnowledgeBase::now();
    for (const auto& person : seen) {
      kb.record_sighting({person, a.room, now, "perception"});
      if (!c.json_mode()) c.err() << "hestia: recorded " << person << " seen in " << a.room << "\n";
    }
  }
  if (faces == 0) return kNoAnswer;
  // A face C1 could not judge is not "a stranger" (exit 2): it is reported
  // unknown, with the warning, and the command succeeded.
  return seen.empty() && untrusted == 0 ? kNoAnswer : kOk;
}

int list(Command& c) {
  const json people = people_json(c.kb());
  if (c.json_mode()) {
    c.out() << people.dump() << "\n";
    return kOk;
  }
  if (people.empty()) {
    c.out() << "nobody is enrolled\n";
    return kOk;
  }
  std::vector<std::string> who;
  std::size_t width = 22;
  for (const auto& p : people) {
    who.push_back(person_text(p["person"].get<std::string>(), p["name"].get<std::string>()));
    width = std::max(width, display_width(who.back()) + 2);
  }
  c.out() << pad("person", width) << pad("samples", 9) << pad("enrolled", kIsoTimeWidth + 2) << "room\n";
  for (std::size_t i = 0; i < people.size(); ++i) {
    const json& p = people[i];
    c.out() << pad(who[i], width) << pad(std::to_string(p["samples"].get<std::size_t>()), 9)
            << pad(p["enrolled"].get<std::string>(), kIsoTimeWidth + 2)
            << (p["room"].is_null() ? "-" : p["room"].get<std::string>()) << "\n";
  }
  return kOk;
}

int forget(Command& c, const PeopleArgs& a) {
  check_id(a.person);
  kb::KnowledgeBase& kb = c.kb(/*writes=*/true);
  const double now = kb::KnowledgeBase::now();
  std::int64_t seq = 0;
  seq = kb.forget_person(a.person, now);
  json counts = json::object();
  for (const auto& ev : kb.store()->events(now))
    if (ev.seq == seq) counts = json::parse(ev.detail, nullptr, false);
  const bool in_facts = kb.declared_in_facts(a.person);
  if (c.json_mode()) {
    json j{{"forgotten", true}, {"seq", seq}, {"declared_in_facts", in_facts}};
    for (auto& [k, v] : counts.items()) j[k] = v;
    c.out() << j.dump() << "\n";
  } else {
    c.out() << "forgot " << a.person << ": " << counts.value("samples", 0) << " samples, "
            << counts.value("sightings", 0) << " sighting(s), " << counts.value("events", 0)
            << " log entries erased; the state file was scrubbed (secure_delete, WAL checkpoint)\n";
  }
  if (in_facts)
    c.err() << "hestia: warning: the facts files still declare person(" << a.person
            << ", ...); remove it there to forget them fully\n";
  return kOk;
}

}  // namespace

int cmd_people(const PeopleArgs& a, std::ostream& out, std::ostream& err) {
  Command c(a.kb, out, err);
  try {
    if (a.action == "enroll") return enroll(c, a);
    if (a.action == "identify") return identify(c, a);
    if (a.action == "list") return list(c);
    if (a.action == "forget") return forget(c, a);
  } catch (const pp::PeopleError& e) {
    throw InputError("people_error", e.what());
  } catch (const cv::Exception& e) {
    throw InputError("opencv_error", std::string("OpenCV: ") + e.err);
  }
  throw UsageError("give a subcommand: enroll, identify, list or forget");
}
#endif

Registered add(CLI::App& cmd) {
  auto a = std::make_shared<PeopleArgs>();

  cmd.require_subcommand(1);
  cmd.footer(
      "Everything learned is kept in the state file (--state); images only with --keep-images.\n"
      "Example: hestia people enroll ana photos/ana_*.jpg && hestia people identify door.jpg --room hall");

  auto* enroll = cmd.add_subcommand("enroll", "Learn a person from images or a video (no retraining)");
  enroll->add_option("NAME", a->person, "the person's id as the facts name them: lower-case letters, digits, _ "
                                       "(e.g. ana)")
      ->required();
  enroll->add_option("IMAGE", a->images, "images of the person (one face each, or one crop with --aligned)");
  enroll->add_option("--name", a->name, "the name people read, e.g. \"Ana García\" (default: NAME)");
  enroll->add_option("--video", a->video, "a video of the person (every --frameskip-th frame is used)");
  enroll->add_option("--frameskip", a->frameskip, "use one frame in N of the video")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  enroll->add_option("--max-frames", a->max_frames, "read at most this many frames of the video")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  enroll->add_flag("--keep-images", a->keep_images, "also store the aligned crops (PNG) in the state file");
  add_vision_options(enroll, *a);
  add_kb_options(enroll, a->kb);
  enroll->callback([a] { a->action = "enroll"; });
  enroll->footer("Example: hestia people enroll s01 faces/s01/{1..7}.pgm --aligned --state /tmp/state.db");

  auto* identify = cmd.add_subcommand("identify", "Who is in the image: one result per face found");
  identify->add_option("IMAGE", a->images, "images to look at")->required();
  identify->add_option("--room", a->room, "also record that each known person was seen in this room, now");
  identify->add_option("--cohort", a->cohort,
                       "faces of people never enrolled, one sub-folder of face crops per person, that strangers "
                       "are told by; give at least 10 people (default: the bundled ORL cohort of 10, share/hestia/people/cohort)");
  identify->add_option("--c1", a->c1,
                       "the known/unknown detector: distance, cluster-ratio, cluster, lof (default: cluster-ratio "
                       "with the face net, distance with LBP)")
      ->check(CLI::IsMember({"cluster-ratio", "cluster", "lof", "distance"}));
  add_vision_options(identify, *a);
  add_kb_options(identify, a->kb);
  identify->callback([a] { a->action = "identify"; });
  identify->footer(
      "--json: one object per face and line: {\"image\",\"person\" (null if unknown),\"name\",\"known\",\n"
      "\"score\" (<= 1 known, > 1 unknown),\"distance\",\"box\":[x,y,w,h],\"warning\" (null, or why the face\n"
      "could not be judged: it is then unknown and no sighting is recorded)}.\n"
      "Exit code 0: someone known was found, or a face could not be judged; 2: no face, or only strangers.");

  auto* list = cmd.add_subcommand("list", "The people the robot has enrolled");
  add_kb_options(list, a->kb);
  list->callback([a] { a->action = "list"; });

  auto* forget = cmd.add_subcommand("forget", "Erase every trace of a person (samples, facts, sightings, log)");
  forget->add_option("NAME", a->person, "the person's id")->required();
  add_kb_options(forget, a->kb);
  forget->callback([a] { a->action = "forget"; });
  forget->footer("Only a record that someone was forgotten stays, with no name.");
  return HESTIA_HEAVY_REGISTERED(a, cmd_people);
}

}  // namespace hestia::controller::commands::people
