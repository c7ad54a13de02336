// Finding people in images, and the aligned crops the features are made of.
//
// Contract
// - Images are cv::Mat, 8-bit, 1 channel (gray) or 3 channels (BGR, as
//   cv::imread gives). Boxes are pixels in the image given: x, y of the top
//   left corner, width and height.
// - Faces come from an OpenCV cascade (Debian's opencv-data: Haar or LBP
//   frontal face); full bodies from OpenCV's HOG people detector (its
//   built-in linear SVM: no file). Neither downloads anything.
// - An "aligned" image is one that is already a single crop of the target
//   (a face crop such as the AT&T/ORL images): it is used whole, and no
//   detector runs. Callers say so explicitly (the CLI's --aligned); nothing
//   here guesses, because cascades often miss faces in tight crops.
// - Thread safety: a detector is not safe to use from two threads at once
//   (cv::CascadeClassifier keeps scratch state); use one per thread.
//   Free functions are thread-safe.
// - Errors: PeopleError (derived from std::runtime_error) with a message
//   naming the file or the value and what to do next.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace hestia::perception::people {

class PeopleError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Box {
  int x = 0, y = 0, w = 0, h = 0;
  friend bool operator==(const Box&, const Box&) = default;
};

// What is detected and cropped: faces (default) or whole bodies.
enum class Target { Face, Body };
const char* to_string(Target t);

// The crop every extractor receives: gray, this size, contrast equalised.
// Faces: 80 x 96 (the 92 x 112 ORL aspect); bodies: 64 x 128 (HOG's window).
cv::Size crop_size(Target t);

// The cascade's search: scale step and the neighbours a detection needs
// (OpenCV's detectMultiScale scaleFactor and minNeighbors; docs/people.md
// says how the defaults were measured).
struct CascadeOptions {
  double scale_factor = 1.1;
  int min_neighbours = 4;
};

class FaceDetector {
 public:
  // Debian's /usr/share/opencv4/haarcascades/haarcascade_frontalface_alt2.xml
  // (or $HESTIA_FACE_CASCADE when set); chosen over frontalface_default on
  // the development frames (docs/people.md, "Where the gap comes from").
  static std::filesystem::path default_cascade();
  // Throws PeopleError if the file is missing or not a cascade, or if
  // options.scale_factor <= 1 or options.min_neighbours < 0.
  explicit FaceDetector(const std::filesystem::path& cascade = default_cascade(), CascadeOptions options = {});
  ~FaceDetector();
  FaceDetector(FaceDetector&&) noexcept;
  FaceDetector& operator=(FaceDetector&&) noexcept;

  // Faces at least `min_size` pixels wide, largest first.
  std::vector<Box> detect(const cv::Mat& image, int min_size = 40) const;
  // The cascade file (absolute) and the options: what makes two detectors
  // find the same boxes, for keys of cached features (cohort.hpp).
  const std::string& id() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class BodyDetector {
 public:
  BodyDetector();
  ~BodyDetector();
  BodyDetector(BodyDetector&&) noexcept;
  BodyDetector& operator=(BodyDetector&&) noexcept;
  // Upright people (HOG default people detector, 64 x 128 window, images
  // upscaled when smaller than that), most confident first.
  std::vector<Box> detect(const cv::Mat& image) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The image as 8-bit gray (a copy when converted). Throws PeopleError for
// empty images or other depths.
cv::Mat to_gray(const cv::Mat& image);

// The aligned crop of `box` in `image`, at crop_size(t), histogram-equalised.
// Faces: the box is widened to the ORL framing (hair to chin: 1.1 x the
// detector's width, 1.34 x its width in height, centred 8 % lower), and the
// face is rotated so that the eyes are level when both are found
// (haarcascade_eye). The box is clipped to the image.
// `FaceFraming` says how a face box is widened: the crop is `width` x the
// box's width wide, `height` x its width tall, centred `down` x its height
// below the box's centre (defaults: docs/people.md says how they were
// measured). `level_eyes` false: no eye detection and no rotation (measured
// too: on the composited frames it changes a face or two, within noise).
struct FaceFraming {
  double width = 1.0, height = 1.22, down = -0.08;
  bool level_eyes = true;
};
cv::Mat align_crop(const cv::Mat& image, const Box& box, Target t, const FaceFraming& framing = {});
// An aligned image used whole: to_gray, resized to crop_size(t), equalised.
cv::Mat aligned_crop(const cv::Mat& image, Target t);

// Registration of a detected face to the enrolment crops' framing (issue
// #18): the cascade's box jitters by more than the features tolerate, so
// the crop is searched for instead of cut at a fixed offset. `mean` is the
// mean of aligned face crops (mean_face(), e.g. of the background cohort),
// the crop's expected look. Measured, not adopted: `hestia people` still
// uses align_crop() (docs/people.md, "Registration to the mean face"). Around the ORL framing of the box
// (1.22 x its width wide, 1.485 x tall, centred 10 % of its height up: the
// mean box of the cascade on the ORL crops themselves, docs/people.md), at
// five scales (x 0.84 to 1.19) and shifts of up to 15 % of the crop each
// way, the window whose inner face (the mean's central 60 x 72 pixels, both
// blurred with sigma 3, equalised) correlates best with the mean's
// (normalised cross-correlation) is cut, clipped to the image, resized to
// crop_size and equalised. No eye levelling. `mean`: CV_32F, crop_size of
// faces; throws PeopleError otherwise or for an empty box.
cv::Mat registered_crop(const cv::Mat& image, const Box& box, const cv::Mat& mean);
// An enrolment photo (a face crop, as --aligned takes) cut the way a face
// in a whole frame is: the photo scaled x 2, its border replicated by half
// its size each way (so that the framing may reach past the crop), the
// largest face `detector` finds (at least 40 pixels) cropped with
// align_crop(framing). Enrolment and cohort features made this way meet
// the detector's framing and jitter on both sides (docs/people.md, "Enrolment
// through the detector"). When no face is found: aligned_crop(photo), and
// *found (if given) is false.
cv::Mat photo_as_detected(const cv::Mat& photo, const FaceDetector& detector, const FaceFraming& framing = {},
                          bool* found = nullptr);
// The mean of aligned face crops (8-bit gray, crop_size(Target::Face), as
// aligned_crop() makes them): CV_32F. Throws PeopleError when `crops` is
// empty or a crop is not such a crop.
cv::Mat mean_face(const std::vector<cv::Mat>& crops);

// Reads an image file (PNG, JPEG, PGM/PPM or BMP) as 8-bit colour. Throws
// PeopleError naming the file when it is missing, not one of those formats
// or not decodable, larger than kMaxImageBytes, or when its header declares
// more than kMaxImageSide pixels a side or kMaxImagePixels in all, or more
// than its bytes can hold (a file cut short; hestia/perception/image/
// declared_size.hpp). All checked before decoding: a small PNG can declare
// gigabytes of pixels.
inline constexpr std::uintmax_t kMaxImageBytes = std::uintmax_t{100} << 20;
inline constexpr std::uint64_t kMaxImageSide = 16384, kMaxImagePixels = 50'000'000;
cv::Mat read_image(const std::filesystem::path& file);

}  // namespace hestia::perception::people
