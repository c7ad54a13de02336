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
// - Thread safety: LbpExtractor is thread-safe; OnnxExtractor is not (one
//   cv::dnn::Net), use one per thread.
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

// LbpExtractor, or OnnxExtractor when `model` is not empty.
std::unique_ptr<FeatureExtractor> make_extractor(const std::filesystem::path& model, Target target);

}  // namespace hestia::perception::people
