#include "hestia/perception/people/features.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <system_error>
#include <utility>

namespace hestia::perception::people {
namespace fs = std::filesystem;

namespace {

// Uniform LBP(8,1): the 58 codes with at most two 0/1 transitions get a bin
// each, every other code shares bin 58.
const std::array<std::uint8_t, 256>& uniform_table() {
  static const std::array<std::uint8_t, 256> table = [] {
    std::array<std::uint8_t, 256> t{};
    std::uint8_t next = 0;
    for (int c = 0; c < 256; ++c) {
      int transitions = 0;
      for (int b = 0; b < 8; ++b) transitions += ((c >> b) & 1) != ((c >> ((b + 1) % 8)) & 1);
      t[static_cast<std::size_t>(c)] = transitions <= 2 ? next++ : 58;
    }
    return t;
  }();
  return table;
}

void l2_normalise(Feature& f) {
  double s = 0;
  for (float v : f) s += static_cast<double>(v) * v;
  if (s <= 0) return;
  const float inv = static_cast<float>(1.0 / std::sqrt(s));
  for (float& v : f) v *= inv;
}

void check_crop(const cv::Mat& crop, Target t) {
  if (crop.empty() || crop.type() != CV_8UC1 || crop.size() != crop_size(t))
    throw PeopleError(std::string("a ") + to_string(t) + " crop must be 8-bit gray, " +
                      std::to_string(crop_size(t).width) + " x " + std::to_string(crop_size(t).height) +
                      " pixels: make it with align_crop() or aligned_crop()");
}

}  // namespace

// --- LBP ----------------------------------------------------------------------

LbpExtractor::LbpExtractor(Target target, std::vector<cv::Size> grids) : target_(target), grids_(std::move(grids)) {
  if (grids_.empty()) throw PeopleError("an LBP pyramid needs at least one grid");
  for (const cv::Size& g : grids_) {
    if (g.width < 1 || g.height < 1 || g.width > 16 || g.height > 16)
      throw PeopleError("an LBP grid must have 1 to 16 cells each way");
    dims_ += g.width * g.height * 59;
  }
}

std::string LbpExtractor::id() const {
  // v1 was the single 5 x 6 grid; v2 the pyramid (its features never meet v1's).
  const cv::Size s = crop_size(target_);
  std::string grids;
  for (const cv::Size& g : grids_)
    grids += (grids.empty() ? "" : "+") + std::to_string(g.width) + "x" + std::to_string(g.height);
  return std::string("lbp-u2-8-1-") + grids + "-" + to_string(target_) + "-" + std::to_string(s.width) + "x" +
         std::to_string(s.height) + "-g1-sqrt-v2";
}

Feature LbpExtractor::extract(const cv::Mat& crop) const {
  check_crop(crop, target_);
  // A light blur first: LBP(8,1) on raw pixels is as far from the same
  // image re-encoded as JPEG (quality 75: 0.36) as from another photo of the
  // person (0.45-0.58); with sigma 1 pixel, 0.24 against 0.47-0.67.
  cv::Mat smooth;
  cv::GaussianBlur(crop, smooth, cv::Size(0, 0), 1.0);
  const auto& table = uniform_table();
  const int W = crop.cols, H = crop.rows;
  // Codes of the interior pixels (the border has no full neighbourhood),
  // computed once and binned into every grid of the pyramid.
  Feature f(static_cast<std::size_t>(dims_), 0.0f);
  std::vector<int> cell_pixels(static_cast<std::size_t>(dims_ / 59), 0);
  std::vector<int> first_cell;  // of each grid
  for (int c = 0; const cv::Size& g : grids_) {
    first_cell.push_back(c);
    c += g.width * g.height;
  }
  for (int y = 1; y < H - 1; ++y) {
    const std::uint8_t* up = smooth.ptr<std::uint8_t>(y - 1);
    const std::uint8_t* row = smooth.ptr<std::uint8_t>(y);
    const std::uint8_t* dn = smooth.ptr<std::uint8_t>(y + 1);
    for (int x = 1; x < W - 1; ++x) {
      const std::uint8_t c = row[x];
      const int code = (up[x - 1] >= c) << 7 | (up[x] >= c) << 6 | (up[x + 1] >= c) << 5 | (row[x + 1] >= c) << 4 |
                       (dn[x + 1] >= c) << 3 | (dn[x] >= c) << 2 | (dn[x - 1] >= c) << 1 | (row[x - 1] >= c);
      const int bin = table[static_cast<std::size_t>(code)];
      for (std::size_t l = 0; l < grids_.size(); ++l) {
        const cv::Size& g = grids_[l];
        const int cy = std::min(g.height - 1, (y - 1) * g.height / (H - 2));
        const int cx = std::min(g.width - 1, (x - 1) * g.width / (W - 2));
        const int cell = first_cell[l] + cy * g.width + cx;
        f[static_cast<std::size_t>(cell * 59 + bin)] += 1.0f;
        ++cell_pixels[static_cast<std::size_t>(cell)];
      }
    }
  }
  for (std::size_t cell = 0; cell < cell_pixels.size(); ++cell) {
    const float n = static_cast<float>(std::max(1, cell_pixels[cell]));
    for (std::size_t b = 0; b < 59; ++b) {
      float& v = f[cell * 59 + b];
      v = std::sqrt(v / n);
    }
  }
  // Each grid gets unit length, so that every level weighs the same.
  for (std::size_t l = 0; l < grids_.size(); ++l) {
    const auto from = static_cast<std::size_t>(first_cell[l]) * 59;
    const auto len = static_cast<std::size_t>(grids_[l].width * grids_[l].height) * 59;
    double s = 0;
    for (std::size_t i = from; i < from + len; ++i) s += static_cast<double>(f[i]) * f[i];
    const float inv = s > 0 ? static_cast<float>(1.0 / std::sqrt(s)) : 0.0f;
    for (std::size_t i = from; i < from + len; ++i) f[i] *= inv;
  }
  l2_normalise(f);
  return f;
}

// --- ONNX ---------------------------------------------------------------------

struct OnnxExtractor::Impl {
  mutable cv::dnn::Net net;
  Target target;
  cv::Size input{112, 112};
  int channels = 3;
  std::string id;
};

OnnxExtractor::OnnxExtractor(const fs::path& model, Target target) : impl_(std::make_unique<Impl>()) {
  impl_->target = target;
  std::error_code ec;
  if (!fs::is_regular_file(model, ec))
    throw PeopleError("model file '" + model.string() + "' does not exist; give the path of an ONNX embedding model");
  std::ifstream in(model, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  try {
    impl_->net = cv::dnn::readNetFromONNX(model.string());
  } catch (const cv::Exception& e) {
    throw PeopleError("model file '" + model.string() + "' is not an ONNX model OpenCV DNN can read (" +
                      e.err + "); give an ONNX embedding model");
  }
  if (impl_->net.empty())
    throw PeopleError("model file '" + model.string() + "' holds no network; give an ONNX embedding model");
  impl_->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  impl_->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  // The input layout is not stated in a form OpenCV 4.6 exposes: try the
  // usual embedding inputs in turn and keep the first that runs.
  std::string last_error;
  for (const auto& [size, channels] : {std::pair{112, 3}, std::pair{112, 1}, std::pair{160, 3}, std::pair{224, 3}}) {
    impl_->input = cv::Size(size, size);
    impl_->channels = channels;
    try {
      dims_ = static_cast<int>(extract(cv::Mat(crop_size(target), CV_8UC1, cv::Scalar(128))).size());
      break;
    } catch (const cv::Exception& e) {
      last_error = e.err;
    } catch (const PeopleError& e) {
      last_error = e.what();
    }
  }
  if (dims_ == 0)
    throw PeopleError("model file '" + model.string() + "' does not run on N x 3 x 112 x 112, N x 1 x 112 x 112, " +
                      "N x 3 x 160 x 160 or N x 3 x 224 x 224 input (" + last_error + ")");
  std::ostringstream id;
  id << "onnx-" << std::hex << h << "-" << to_string(target);
  impl_->id = id.str();
}

OnnxExtractor::~OnnxExtractor() = default;

std::string OnnxExtractor::id() const { return impl_->id; }

Feature OnnxExtractor::extract(const cv::Mat& crop) const {
  check_crop(crop, impl_->target);
  cv::Mat img = crop;
  if (impl_->channels == 3) cv::cvtColor(crop, img, cv::COLOR_GRAY2BGR);
  const cv::Mat blob = cv::dnn::blobFromImage(img, 1.0 / 255.0, impl_->input, cv::Scalar(), false, false);
  impl_->net.setInput(blob);
  cv::Mat out = impl_->net.forward();
  cv::Mat flat = out.reshape(1, 1);
  flat.convertTo(flat, CV_32F);
  Feature f(flat.begin<float>(), flat.end<float>());
  if (f.empty()) throw PeopleError("the ONNX model returned an empty output");
  l2_normalise(f);
  return f;
}

std::unique_ptr<FeatureExtractor> make_extractor(const fs::path& model, Target target) {
  if (model.empty()) return std::make_unique<LbpExtractor>(target);
  return std::make_unique<OnnxExtractor>(model, target);
}

}  // namespace hestia::perception::people
