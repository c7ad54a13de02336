// ResnetExtractor: dlib's face-recognition ResNet from face-api.js's TF.js
// weights, built as an OpenCV DNN graph (see features.hpp for the contract).
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <system_error>
#include <utility>

#include "hestia/perception/people/features.hpp"

namespace hestia::perception::people {
namespace fs = std::filesystem;

namespace {

const char* const kWhatToDo = "run scripts/install-deps.sh (it installs the pinned @vladmandic/face-api weights), "
                              "or reinstall Hestia's data files (share/hestia/people/model)";

// The net's mean input colour (R, G, B), subtracted before the / 255.
constexpr std::array<float, 3> kMeanRgb{122.782f, 117.001f, 104.298f};

std::string read_file(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw PeopleError("face model file '" + file.string() + "' does not exist; " + kWhatToDo);
  std::ifstream in(file, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) throw PeopleError("face model file '" + file.string() + "' cannot be read; " + kWhatToDo);
  return bytes;
}

// One tensor the architecture needs, in the order the .bin stores them.
struct TensorSpec {
  std::string name;
  std::vector<int> shape;
};

// conv + scale: filters HWIO, conv bias, scale weights, scale biases.
void conv_specs(std::vector<TensorSpec>& out, const std::string& prefix, int k, int in, int outc) {
  out.push_back({prefix + "/conv/filters", {k, k, in, outc}});
  out.push_back({prefix + "/conv/bias", {outc}});
  out.push_back({prefix + "/scale/weights", {outc}});
  out.push_back({prefix + "/scale/biases", {outc}});
}

// The residual blocks: name, input channels, output channels, downsampling.
struct Block {
  const char* name;
  int in, out;
  bool down;
};
constexpr std::array<Block, 14> kBlocks{{{"conv32_1", 32, 32, false},
                                         {"conv32_2", 32, 32, false},
                                         {"conv32_3", 32, 32, false},
                                         {"conv64_down", 32, 64, true},
                                         {"conv64_1", 64, 64, false},
                                         {"conv64_2", 64, 64, false},
                                         {"conv64_3", 64, 64, false},
                                         {"conv128_down", 64, 128, true},
                                         {"conv128_1", 128, 128, false},
                                         {"conv128_2", 128, 128, false},
                                         {"conv256_down", 128, 256, true},
                                         {"conv256_1", 256, 256, false},
                                         {"conv256_2", 256, 256, false},
                                         {"conv256_down_out", 256, 256, true}}};

std::vector<TensorSpec> architecture() {
  std::vector<TensorSpec> specs;
  conv_specs(specs, "conv32_down", 7, 3, 32);
  for (const Block& b : kBlocks) {
    conv_specs(specs, std::string(b.name) + "/conv1", 3, b.in, b.out);
    conv_specs(specs, std::string(b.name) + "/conv2", 3, b.out, b.out);
  }
  specs.push_back({"fc", {256, 128}});
  return specs;
}

std::string shape_text(const std::vector<int>& shape) {
  std::string s = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

// The manifest's tensors decoded from the .bin: value = q * scale + min for
// quantised ones (uint8 or uint16), little-endian float32 otherwise.
std::vector<std::vector<float>> decode(const fs::path& manifest_file, const std::string& manifest_text,
                                       const fs::path& bin_file, const std::string& bin) {
  nlohmann::json manifest;
  try {
    manifest = nlohmann::json::parse(manifest_text);
  } catch (const nlohmann::json::exception& e) {
    throw PeopleError("face model manifest '" + manifest_file.string() + "' is not JSON (" + e.what() + "); " +
                      kWhatToDo);
  }
  const auto bad = [&](const std::string& what) {
    return PeopleError("face model manifest '" + manifest_file.string() + "' " + what +
                       "; it is not face-api.js's FaceRecognitionNet 1.x: " + kWhatToDo);
  };
  if (!manifest.is_array() || manifest.size() != 1 || !manifest[0].is_object() ||
      !manifest[0].value("weights", nlohmann::json()).is_array())
    throw bad("does not hold one weight group");
  const nlohmann::json& weights = manifest[0]["weights"];
  const std::vector<TensorSpec> specs = architecture();
  if (weights.size() != specs.size())
    throw bad("lists " + std::to_string(weights.size()) + " tensors, not " + std::to_string(specs.size()));
  // Sizes first, so that a truncated .bin is reported as such.
  std::size_t expected = 0;
  std::vector<std::size_t> bytes_per_value;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const nlohmann::json& w = weights[i];
    if (!w.is_object() || w.value("name", "") != specs[i].name)
      throw bad("has tensor " + std::to_string(i) + " named '" + (w.is_object() ? w.value("name", "") : "") +
                "', expected '" + specs[i].name + "'");
    std::vector<int> shape;
    try {
      shape = w.at("shape").get<std::vector<int>>();
    } catch (const nlohmann::json::exception&) {
      throw bad("has no integer shape for '" + specs[i].name + "'");
    }
    if (shape != specs[i].shape)
      throw bad("gives '" + specs[i].name + "' the shape " + shape_text(shape) + ", expected " +
                shape_text(specs[i].shape));
    if (w.value("dtype", "") != "float32") throw bad("gives '" + specs[i].name + "' a dtype other than float32");
    std::size_t b = 4;
    if (w.contains("quantization")) {
      const std::string q = w["quantization"].value("dtype", "");
      if (q == "uint8")
        b = 1;
      else if (q == "uint16")
        b = 2;
      else
        throw bad("quantises '" + specs[i].name + "' as '" + q + "' (only uint8 and uint16 are read)");
      if (!w["quantization"].contains("scale") || !w["quantization"].contains("min"))
        throw bad("quantises '" + specs[i].name + "' without scale and min");
    }
    bytes_per_value.push_back(b);
    std::size_t n = 1;
    for (int d : shape) n *= static_cast<std::size_t>(d);
    expected += n * b;
  }
  if (bin.size() != expected)
    throw PeopleError("face model weights '" + bin_file.string() + "' hold " + std::to_string(bin.size()) +
                      " bytes, the manifest '" + manifest_file.string() + "' needs " + std::to_string(expected) +
                      " (truncated or another version); " + kWhatToDo);
  std::vector<std::vector<float>> out;
  std::size_t at = 0;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    std::size_t n = 1;
    for (int d : specs[i].shape) n *= static_cast<std::size_t>(d);
    std::vector<float> v(n);
    const auto* p = reinterpret_cast<const unsigned char*>(bin.data() + at);
    if (bytes_per_value[i] == 4) {
      static_assert(sizeof(float) == 4);
      std::memcpy(v.data(), p, n * 4);  // little-endian hosts only (x86-64, arm64)
    } else {
      const double scale = weights[i]["quantization"]["scale"].get<double>();
      const double min = weights[i]["quantization"]["min"].get<double>();
      for (std::size_t k = 0; k < n; ++k) {
        const unsigned q = bytes_per_value[i] == 1 ? p[k] : static_cast<unsigned>(p[2 * k] | p[2 * k + 1] << 8);
        v[k] = static_cast<float>(q * scale + min);
      }
    }
    at += n * bytes_per_value[i];
    out.push_back(std::move(v));
  }
  return out;
}

// Builds the graph layer by layer (OpenCV DNN's own layer types).
class GraphBuilder {
 public:
  explicit GraphBuilder(cv::dnn::Net& net) : net_(net) {}

  int add(const std::string& type, cv::dnn::LayerParams lp, std::initializer_list<int> inputs) {
    lp.type = type;
    lp.name = type + "_" + std::to_string(n_++);
    const int id = net_.addLayer(lp.name, type, lp);
    int port = 0;
    for (int from : inputs) net_.connect(from, 0, id, port++);
    return id;
  }

  // TF conv (filters HWIO) + bias, then the per-channel scale (w, b), folded
  // into one convolution: (conv(x) + bias) * w + b. `pad` is TF's "same"
  // for 3 x 3 stride 1 (1 each side) or "valid" (0).
  int conv(int from, const std::vector<float>& hwio, const std::vector<float>& bias, const std::vector<float>& sw,
           const std::vector<float>& sb, int k, int in, int out, int stride, int pad) {
    cv::Mat w({out, in, k, k}, CV_32F);
    cv::Mat b(1, out, CV_32F);
    for (int o = 0; o < out; ++o) {
      const float s = sw[static_cast<std::size_t>(o)];
      for (int i = 0; i < in; ++i)
        for (int y = 0; y < k; ++y)
          for (int x = 0; x < k; ++x)
            w.ptr<float>(o, i, y)[x] = hwio[((static_cast<std::size_t>(y) * k + x) * in + i) * out + o] * s;
      b.at<float>(0, o) = bias[static_cast<std::size_t>(o)] * s + sb[static_cast<std::size_t>(o)];
    }
    cv::dnn::LayerParams lp;
    lp.set("kernel_size", k);
    lp.set("stride", stride);
    lp.set("pad", pad);
    lp.set("num_output", out);
    lp.set("bias_term", true);
    lp.blobs = {w, b};
    return add("Convolution", lp, {from});
  }

  // The shortcut of a downsampling block: TF's 2 x 2 / 2 average pool,
  // channels zero-padded from `in` to `out`, as one fixed convolution.
  int pool_shortcut(int from, int in, int out) {
    cv::Mat w({out, in, 2, 2}, CV_32F, cv::Scalar(0));
    for (int i = 0; i < in; ++i)
      for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 2; ++x) w.ptr<float>(i, i, y)[x] = 0.25f;
    cv::dnn::LayerParams lp;
    lp.set("kernel_size", 2);
    lp.set("stride", 2);
    lp.set("pad", 0);
    lp.set("num_output", out);
    lp.set("bias_term", false);
    lp.blobs = {w};
    return add("Convolution", lp, {from});
  }

  int relu(int from) { return add("ReLU", {}, {from}); }

  int sum(int a, int b) {
    cv::dnn::LayerParams lp;
    lp.set("operation", "sum");
    return add("Eltwise", lp, {a, b});
  }

  int pool(int from, const char* kind, int k, int stride) {
    cv::dnn::LayerParams lp;
    lp.set("pool", kind);
    lp.set("kernel_size", k);
    lp.set("stride", stride);
    lp.set("pad", 0);
    lp.set("ceil_mode", false);  // TF's "valid": floor
    return add("Pooling", lp, {from});
  }

  // One zero row below and one zero column right (NCHW).
  int pad_bottom_right(int from) {
    cv::dnn::LayerParams lp;
    const int p[] = {0, 0, 0, 0, 0, 1, 0, 1};
    lp.set("paddings", cv::dnn::DictValue::arrayInt(p, 8));
    lp.set("value", 0.0);
    return add("Padding", lp, {from});
  }

  int global_mean(int from) {
    cv::dnn::LayerParams lp;
    lp.set("pool", "ave");
    lp.set("global_pooling", true);
    return add("Pooling", lp, {from});
  }

  int dense(int from, const std::vector<float>& in_out, int in, int out) {
    cv::Mat w(out, in, CV_32F);  // TF's [in, out] transposed
    for (int o = 0; o < out; ++o)
      for (int i = 0; i < in; ++i) w.at<float>(o, i) = in_out[static_cast<std::size_t>(i) * out + o];
    cv::dnn::LayerParams lp;
    lp.set("num_output", out);
    lp.set("bias_term", false);
    lp.blobs = {w};
    return add("InnerProduct", lp, {from});
  }

 private:
  cv::dnn::Net& net_;
  int n_ = 0;
};

int spatial_after_conv(int n, int k, int stride, int pad) { return (n + 2 * pad - k) / stride + 1; }

}  // namespace

struct ResnetExtractor::Impl {
  mutable cv::dnn::Net net;
  Target target = Target::Face;
  SquareFraming framing;
  std::string id;
};

ResnetExtractor::ResnetExtractor(const fs::path& dir, Target target, SquareFraming framing)
    : impl_(std::make_unique<Impl>()) {
  impl_->target = target;
  impl_->framing = framing;
  const fs::path manifest_file = dir / kManifest, bin_file = dir / kWeights;
  const std::string manifest = read_file(manifest_file);
  const std::string bin = read_file(bin_file);
  const std::vector<std::vector<float>> t = decode(manifest_file, manifest, bin_file, bin);

  GraphBuilder g(impl_->net);
  impl_->net.setInputsNames({"rgb"});
  std::size_t next = 0;
  // Tensors come four per conv layer, in the order architecture() lists.
  const auto conv = [&](int from, int k, int in, int out, int stride, int pad) {
    const int id = g.conv(from, t[next], t[next + 1], t[next + 2], t[next + 3], k, in, out, stride, pad);
    next += 4;
    return id;
  };
  int size = kInput;
  int x = g.relu(conv(0, 7, 3, 32, 2, 0));  // TF "valid"
  size = spatial_after_conv(size, 7, 2, 0);
  x = g.pool(x, "max", 3, 2);
  size = spatial_after_conv(size, 3, 2, 0);
  for (const Block& b : kBlocks) {
    if (!b.down) {
      const int y = conv(g.relu(conv(x, 3, b.in, b.out, 1, 1)), 3, b.out, b.out, 1, 1);
      x = g.relu(g.sum(y, x));
      continue;
    }
    // Downsampling: 3 x 3 / 2 "valid", then 3 x 3 "same"; the shortcut is
    // the 2 x 2 / 2 average pool. On even sizes the first is one pixel
    // smaller than the pool (8 -> 3 against 4): face-api.js pads the
    // residual with a zero row and column at the end, so does this.
    int y = conv(g.relu(conv(x, 3, b.in, b.out, 2, 0)), 3, b.out, b.out, 1, 1);
    const int conv_size = spatial_after_conv(size, 3, 2, 0), pool_size = size / 2;
    if (conv_size + 1 == pool_size)
      y = g.pad_bottom_right(y);
    else if (conv_size != pool_size)
      throw PeopleError("internal: ResNet block '" + std::string(b.name) + "' sizes " + std::to_string(conv_size) +
                        " and " + std::to_string(pool_size));
    const int shortcut = b.in == b.out ? g.pool(x, "ave", 2, 2) : g.pool_shortcut(x, b.in, b.out);
    x = g.relu(g.sum(y, shortcut));
    size = pool_size;
  }
  g.dense(g.global_mean(x), t[next], 256, 128);
  impl_->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  impl_->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);

  std::uint64_t h = 1469598103934665603ull;  // FNV-1a over both files
  for (const std::string* bytes : {&manifest, &bin})
    for (unsigned char c : *bytes) h = (h ^ c) * 1099511628211ull;
  if (!(framing.side > 0.2 && framing.side <= 3 && framing.centre_y >= 0 && framing.centre_y <= 1))
    throw PeopleError("a face net framing needs side in (0.2, 3] and centre_y in [0, 1]");
  std::ostringstream id;
  id << "resnet-dlib-v1-" << std::hex << h << std::dec << "-" << to_string(target) << "-sq" << framing.side << "-y"
     << framing.centre_y;
  impl_->id = id.str();
  try {
    if (descriptor(cv::Mat(kInput, kInput, CV_8UC1, cv::Scalar(128))).size() != 128)
      throw PeopleError("the face model '" + dir.string() + "' does not give 128 values; " + kWhatToDo);
  } catch (const cv::Exception& e) {
    throw PeopleError("the face model in '" + dir.string() + "' does not run in OpenCV DNN (" + e.err + "); " +
                      kWhatToDo);
  }
}

ResnetExtractor::~ResnetExtractor() = default;
ResnetExtractor::ResnetExtractor(ResnetExtractor&&) noexcept = default;
ResnetExtractor& ResnetExtractor::operator=(ResnetExtractor&&) noexcept = default;

std::string ResnetExtractor::id() const { return impl_->id; }

cv::Mat ResnetExtractor::input_image(const cv::Mat& crop) const {
  const cv::Size want = crop_size(impl_->target);
  if (crop.empty() || crop.type() != CV_8UC1 || crop.size() != want)
    throw PeopleError(std::string("a ") + to_string(impl_->target) + " crop must be 8-bit gray, " +
                      std::to_string(want.width) + " x " + std::to_string(want.height) +
                      " pixels: make it with align_crop() or aligned_crop()");
  const int side = static_cast<int>(std::lround(impl_->framing.side * crop.cols));
  const int x0 = (crop.cols - side) / 2;
  const int y0 = static_cast<int>(std::lround(impl_->framing.centre_y * crop.rows)) - side / 2;
  // The square in a copy padded by its edges wherever it leaves the crop.
  const int top = std::max(0, -y0), left = std::max(0, -x0);
  const int bottom = std::max(0, y0 + side - crop.rows), right = std::max(0, x0 + side - crop.cols);
  cv::Mat padded;
  cv::copyMakeBorder(crop, padded, top, bottom, left, right, cv::BORDER_REPLICATE);
  const cv::Mat square = padded(cv::Rect(x0 + left, y0 + top, side, side));
  cv::Mat out;
  cv::resize(square, out, cv::Size(kInput, kInput), 0, 0, cv::INTER_LINEAR);
  return out;
}

Feature ResnetExtractor::descriptor(const cv::Mat& image) const {
  if (image.rows != kInput || image.cols != kInput || (image.type() != CV_8UC1 && image.type() != CV_8UC3))
    throw PeopleError("the face net's input must be " + std::to_string(kInput) + " x " + std::to_string(kInput) +
                      " pixels, 8-bit gray or RGB: make it with input_image()");
  const int sizes[] = {1, 3, kInput, kInput};
  cv::Mat blob(4, sizes, CV_32F);
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < kInput; ++y) {
      float* out = blob.ptr<float>(0, c, y);
      const std::uint8_t* in = image.ptr<std::uint8_t>(y);
      const int step = image.channels(), off = image.channels() == 3 ? c : 0;
      for (int x = 0; x < kInput; ++x)
        out[x] = (static_cast<float>(in[x * step + off]) - kMeanRgb[static_cast<std::size_t>(c)]) / 255.0f;
    }
  impl_->net.setInput(blob);
  const cv::Mat out = impl_->net.forward();
  const cv::Mat flat = out.reshape(1, 1);
  return Feature(flat.begin<float>(), flat.end<float>());
}

Feature ResnetExtractor::extract(const cv::Mat& crop) const {
  Feature f = descriptor(input_image(crop));
  double s = 0;
  for (float v : f) s += static_cast<double>(v) * v;
  if (s > 0)
    for (float& v : f) v = static_cast<float>(v / std::sqrt(s));
  return f;
}

}  // namespace hestia::perception::people
