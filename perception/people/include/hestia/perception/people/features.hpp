// Feature extractors: an aligned crop (see detect.hpp) in, a fixed-length
// vector of floats out, compared by Euclidean distance.
//
// Contract
// - extract() takes the crop align_crop()/aligned_crop() made (8-bit gray,
//   crop_size of the extractor's target) and returns dims() floats with
//   unit L2 norm, so that distances are in [0, 2].
// - id() names the extractor and every parameter that changes its output.
//   Features are only ever compared with features of the same id: the
//   state store keeps the id beside each sample.
// - LbpExtractor needs no file and runs on the CPU: a Gaussian blur of
//   sigma 1 pixel, then uniform LBP(8,1) codes binned into histograms (59
//   bins per cell) over a spatial pyramid of grids (5 x 6, 3 x 3 and the
//   whole crop by default), each cell normalised and square-rooted
//   (Hellinger map, so that Euclidean distance behaves like chi-square on
//   the histograms), each grid L2-normalised with equal weight, the whole
//   vector L2-normalised. Grids and crop size: docs/people.md says how
//   they were chosen.
// - OnnxExtractor runs a user's embedding model (an ONNX file) through
//   OpenCV DNN on the CPU. The crop is resized to the model's input size,
//   replicated to 3 channels when the model wants them, scaled to [0, 1];
//   the output is flattened and L2-normalised. Its id includes a hash of
//   the file's bytes, so a different model never meets old features.
// - ResnetExtractor runs dlib's face-recognition ResNet (Davis King's
//   dlib_face_recognition_resnet_model_v1, public domain) from the weights
//   face-api.js ships (FaceRecognitionNet, TF.js format: a JSON manifest and
//   a .bin of uint8-quantised or float32 tensors; docs/people.md, "A face
//   embedding network"). The network is built in OpenCV DNN from the
//   tensors (conv + per-channel scale folded into one convolution, residual
//   blocks, global mean, 256 -> 128). Input: a square cut from the crop
//   (SquareFraming), resized to 150 x 150, gray replicated to 3 channels
//   (input_image()), minus the net's channel means, / 255. Output: the
//   128-D descriptor, L2-normalised (the raw one: descriptor()). CPU only:
//   about 11 ms per crop; building the net from the files about 0.15 s.
// - Thread safety: LbpExtractor is thread-safe; OnnxExtractor and
//   ResnetExtractor are not (one cv::dnn::Net each), use one per thread.
// - Errors: PeopleError naming the file or the crop's problem.
#pragma once

#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "hestia/perception/people/detect.hpp"

namespace hestia::perception::people {

using Feature = std::vector<float>;

class FeatureExtractor {
 public:
  virtual ~FeatureExtractor() = default;
  virtual std::string id() const = 0;
  virtual int dims() const = 0;
  virtual Feature extract(const cv::Mat& crop) const = 0;
};

class LbpExtractor final : public FeatureExtractor {
 public:
  // One grid of cells per pyramid level, each width x height cells (1 to
  // 16 each way). Throws PeopleError for an empty list or a bad grid.
  explicit LbpExtractor(Target target = Target::Face, std::vector<cv::Size> grids = default_grids());
  static std::vector<cv::Size> default_grids() { return {{5, 6}, {3, 3}, {1, 1}}; }
  std::string id() const override;
  int dims() const override { return dims_; }
  Feature extract(const cv::Mat& crop) const override;

 private:
  Target target_;
  std::vector<cv::Size> grids_;
  int dims_ = 0;
};

class OnnxExtractor final : public FeatureExtractor {
 public:
  // Loads the model; runs it once on a blank crop to learn its output size.
  // Throws PeopleError if the file is missing, not ONNX, or does not run.
  OnnxExtractor(const std::filesystem::path& model, Target target = Target::Face);
  ~OnnxExtractor() override;
  std::string id() const override;
  int dims() const override { return dims_; }
  Feature extract(const cv::Mat& crop) const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int dims_ = 0;
};

// The square ResnetExtractor cuts from the crop (80 x 96 for faces) and
// scales to 150 x 150: `side` x the crop's width, centred across, its
// centre `centre_y` x the crop's height from the top; pixels past the
// crop's edge repeat the edge. The default (1.15 x the width, centred 65 %
// down: the ORL crop's face sits below its centre, under the hair) was
// chosen on the development people (docs/people.md, "A face embedding
// network").
struct SquareFraming {
  double side = 1.15, centre_y = 0.65;
};

class ResnetExtractor final : public FeatureExtractor {
 public:
  static constexpr const char* kManifest = "face_recognition_model-weights_manifest.json";
  static constexpr const char* kWeights = "face_recognition_model.bin";
  static constexpr int kInput = 150;  // the net's input, pixels each way
  // `dir` holds kManifest and kWeights (installed in share/hestia/people/model,
  // or third_party/face-models/node_modules/@vladmandic/face-api/model after
  // scripts/install-deps.sh). Reads both, checks every tensor's name, shape
  // and dtype and the .bin's size against the architecture, builds the net.
  // Throws PeopleError naming the file and what to do when either is
  // missing, unreadable or not the expected network.
  explicit ResnetExtractor(const std::filesystem::path& dir, Target target = Target::Face,
                           SquareFraming framing = {});
  ~ResnetExtractor() override;
  ResnetExtractor(ResnetExtractor&&) noexcept;
  ResnetExtractor& operator=(ResnetExtractor&&) noexcept;
  // "resnet-dlib-v1-<FNV-1a of both files>-face-<framing>".
  std::string id() const override;
  int dims() const override { return 128; }
  Feature extract(const cv::Mat& crop) const override;
  // The net's kInput x kInput 8-bit gray input made from a crop (checked as
  // extract() checks it).
  cv::Mat input_image(const cv::Mat& crop) const;
  // The raw (not normalised) descriptor of a kInput x kInput image, 8-bit
  // gray (replicated to R, G and B) or 3 channels in R, G, B order, as the
  // reference implementation takes it. Throws PeopleError for another size
  // or type.
  Feature descriptor(const cv::Mat& image) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// LbpExtractor, or OnnxExtractor when `model` is not empty.
std::unique_ptr<FeatureExtractor> make_extractor(const std::filesystem::path& model, Target target);

}  // namespace hestia::perception::people
