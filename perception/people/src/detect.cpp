#include "hestia/perception/people/detect.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "hestia/perception/image/declared_size.hpp"

namespace hestia::perception::people {
namespace fs = std::filesystem;

const char* to_string(Target t) { return t == Target::Face ? "face" : "body"; }

cv::Size crop_size(Target t) { return t == Target::Face ? cv::Size(80, 96) : cv::Size(64, 128); }

namespace {

constexpr const char* kCascadeDir = "/usr/share/opencv4/haarcascades";

cv::CascadeClassifier load_cascade(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw PeopleError("cascade file '" + file.string() +
                      "' does not exist; install Debian's opencv-data (apt-get install opencv-data) "
                      "or set HESTIA_FACE_CASCADE to a cascade XML file");
  cv::CascadeClassifier c;
  bool ok = false;
  try {
    ok = c.load(file.string());
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok || c.empty())
    throw PeopleError("cascade file '" + file.string() +
                      "' is not an OpenCV cascade; give a Haar or LBP cascade XML file");
  return c;
}

std::vector<Box> to_boxes(const std::vector<cv::Rect>& rs) {
  std::vector<Box> out;
  for (const auto& r : rs) out.push_back({r.x, r.y, r.width, r.height});
  return out;
}

// The eye cascade, loaded once; empty when opencv-data lacks it (then faces
// are not rotated).
cv::CascadeClassifier* eye_cascade() {
  thread_local std::unique_ptr<cv::CascadeClassifier> eyes = [] {
    auto c = std::make_unique<cv::CascadeClassifier>();
    try {
      c->load(std::string(kCascadeDir) + "/haarcascade_eye.xml");
    } catch (const cv::Exception&) {
    }
    return c;
  }();
  return eyes->empty() ? nullptr : eyes.get();
}

cv::Mat finish(const cv::Mat& gray, Target t) {
  cv::Mat out;
  cv::resize(gray, out, crop_size(t), 0, 0, cv::INTER_AREA);
  cv::equalizeHist(out, out);
  return out;
}

}  // namespace

cv::Mat to_gray(const cv::Mat& image) {
  if (image.empty()) throw PeopleError("the image is empty");
  if (image.depth() != CV_8U) throw PeopleError("the image is not 8-bit; give an 8-bit gray or colour image");
  if (image.channels() == 1) return image;
  cv::Mat g;
  if (image.channels() == 3)
    cv::cvtColor(image, g, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4)
    cv::cvtColor(image, g, cv::COLOR_BGRA2GRAY);
  else
    throw PeopleError("the image has " + std::to_string(image.channels()) + " channels; give gray or colour");
  return g;
}

cv::Mat read_image(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw PeopleError("image '" + file.string() + "' does not exist");
  // Bounded before decoding: OpenCV allocates what the header declares
  // (up to 2^30 pixels, 3 GiB in colour), and a PNG of a few kilobytes can
  // declare that much (the fuzz target image).
  const std::uintmax_t bytes = fs::file_size(file, ec);
  if (ec) throw PeopleError("image '" + file.string() + "' cannot be read (" + ec.message() + ")");
  if (bytes > kMaxImageBytes)
    throw PeopleError("image '" + file.string() + "' is " + std::to_string(bytes) + " bytes; Hestia reads image files of " +
                      std::to_string(kMaxImageBytes >> 20) + " MiB at most: scale it down");
  std::vector<unsigned char> data(static_cast<std::size_t>(bytes));
  std::ifstream in(file, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(data.size())))
    throw PeopleError("image '" + file.string() + "' cannot be read; check its permissions");
  const auto size = image::declared_size(data.data(), data.size());
  if (!size)
    throw PeopleError("image '" + file.string() +
                      "' cannot be read as an image: Hestia reads PNG, JPEG, PGM/PPM and BMP files (convert it to PNG)");
  if (size->width > kMaxImageSide || size->height > kMaxImageSide || size->width * size->height > kMaxImagePixels)
    throw PeopleError("image '" + file.string() + "' is a " + size->format + " of " + std::to_string(size->width) +
                      " x " + std::to_string(size->height) + " pixels; Hestia reads images of " +
                      std::to_string(kMaxImageSide) + " pixels a side and " + std::to_string(kMaxImagePixels / 1000000) +
                      " megapixels at most: scale it down");
  if (!size->holdable())
    throw PeopleError("image '" + file.string() + "' is cut short or damaged: its " + size->format + " header declares " +
                      std::to_string(size->width) + " x " + std::to_string(size->height) + " pixels, and its " +
                      std::to_string(bytes) + " bytes hold at most " + std::to_string(size->most_pixels) +
                      "; copy or export the photo again");
  cv::Mat m;
  try {
    m = cv::imdecode(data, cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
  }
  if (m.empty())
    throw PeopleError("image '" + file.string() + "' cannot be read as an image (PGM, PNG, JPEG, ...)");
  return m;
}

// --- faces --------------------------------------------------------------------

struct FaceDetector::Impl {
  mutable cv::CascadeClassifier cascade;
  CascadeOptions options;
  std::string id;
};

fs::path FaceDetector::default_cascade() {
  if (const char* e = std::getenv("HESTIA_FACE_CASCADE"); e && *e) return e;
  return fs::path(kCascadeDir) / "haarcascade_frontalface_alt2.xml";
}

FaceDetector::FaceDetector(const fs::path& cascade, CascadeOptions options) : impl_(std::make_unique<Impl>()) {
  if (!(options.scale_factor > 1.0) || options.min_neighbours < 0)
    throw PeopleError("a cascade's scale factor must be above 1 and its neighbours at least 0");
  impl_->cascade = load_cascade(cascade);
  impl_->options = options;
  std::ostringstream id;
  id << "cascade " << fs::absolute(cascade).lexically_normal().string() << " scale " << options.scale_factor
     << " neighbours " << options.min_neighbours;
  impl_->id = id.str();
}
const std::string& FaceDetector::id() const { return impl_->id; }
FaceDetector::~FaceDetector() = default;
FaceDetector::FaceDetector(FaceDetector&&) noexcept = default;
FaceDetector& FaceDetector::operator=(FaceDetector&&) noexcept = default;

std::vector<Box> FaceDetector::detect(const cv::Mat& image, int min_size) const {
  const cv::Mat gray = to_gray(image);
  cv::Mat eq;
  cv::equalizeHist(gray, eq);
  std::vector<cv::Rect> found;
  impl_->cascade.detectMultiScale(eq, found, impl_->options.scale_factor, impl_->options.min_neighbours, 0,
                                  cv::Size(min_size, min_size));
  std::sort(found.begin(), found.end(), [](const cv::Rect& a, const cv::Rect& b) {
    return a.area() != b.area() ? a.area() > b.area() : (a.y != b.y ? a.y < b.y : a.x < b.x);
  });
  return to_boxes(found);
}

// --- bodies -------------------------------------------------------------------

struct BodyDetector::Impl {
  mutable cv::HOGDescriptor hog;
};

BodyDetector::BodyDetector() : impl_(std::make_unique<Impl>()) {
  impl_->hog.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
}
BodyDetector::~BodyDetector() = default;
BodyDetector::BodyDetector(BodyDetector&&) noexcept = default;
BodyDetector& BodyDetector::operator=(BodyDetector&&) noexcept = default;

std::vector<Box> BodyDetector::detect(const cv::Mat& image) const {
  cv::Mat gray = to_gray(image);
  // The detector's window is 64 x 128: smaller images are scaled up so that
  // a body filling the picture can still be found.
  double scale = 1.0;
  if (gray.cols < 96 || gray.rows < 160) {
    scale = std::max(96.0 / gray.cols, 160.0 / gray.rows);
    cv::Mat up;
    cv::resize(gray, up, cv::Size(), scale, scale, cv::INTER_LINEAR);
    gray = up;
  }
  std::vector<cv::Rect> found;
  std::vector<double> weights;
  impl_->hog.detectMultiScale(gray, found, weights, 0, cv::Size(8, 8), cv::Size(16, 16), 1.05, 2.0);
  std::vector<std::size_t> order(found.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return weights[a] > weights[b]; });
  std::vector<Box> out;
  const cv::Rect bounds(0, 0, image.cols, image.rows);
  for (std::size_t i : order) {
    const cv::Rect& r = found[i];
    cv::Rect s(static_cast<int>(std::lround(r.x / scale)), static_cast<int>(std::lround(r.y / scale)),
               static_cast<int>(std::lround(r.width / scale)), static_cast<int>(std::lround(r.height / scale)));
    s &= bounds;
    if (s.area() > 0) out.push_back({s.x, s.y, s.width, s.height});
  }
  return out;
}

// --- crops --------------------------------------------------------------------

cv::Mat aligned_crop(const cv::Mat& image, Target t) { return finish(to_gray(image), t); }

cv::Mat align_crop(const cv::Mat& image, const Box& box, Target t, const FaceFraming& framing) {
  const cv::Mat gray = to_gray(image);
  const cv::Rect bounds(0, 0, gray.cols, gray.rows);
  if (box.w <= 0 || box.h <= 0) throw PeopleError("the box is empty");
  if (t == Target::Body) {
    const cv::Rect r = cv::Rect(box.x, box.y, box.w, box.h) & bounds;
    if (r.area() == 0) throw PeopleError("the box lies outside the image");
    return finish(gray(r), t);
  }
  cv::Mat src = gray;
  cv::Rect face = cv::Rect(box.x, box.y, box.w, box.h) & bounds;
  if (face.area() == 0) throw PeopleError("the box lies outside the image");
  // Level the eyes when both are found in the upper half of the face.
  if (cv::CascadeClassifier* eyes = framing.level_eyes ? eye_cascade() : nullptr) {
    cv::Mat upper = gray(cv::Rect(face.x, face.y, face.width, face.height / 2));
    std::vector<cv::Rect> es;
    const int min_eye = std::max(8, face.width / 8);
    eyes->detectMultiScale(upper, es, 1.1, 3, 0, cv::Size(min_eye, min_eye));
    cv::Point2f left{-1, -1}, right{-1, -1};
    for (const auto& e : es) {
      const cv::Point2f c(face.x + e.x + e.width / 2.0f, face.y + e.y + e.height / 2.0f);
      if (c.x < face.x + face.width / 2.0f) {
        if (left.x < 0) left = c;
      } else if (right.x < 0) {
        right = c;
      }
    }
    if (left.x >= 0 && right.x >= 0) {
      const double angle = std::atan2(right.y - left.y, right.x - left.x) * 180.0 / CV_PI;
      if (std::abs(angle) > 2.0 && std::abs(angle) < 30.0) {
        const cv::Point2f mid((left.x + right.x) / 2, (left.y + right.y) / 2);
        const cv::Mat rot = cv::getRotationMatrix2D(mid, angle, 1.0);
        cv::warpAffine(gray, src, rot, gray.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
      }
    }
  }
  // The ORL framing around the cascade's box.
  const double w = face.width * framing.width, h = face.width * framing.height;
  const double cx = face.x + face.width / 2.0, cy = face.y + face.height / 2.0 + framing.down * face.height;
  cv::Rect r(static_cast<int>(std::lround(cx - w / 2)), static_cast<int>(std::lround(cy - h / 2)),
             static_cast<int>(std::lround(w)), static_cast<int>(std::lround(h)));
  r &= bounds;
  return finish(src(r), t);
}

cv::Mat photo_as_detected(const cv::Mat& photo, const FaceDetector& detector, const FaceFraming& framing, bool* found) {
  const cv::Mat g = to_gray(photo);
  cv::Mat up, padded;
  cv::resize(g, up, cv::Size(), 2.0, 2.0, cv::INTER_LINEAR);
  cv::copyMakeBorder(up, padded, up.rows / 2, up.rows / 2, up.cols / 2, up.cols / 2, cv::BORDER_REPLICATE);
  const std::vector<Box> boxes = detector.detect(padded, 40);
  if (found) *found = !boxes.empty();
  return boxes.empty() ? aligned_crop(g, Target::Face) : align_crop(padded, boxes.front(), Target::Face, framing);
}

// --- registration -------------------------------------------------------------

cv::Mat mean_face(const std::vector<cv::Mat>& crops) {
  if (crops.empty()) throw PeopleError("a mean face needs at least one aligned face crop");
  const cv::Size size = crop_size(Target::Face);
  cv::Mat sum(size, CV_32F, cv::Scalar(0)), f;
  for (const cv::Mat& c : crops) {
    if (c.type() != CV_8UC1 || c.size() != size)
      throw PeopleError("a mean face is made of aligned face crops (8-bit gray, 80 x 96): make them with aligned_crop()");
    c.convertTo(f, CV_32F);
    sum += f;
  }
  return sum / static_cast<double>(crops.size());
}

cv::Mat registered_crop(const cv::Mat& image, const Box& box, const cv::Mat& mean) {
  const cv::Size size = crop_size(Target::Face);
  if (mean.type() != CV_32FC1 || mean.size() != size)
    throw PeopleError("the registration template must be a mean face (mean_face(): 32-bit float, 80 x 96)");
  if (box.w <= 0 || box.h <= 0) throw PeopleError("the box is empty");
  const cv::Mat gray = to_gray(image);
  // Chosen on the development people's frames (docs/people.md): the ORL
  // framing of a cascade box, the search around it, the part matched.
  constexpr double kWidth = 1.22, kHeight = 1.485, kDown = -0.10, kSearch = 0.15, kBlur = 3.0;
  const cv::Rect inner(10, 12, 60, 72);
  cv::Mat tmpl;
  cv::GaussianBlur(mean(inner), tmpl, cv::Size(0, 0), kBlur);
  // Windows may reach past the image: its border is replicated.
  const int pad = std::max(gray.cols, gray.rows) / 2;
  cv::Mat big;
  cv::copyMakeBorder(gray, big, pad, pad, pad, pad, cv::BORDER_REPLICATE);
  const double cx = box.x + box.w / 2.0, cy = box.y + box.h / 2.0 + kDown * box.h;
  double best = -2;
  cv::Rect2d best_rect;
  for (double s : {0.84, 0.92, 1.0, 1.09, 1.19}) {
    const double cw = kWidth * box.w * s, ch = kHeight * box.w * s, mx = kSearch * cw, my = kSearch * ch;
    const cv::Rect region(static_cast<int>(std::lround(cx - cw / 2 - mx)) + pad,
                          static_cast<int>(std::lround(cy - ch / 2 - my)) + pad,
                          static_cast<int>(std::lround(cw + 2 * mx)), static_cast<int>(std::lround(ch + 2 * my)));
    if ((region & cv::Rect(0, 0, big.cols, big.rows)) != region || region.area() == 0) continue;
    // The region at the template's scale: a window of cw x ch becomes 80 x 96.
    cv::Mat r, rf;
    cv::resize(big(region), r,
               cv::Size(static_cast<int>(std::lround(region.width * size.width / cw)),
                        static_cast<int>(std::lround(region.height * size.height / ch))),
               0, 0, cv::INTER_AREA);
    if (r.cols < size.width || r.rows < size.height) continue;
    cv::equalizeHist(r, r);
    r.convertTo(rf, CV_32F);
    cv::GaussianBlur(rf, rf, cv::Size(0, 0), kBlur);
    cv::Mat res;
    cv::matchTemplate(rf, tmpl, res, cv::TM_CCOEFF_NORMED);
    double v = 0;
    cv::Point at;
    cv::minMaxLoc(res, nullptr, &v, nullptr, &at);
    if (v > best) {
      best = v;
      const double kx = static_cast<double>(r.cols) / region.width, ky = static_cast<double>(r.rows) / region.height;
      best_rect = cv::Rect2d(region.x - pad + (at.x - inner.x) / kx, region.y - pad + (at.y - inner.y) / ky,
                             size.width / kx, size.height / ky);
    }
  }
  // A box so large that no window fits the padded image: its ORL framing, unsearched.
  if (best < -1) return align_crop(image, box, Target::Face, {kWidth, kHeight, kDown, false});
  cv::Rect r(static_cast<int>(std::lround(best_rect.x)), static_cast<int>(std::lround(best_rect.y)),
             static_cast<int>(std::lround(best_rect.width)), static_cast<int>(std::lround(best_rect.height)));
  r &= cv::Rect(0, 0, gray.cols, gray.rows);
  if (r.area() == 0) throw PeopleError("the box lies outside the image");
  return finish(gray(r), Target::Face);
}

}  // namespace hestia::perception::people
