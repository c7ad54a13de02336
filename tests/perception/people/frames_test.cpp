// Issue #18, part 2: faces in whole camera frames. Every ORL image is
// composited into a real 640 x 480 indoor picture, the colour image of one
// of the two coloured PCL clouds in ../shared/data/pcl (tabletop scenes:
// table_scene_mug_stereo_textured.pcd, milk_cartoon_all_small_clorox.pcd,
// BSD licence), at a face width of 40-120 px (0.7-2 m at a 525 px focal
// length), a random position, gain, offset and blur, through a feathered
// elliptical mask (the ORL crop's own background does not show). People are
// enrolled from aligned crops (images 1-5, as a caretaker would from a
// photo); images 6-10 and the strangers are identified through the face
// detector on the whole frame. The same draws as the household protocol
// (cohort 10 of the others), so the --aligned figures of the same split are
// printed beside. Everything is seeded: every run composes the same frames.
#include <gtest/gtest.h>

#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "hestia/perception/people/detect.hpp"
#include "hestia/perception/people/features.hpp"
#include "hestia/perception/people/recognizer.hpp"
#include "face_model.hpp"
#include "orl.hpp"

namespace {

namespace fs = std::filesystem;
namespace pp = hestia::perception::people;
using hestia::testing::orl_image;
using hestia::testing::orl_name;

fs::path pcl_dir() { return hestia::testing::orl_root().parent_path() / "pcl"; }

// The colour image of an organized PCL cloud (one pixel per point).
cv::Mat render(const fs::path& pcd) {
  pcl::PointCloud<pcl::PointXYZRGBA> cloud;
  if (pcl::io::loadPCDFile(pcd.string(), cloud) != 0 || cloud.height <= 1) return {};
  cv::Mat img(static_cast<int>(cloud.height), static_cast<int>(cloud.width), CV_8UC3);
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) {
      const auto& p = cloud.at(u, v);
      img.at<cv::Vec3b>(v, u) = {p.b, p.g, p.r};
    }
  return img;
}

const std::vector<cv::Mat>& backgrounds() {
  static const std::vector<cv::Mat> bg = [] {
    std::vector<cv::Mat> v;
    for (const char* f : {"table_scene_mug_stereo_textured.pcd", "milk_cartoon_all_small_clorox.pcd"}) {
      cv::Mat m = render(pcl_dir() / f);
      if (!m.empty()) v.push_back(m);
    }
    return v;
  }();
  return bg;
}

// The ORL face (cheek to cheek) is about 0.65 of the crop's width.
constexpr double kFaceShare = 0.65;

struct Frame {
  cv::Mat image;
  cv::Rect crop;     // where the scaled ORL crop was put
  int face_width;    // pixels
};

Frame compose(int s, int i) {
  std::mt19937 rng(static_cast<unsigned>(1000 * s + i));
  auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  Frame f;
  const auto& bgs = backgrounds();
  f.image = bgs[static_cast<std::size_t>(s + i) % bgs.size()].clone();
  if (uniform(0, 1) < 0.5) cv::flip(f.image, f.image, 1);
  f.face_width = static_cast<int>(std::lround(uniform(40, 120)));
  const double scale = f.face_width / (kFaceShare * 92.0);
  cv::Mat face = pp::to_gray(pp::read_image(orl_image(s, i))), big;
  cv::resize(face, big, cv::Size(), scale, scale, cv::INTER_LINEAR);
  big.convertTo(big, CV_32F, uniform(0.6, 1.3), uniform(-30, 30));
  const int x = static_cast<int>(uniform(0, f.image.cols - big.cols)), y = static_cast<int>(uniform(0, f.image.rows - big.rows));
  f.crop = cv::Rect(x, y, big.cols, big.rows);
  // A feathered ellipse over hair, face and chin.
  cv::Mat mask(big.size(), CV_32F, cv::Scalar(0));
  cv::ellipse(mask, cv::Point(big.cols / 2, big.rows / 2), cv::Size(big.cols * 46 / 100, big.rows * 49 / 100), 0, 0,
              360, cv::Scalar(1), cv::FILLED);
  cv::GaussianBlur(mask, mask, cv::Size(0, 0), std::max(1.0, 0.06 * big.cols));
  cv::Mat roi = f.image(f.crop);
  for (int v = 0; v < big.rows; ++v)
    for (int u = 0; u < big.cols; ++u) {
      const float a = mask.at<float>(v, u), g = std::clamp(big.at<float>(v, u), 0.0f, 255.0f);
      cv::Vec3b& px = roi.at<cv::Vec3b>(v, u);
      for (int c = 0; c < 3; ++c) px[c] = cv::saturate_cast<uchar>(a * g + (1 - a) * px[c]);
    }
  const double sigma = uniform(0, 1.5);
  if (sigma > 0.3) cv::GaussianBlur(f.image, f.image, cv::Size(0, 0), sigma);
  return f;
}

struct Detected {
  bool found = false;           // a box on the pasted face
  pp::Feature face;             // its features (when found)
  std::vector<pp::Feature> others;  // boxes elsewhere (false detections)
};

const cv::Mat& shipped_mean_face();

// A box is on the face when its centre is inside the pasted crop and its
// width is within a factor 2 of the face's.
// `registered`: crops registered to the shipped cohort's mean face
// (registered_crop, what `hestia people` does), else the fixed framing.
Detected detect(const Frame& f, const std::vector<pp::Box>& boxes, const pp::FeatureExtractor& ex, bool registered = false,
                const pp::FaceFraming& framing = {}) {
  Detected d;
  for (const pp::Box& b : boxes) {
    const cv::Point c(b.x + b.w / 2, b.y + b.h / 2);
    const bool on = f.crop.contains(c) && b.w >= f.face_width / 2 && b.w <= f.face_width * 2;
    pp::Feature feat = ex.extract(registered ? pp::registered_crop(f.image, b, shipped_mean_face())
                                             : pp::align_crop(f.image, b, pp::Target::Face, framing));
    if (on && !d.found) {
      d.found = true;
      d.face = std::move(feat);
    } else if (!on) {
      d.others.push_back(std::move(feat));
    }
  }
  return d;
}

bool data_present() {
  return hestia::testing::orl_present() && fs::exists(pcl_dir() / "table_scene_mug_stereo_textured.pcd") &&
         fs::exists(pp::FaceDetector::default_cascade());
}

std::vector<int> shuffled_draw(int household, int d, std::vector<int>* cohort, std::vector<int>* strangers) {
  // The household protocol's draws (household_test.cpp): seed 200 + h.
  std::vector<int> pool(20);
  std::iota(pool.begin(), pool.end(), 1);
  std::mt19937 rng(200u + static_cast<unsigned>(household));
  for (int k = 0; k <= d; ++k) std::shuffle(pool.begin(), pool.end(), rng);
  cohort->assign(pool.begin() + household, pool.begin() + household + 10);
  strangers->assign(pool.begin() + household + 10, pool.end());
  return {pool.begin(), pool.begin() + household};
}

// The framing of a detected face, chosen on s01-s10's frames only: the
// framing whose crops' features come nearest those of the aligned ORL
// crops of the same images (no identity, no stranger involved).
TEST(Frames, FramingSweepOnTheDevelopmentPeople) {
  if (!data_present()) GTEST_SKIP() << "ORL faces, the PCL clouds or opencv-data absent";
  const pp::LbpExtractor ex;
  const pp::FaceDetector det;
  std::vector<std::pair<Frame, pp::Feature>> frames;
  std::vector<pp::Box> boxes;
  for (int s = 1; s <= 10; ++s)
    for (int i = 1; i <= 10; ++i) {
      Frame f = compose(s, i);
      for (const pp::Box& b : det.detect(f.image)) {
        const cv::Point c(b.x + b.w / 2, b.y + b.h / 2);
        if (f.crop.contains(c) && b.w >= f.face_width / 2 && b.w <= f.face_width * 2) {
          boxes.push_back(b);
          frames.emplace_back(std::move(f),
                              ex.extract(pp::aligned_crop(pp::read_image(orl_image(s, i)), pp::Target::Face)));
          break;
        }
      }
    }
  for (double w : {0.9, 1.0, 1.1, 1.2, 1.3, 1.4})
    for (double hr : {1.22, 1.3})
      for (double down : {-0.08, 0.0, 0.08}) {
        double sum = 0;
        for (std::size_t k = 0; k < frames.size(); ++k) {
          const pp::Feature g = ex.extract(pp::align_crop(frames[k].first.image, boxes[k], pp::Target::Face,
                                                          {w, w * hr, down}));
          double d = 0;
          for (std::size_t j = 0; j < g.size(); ++j) d += (g[j] - frames[k].second[j]) * (g[j] - frames[k].second[j]);
          sum += std::sqrt(d);
        }
        std::printf("framing width %.2f height %.2f down %.2f: mean distance to the aligned crop %.4f (%zu faces)\n", w,
                    w * hr, down, sum / static_cast<double>(frames.size()), frames.size());
      }
}

// An enrolment photo's features through the detector (photo_as_detected);
// `found` counts the photos where it found a face.
pp::Feature through_detector(const cv::Mat& photo, const pp::FaceDetector& det, const pp::FeatureExtractor& ex,
                             int* found = nullptr, const pp::FaceFraming& framing = {}) {
  bool one = false;
  const cv::Mat crop = pp::photo_as_detected(photo, det, framing, &one);
  if (found) *found += one;
  return ex.extract(crop);
}

TEST(Frames, DetectionThenIdentificationOnCompositedRooms) {
  if (!data_present()) GTEST_SKIP() << "ORL faces, the PCL clouds or opencv-data absent";
  ASSERT_EQ(backgrounds().size(), 2u);
  const pp::LbpExtractor ex;
  const pp::FaceDetector det;
  std::map<std::pair<int, int>, Detected> fixed;
  std::map<std::pair<int, int>, pp::Feature> aligned, through;
  int found = 0, frames = 0, photos_found = 0;
  for (int s = 1; s <= 20; ++s)
    for (int i = 1; i <= 10; ++i) {
      aligned[{s, i}] = ex.extract(pp::aligned_crop(pp::read_image(orl_image(s, i)), pp::Target::Face));
      through[{s, i}] = through_detector(pp::read_image(orl_image(s, i)), det, ex, &photos_found);
      const Frame f = compose(s, i);
      const std::vector<pp::Box> boxes = det.detect(f.image);
      fixed[{s, i}] = detect(f, boxes, ex);
      found += fixed[{s, i}].found;
      ++frames;
    }
  const double detection = 100.0 * found / frames;
  std::printf("frames: %d of %d faces detected (%.1f %%); enrolment photos: a face in %d\n", found, frames, detection,
              photos_found);
  // 0: enrolled from the aligned crops (the default); 2: enrolment and
  // cohort photos through the detector (photo_as_detected; its "--aligned"
  // figures are then the held-out photos through the detector too). Mode 1,
  // the frames registered to the mean face, was measured once and left out
  // for the test's time (docs/people.md).
  std::map<std::pair<int, int>, double> named_by, rejected_by;
  for (int mode : {0, 2})
  for (int h : {1, 5}) {
    const auto& seen = fixed;
    const auto& photo = mode == 2 ? through : aligned;
    double named = 0, rejected = 0, named_aligned = 0, rejected_aligned = 0, named_detected = 0;
    int draws = 0;
    for (int d = 0; d < 10; ++d) {
      std::vector<int> cohort_people, strangers;
      const auto household = shuffled_draw(h, d, &cohort_people, &strangers);
      pp::Recognizer r;
      std::map<std::string, std::vector<pp::Feature>> cohort;
      for (int s : cohort_people)
        for (int i = 1; i <= 10; ++i) cohort[orl_name(s)].push_back(photo.at({s, i}));
      r.set_cohort(cohort);
      for (int s : household) {
        std::vector<pp::Feature> t;
        for (int i = 1; i <= 5; ++i) t.push_back(photo.at({s, i}));
        r.add(orl_name(s), t);
      }
      int k = 0, ka = 0, kd = 0, detected = 0, total = 0, u = 0, ua = 0, strangers_total = 0;
      for (int s : household)
        for (int i = 6; i <= 10; ++i) {
          ++total;
          const auto ida = r.identify(photo.at({s, i}));
          ka += ida.known && *ida.person == orl_name(s);
          const Detected& dt = seen.at({s, i});
          if (!dt.found) continue;
          ++detected;
          const auto id = r.identify(dt.face);
          k += id.known && *id.person == orl_name(s);
        }
      kd = detected;
      for (int s : strangers)
        for (int i = 1; i <= 10; ++i) {
          ++strangers_total;
          ua += !r.identify(photo.at({s, i})).known;
          const Detected& dt = seen.at({s, i});
          bool any = dt.found && r.identify(dt.face).known;
          for (const auto& o : dt.others) any = any || r.identify(o).known;
          u += !any;
        }
      named += 100.0 * k / total / 10;
      named_detected += kd ? 100.0 * k / kd / 10 : 0;
      named_aligned += 100.0 * ka / total / 10;
      rejected += 100.0 * u / strangers_total / 10;
      rejected_aligned += 100.0 * ua / strangers_total / 10;
      ++draws;
    }
    std::printf("frames, %s, %d people enrolled, %d draws: named %.1f %% of held-out frames (%.1f %% of those "
                "detected; --aligned %.1f %%), strangers' frames with no one named %.1f %% (--aligned %.1f %%)\n",
                mode == 0 ? "fixed framing" : (mode == 1 ? "registered to the mean face" : "enrolled through the detector"), h, draws, named, named_detected, named_aligned,
                rejected, rejected_aligned);
    named_by[{mode, h}] = named;
    rejected_by[{mode, h}] = rejected;
  }
  // Measured 2026-12-17 with haarcascade_frontalface_alt2 (the default
  // now): 198 of 200 detected (99 %); named 32.0 % (1 person) and 22.8 %
  // (5 people) of the held-out frames against 100 % and 89.2 % --aligned;
  // strangers' frames with no one named 99.1 % and 99.0 %. (With
  // frontalface_default: 95 %, 32.0 %, 17.2 %, 98.0 %, 99.4 %.) Far from
  // the "within 5 points" (docs/people.md). Registered to the mean
  // face (not adopted): 32.0 % and 12.4 % named, 99.7 % and 99.8 % of
  // strangers' frames with no one named. Enrolment and cohort through the
  // detector: 52.0 % and 35.2 % named (--aligned, the photos through the
  // detector, 92.0 % and 81.2 %), strangers' frames 98.9 % and 99.6 %.
  EXPECT_GE(detection, 96.0);
  const double fixed1 = named_by[{0, 1}], fixed5 = named_by[{0, 5}];
  const double through1 = named_by[{2, 1}], through5 = named_by[{2, 5}];
  EXPECT_GE(fixed1, 28.0);
  EXPECT_GE(fixed5, 19.0);
  EXPECT_GE(through1, 48.0);
  EXPECT_GE(through5, 31.0);
  EXPECT_GT(through1, fixed1 + 10);
  EXPECT_GT(through5, fixed5 + 8);
  for (int mode : {0, 2})
    for (int h : {1, 5}) {
      const double r = rejected_by[{mode, h}];
      EXPECT_GE(r, 96.0) << mode << " " << h;
    }
}

// The face-embedding network (ResnetExtractor, issue #18) on the same
// frames and test draws, with the household protocol's decision for it
// (cluster-ratio, cohort_far 0.01), the detected box cut with the default
// framing. (The ORL crop's own framing, 1.22 x 1.485 box widths, 10 % up,
// is as near the photos on s01-s10's frames, 0.286 against 0.287, and was
// measured once on these draws: 82.0 / 76.8 % named; docs/people.md.)
TEST(Frames, ResnetDetectionThenIdentificationOnCompositedRooms) {
  if (!data_present()) GTEST_SKIP() << "ORL faces, the PCL clouds or opencv-data absent";
  HESTIA_REQUIRE_FACE_MODEL();
  ASSERT_EQ(backgrounds().size(), 2u);
  const pp::ResnetExtractor ex(hestia::testing::face_model_dir());
  const pp::FaceDetector det;
  const std::pair<const char*, pp::FaceFraming> framings[] = {{"default framing", pp::FaceFraming{}}};
  constexpr int kFramings = 1;
  std::map<std::tuple<int, int, int>, Detected> seen;
  std::map<std::tuple<int, int, int>, pp::Feature> through;
  std::map<std::pair<int, int>, pp::Feature> aligned;
  int found[kFramings] = {0};
  double dev_distance[kFramings] = {0};
  int dev_faces[kFramings] = {0};
  for (int s = 1; s <= 20; ++s)
    for (int i = 1; i <= 10; ++i) {
      const cv::Mat photo = pp::read_image(orl_image(s, i));
      aligned[{s, i}] = ex.extract(pp::aligned_crop(photo, pp::Target::Face));
      const Frame f = compose(s, i);
      const std::vector<pp::Box> boxes = det.detect(f.image);
      for (int k = 0; k < kFramings; ++k) {
        through[{k, s, i}] = through_detector(photo, det, ex, nullptr, framings[k].second);
        const Detected d = detect(f, boxes, ex, false, framings[k].second);
        found[k] += d.found;
        if (d.found && s <= 10) {
          double dist = 0;
          for (std::size_t j = 0; j < d.face.size(); ++j)
            dist += (d.face[j] - aligned[{s, i}][j]) * (d.face[j] - aligned[{s, i}][j]);
          dev_distance[k] += std::sqrt(dist);
          ++dev_faces[k];
        }
        seen[{k, s, i}] = d;
      }
    }
  for (int k = 0; k < kFramings; ++k)
    std::printf("resnet frames, %s: %d of 200 faces detected; s01-s10: frame crop to its photo's aligned crop %.4f "
                "(%d faces)\n",
                framings[k].first, found[k], dev_distance[k] / std::max(1, dev_faces[k]), dev_faces[k]);
  pp::RecognizerOptions o;
  o.c1 = pp::OutlierMethod::ClusterRatio;
  // named / rejected by (framing, enrolment through the detector, household size);
  // mode 3 is mode 2 at cohort_far 0.005, what `hestia people` does since
  // the sixth pass (docs/people.md, "Every photo through the detector").
  std::map<std::tuple<int, int, int>, std::pair<double, double>> figures;
  for (int k = 0; k < kFramings; ++k)
    for (int mode : {0, 2, 3})
      for (int h : {1, 5}) {
        o.cohort_far = mode == 3 ? 0.005 : 0.01;
        double named = 0, rejected = 0, named_aligned = 0, rejected_aligned = 0;
        for (int d = 0; d < 10; ++d) {
          std::vector<int> cohort_people, strangers;
          const auto household = shuffled_draw(h, d, &cohort_people, &strangers);
          const auto photo = [&](int s, int i) -> const pp::Feature& {
            return mode >= 2 ? through.at({k, s, i}) : aligned.at({s, i});
          };
          pp::Recognizer r(o);
          std::map<std::string, std::vector<pp::Feature>> cohort;
          for (int s : cohort_people)
            for (int i = 1; i <= 10; ++i) cohort[orl_name(s)].push_back(photo(s, i));
          r.set_cohort(cohort);
          for (int s : household) {
            std::vector<pp::Feature> t;
            for (int i = 1; i <= 5; ++i) t.push_back(photo(s, i));
            r.add(orl_name(s), t);
          }
          int kn = 0, ka = 0, total = 0, u = 0, ua = 0, strangers_total = 0;
          for (int s : household)
            for (int i = 6; i <= 10; ++i) {
              ++total;
              const auto ida = r.identify(photo(s, i));
              ka += ida.known && *ida.person == orl_name(s);
              const Detected& dt = seen.at({k, s, i});
              if (!dt.found) continue;
              const auto id = r.identify(dt.face);
              kn += id.known && *id.person == orl_name(s);
            }
          for (int s : strangers)
            for (int i = 1; i <= 10; ++i) {
              ++strangers_total;
              ua += !r.identify(photo(s, i)).known;
              const Detected& dt = seen.at({k, s, i});
              bool any = dt.found && r.identify(dt.face).known;
              for (const auto& other : dt.others) any = any || r.identify(other).known;
              u += !any;
            }
          named += 100.0 * kn / total / 10;
          named_aligned += 100.0 * ka / total / 10;
          rejected += 100.0 * u / strangers_total / 10;
          rejected_aligned += 100.0 * ua / strangers_total / 10;
        }
        std::printf("resnet frames, %s, %s, cohort_far %.3g, %d people enrolled, 10 draws: named %.1f %% of held-out "
                    "frames (--aligned %.1f %%), strangers' frames with no one named %.1f %% (--aligned %.1f %%)\n",
                    framings[k].first, mode == 0 ? "enrolled from the aligned crops" : "enrolled through the detector",
                    o.cohort_far, h, named, named_aligned, rejected, rejected_aligned);
        figures[{k, mode, h}] = {named, rejected};
      }
  // Measured 2026-12-24: 198 of 200 detected; enrolled from the aligned
  // crops, named 96.0 % (1 person) and 90.0 % (5 people) of the held-out
  // frames against 100 % and 92.4 % --aligned (LBP: 32.0 / 22.8 % against
  // 100 / 89.2 %), strangers' frames with no one named 95.1 / 98.2 %;
  // enrolment and cohort through the detector, 100 / 96.4 % named, 97.1 /
  // 95.4 % of strangers' frames; at cohort_far 0.005 (2026-12-25, what
  // `hestia people` does), 100 / 96.0 % named against 100 / 98.8 % of the
  // photos through the detector, 97.3 / 96.0 % of strangers' frames.
  const auto fig = [&](int mode, int h) { return figures.at({0, mode, h}); };
  EXPECT_GE(found[0], 192);
  EXPECT_GE(fig(0, 1).first, 92.0);
  EXPECT_GE(fig(0, 5).first, 87.0);
  EXPECT_GE(fig(2, 1).first, 96.0);
  EXPECT_GE(fig(2, 5).first, 93.0);
  EXPECT_GE(fig(3, 1).first, 99.0);
  EXPECT_GE(fig(3, 5).first, 95.0);
  for (int mode : {0, 2, 3})
    for (int h : {1, 5}) EXPECT_GE(fig(mode, h).second, 93.0) << mode << " " << h;
}

// --body: OpenCV's HOG people detector on the same frames. There is no
// licensed picture of a whole person here (person.pcd has no colour), so
// the figure is its false detections: bodies found in frames that hold
// none (a tabletop with a pasted face).
TEST(Frames, BodyDetectorOnFramesWithoutBodies) {
  if (!data_present()) GTEST_SKIP() << "ORL faces, the PCL clouds or opencv-data absent";
  const pp::BodyDetector bodies;
  int with_body = 0, frames = 0;
  for (int s = 1; s <= 20; s += 2)
    for (int i = 1; i <= 10; i += 3) {
      with_body += !bodies.detect(compose(s, i).image).empty();
      ++frames;
    }
  for (const cv::Mat& bg : backgrounds()) {
    with_body += !bodies.detect(bg).empty();
    ++frames;
  }
  std::printf("--body: a body found in %d of %d frames that hold none\n", with_body, frames);
  // Measured 2026-12-17: 5 of 42 (12 %).
  EXPECT_EQ(frames, 42);
  EXPECT_LE(with_body, 8);
}

}  // namespace

namespace {

double distance(const pp::Feature& a, const pp::Feature& b) {
  double d = 0;
  for (std::size_t j = 0; j < a.size(); ++j) d += (a[j] - b[j]) * (a[j] - b[j]);
  return std::sqrt(d);
}

// A gray image shifted by (dx, dy) of its size and scaled by z about its
// centre, the border replicated: the jitter of a detector's box.
cv::Mat jitter(const cv::Mat& g, double dx, double dy, double z) {
  cv::Mat m = cv::getRotationMatrix2D(cv::Point2f(g.cols / 2.0f, g.rows / 2.0f), 0, z), out;
  m.at<double>(0, 2) += dx * g.cols;
  m.at<double>(1, 2) += dy * g.rows;
  cv::warpAffine(g, out, m, g.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

// Issue #18, part 2, on s01-s10 only (the development people): where the
// gap between whole frames and --aligned comes from, and what was tried.
// (1) The face detector on the ORL crops themselves gives the mean box in
// an ORL crop, hence the framing that would reproduce the enrolled crop;
// (2) how far LBP features move under resampling and a 3 % shift; (3) the
// development draws (household 1 or 3 of s01-s10, cohort 5 of the others,
// the rest strangers) identified on frames with each variant. Prints the
// figures of docs/people.md ("Why identification after detection fails").
TEST(Frames, WhereTheGapComesFromOnTheDevelopmentPeople) {
  if (!data_present()) GTEST_SKIP() << "ORL faces, the PCL clouds or opencv-data absent";
  const pp::LbpExtractor ex;
  const pp::FaceDetector det;
  // (1) The detector on the ORL crops, at 1, 2 and 3 times their size.
  double cx = 0, cy = 0, bw = 0, bh = 0;
  int found = 0, tried = 0;
  for (int s = 1; s <= 10; ++s)
    for (int i = 1; i <= 10; ++i) {
      const cv::Mat g = pp::to_gray(pp::read_image(orl_image(s, i)));
      for (double scale : {1.0, 2.0, 3.0}) {
        cv::Mat up;
        cv::resize(g, up, cv::Size(), scale, scale, cv::INTER_LINEAR);
        ++tried;
        const auto boxes = det.detect(up, 20);
        if (boxes.empty()) continue;
        const pp::Box& b = boxes.front();
        cx += (b.x + b.w / 2.0) / up.cols;
        cy += (b.y + b.h / 2.0) / up.rows;
        bw += static_cast<double>(b.w) / up.cols;
        bh += static_cast<double>(b.h) / up.rows;
        ++found;
      }
    }
  cx /= found, cy /= found, bw /= found, bh /= found;
  // The ORL crop around that box: 1 / bw box widths wide, 112 / (92 bw) tall,
  // its centre (0.5 - cy) of the crop's height from the box's centre.
  const pp::FaceFraming learned{1.0 / bw, 112.0 / (92.0 * bw), (0.5 - cy) / bh};
  std::printf("detector on the ORL crops: %d of %d found; box centre (%.3f, %.3f), size %.3f x %.3f of the crop; "
              "the crop is %.3f x %.3f box widths, centred %.3f box heights down\n",
              found, tried, cx, cy, bw, bh, learned.width, learned.height, learned.down);
  EXPECT_GE(found, tried * 8 / 10);
  // (2) Sensitivity of the features.
  for (double w : {40.0, 80.0, 120.0}) {
    double resampled = 0, shifted = 0;
    for (int s = 1; s <= 10; ++s)
      for (int i = 1; i <= 10; ++i) {
        const cv::Mat g = pp::to_gray(pp::read_image(orl_image(s, i)));
        cv::Mat up;
        cv::resize(g, up, cv::Size(), w / (kFaceShare * 92), w / (kFaceShare * 92), cv::INTER_LINEAR);
        const auto a = ex.extract(pp::aligned_crop(g, pp::Target::Face));
        resampled += distance(a, ex.extract(pp::aligned_crop(up, pp::Target::Face))) / 100;
        shifted += distance(a, ex.extract(pp::aligned_crop(jitter(up, 0.03, 0.03, 1.0), pp::Target::Face))) / 100;
      }
    std::printf("an ORL crop scaled to a %.0f px face and back: mean distance %.3f to itself; shifted 3 %% right and "
                "down: %.3f\n", w, resampled, shifted);
  }
  // (3) The development draws on frames.
  struct Seen {
    Frame f;
    std::vector<pp::Box> boxes;
    int on = -1;  // the box on the face
  };
  std::map<std::pair<int, int>, Seen> seen;
  for (int s = 1; s <= 10; ++s)
    for (int i = 1; i <= 10; ++i) {
      Seen x{compose(s, i), {}, -1};
      x.boxes = det.detect(x.f.image);
      for (std::size_t k = 0; k < x.boxes.size() && x.on < 0; ++k) {
        const pp::Box& b = x.boxes[k];
        if (x.f.crop.contains(cv::Point(b.x + b.w / 2, b.y + b.h / 2)) && b.w >= x.f.face_width / 2 &&
            b.w <= x.f.face_width * 2)
          x.on = static_cast<int>(k);
      }
      seen[{s, i}] = std::move(x);
    }
  struct Variant {
    const char* what;
    pp::FaceFraming framing;
    double jitter = 0;  // enrolment and cohort images jittered by +-this
    bool cut = false;   // the aligned crops cut to the same framing around the mean box
  };
  const std::vector<Variant> variants{
      {"framing chosen before (1.0 x 1.22, 8 % up)", {}},
      {"framing of issue #8 (1.1 x 1.34, 8 % down)", {1.1, 1.34, 0.08}},
      {"framing learned from the detector on ORL crops", learned},
      {"framing 0.9 x 1.1, 8 % up", {0.9, 1.1, -0.08}},
      {"framing chosen before, eyes not levelled", {1.0, 1.22, -0.08, false}},
      {"framing chosen before, enrolment and cohort jittered +-5 %", {}, 0.05},
      {"inner face (0.8 x 1.0) on frames and aligned crops alike", {0.8, 1.0, 0.0}, 0, true},
  };
  double first_named = 0;
  for (const Variant& v : variants) {
    std::map<std::pair<int, int>, std::vector<pp::Feature>> photo, frame;  // photo[0]: the aligned crop
    for (auto& [k, x] : seen) {
      const cv::Mat g = pp::to_gray(pp::read_image(orl_image(k.first, k.second)));
      cv::Mat crop = g;
      if (v.cut) {
        const double b = bw * g.cols, w = v.framing.width * b, h = v.framing.height * b;
        const cv::Rect r = cv::Rect(static_cast<int>(std::lround(cx * g.cols - w / 2)),
                                    static_cast<int>(std::lround(cy * g.rows + v.framing.down * b - h / 2)),
                                    static_cast<int>(std::lround(w)), static_cast<int>(std::lround(h))) &
                           cv::Rect(0, 0, g.cols, g.rows);
        crop = g(r);
      }
      photo[k].push_back(ex.extract(pp::aligned_crop(crop, pp::Target::Face)));
      if (v.jitter > 0)
        for (auto [dx, dy, z] : std::vector<std::tuple<double, double, double>>{
                 {v.jitter, 0, 1}, {-v.jitter, 0, 1}, {0, v.jitter, 1}, {0, -v.jitter, 1}, {0, 0, 1 + v.jitter}, {0, 0, 1 - v.jitter}})
          photo[k].push_back(ex.extract(pp::aligned_crop(jitter(crop, dx, dy, z), pp::Target::Face)));
      for (const pp::Box& b : x.boxes) frame[k].push_back(ex.extract(pp::align_crop(x.f.image, b, pp::Target::Face, v.framing)));
    }
    for (int h : {1, 3}) {
      std::vector<int> pool(10);
      std::iota(pool.begin(), pool.end(), 1);
      std::mt19937 rng(100u + static_cast<unsigned>(h));  // household_test.cpp's development draws
      double named = 0, named_aligned = 0, rejected = 0, distance_sum = 0;
      int distances = 0;
      for (int d = 0; d < 10; ++d) {
        std::shuffle(pool.begin(), pool.end(), rng);
        pp::Recognizer r;
        std::map<std::string, std::vector<pp::Feature>> cohort;
        for (int q = h; q < h + 5; ++q)
          for (int i = 1; i <= 10; ++i) {
            const auto& fs = photo[{pool[q], i}];
            cohort[orl_name(pool[q])].insert(cohort[orl_name(pool[q])].end(), fs.begin(), fs.end());
          }
        r.set_cohort(cohort);
        for (int q = 0; q < h; ++q) {
          std::vector<pp::Feature> t;
          for (int i = 1; i <= 5; ++i) t.insert(t.end(), photo[{pool[q], i}].begin(), photo[{pool[q], i}].end());
          r.add(orl_name(pool[q]), t);
        }
        int k = 0, ka = 0, total = 0, u = 0, strangers = 0;
        for (int q = 0; q < h; ++q)
          for (int i = 6; i <= 10; ++i) {
            ++total;
            const auto ida = r.identify(photo[{pool[q], i}][0]);
            ka += ida.known && *ida.person == orl_name(pool[q]);
            const Seen& x = seen[{pool[q], i}];
            if (x.on < 0) continue;
            const pp::Feature& f = frame[{pool[q], i}][static_cast<std::size_t>(x.on)];
            distance_sum += distance(f, photo[{pool[q], i}][0]);
            ++distances;
            const auto id = r.identify(f);
            k += id.known && *id.person == orl_name(pool[q]);
          }
        for (int q = h + 5; q < 10; ++q)
          for (int i = 1; i <= 10; ++i) {
            ++strangers;
            bool any = false;
            for (const auto& f : frame[{pool[q], i}]) any = any || r.identify(f).known;
            u += !any;
          }
        named += 100.0 * k / total / 10;
        named_aligned += 100.0 * ka / total / 10;
        rejected += 100.0 * u / strangers / 10;
      }
      if (&v == &variants.front() && h == 1) first_named = named;
      std::printf("development, %d enrolled, %s: frames named %.1f %% (--aligned %.1f %%), strangers' frames with no one "
                  "named %.1f %%; a frame's crop is %.3f from its own photo's\n",
                  h, v.what, named, named_aligned, rejected, distance_sum / distances);
    }
  }
  // Measured 2026-12-17: 36 % named (1 person) with the framing chosen before.
  EXPECT_GE(first_named, 30.0);
}

}  // namespace

namespace {

struct DevelopmentFigures {
  double named = 0, rejected = 0;  // means over the draws, per cent
};

// household_test's development draws on s01-s10's frames: household `h`,
// cohort 5 of the others, the rest strangers; enrolled (images 1-5) and
// cohort from the aligned photos' features `photo`; held-out images 6-10
// named through the box on the face, strangers' frames with no one named
// by any box. `seen`: each frame's detections.
DevelopmentFigures development_draws(int h, const std::map<std::pair<int, int>, pp::Feature>& photo,
                                     const std::map<std::pair<int, int>, Detected>& seen) {
  std::vector<int> pool(10);
  std::iota(pool.begin(), pool.end(), 1);
  std::mt19937 rng(100u + static_cast<unsigned>(h));  // household_test.cpp's development draws
  DevelopmentFigures out;
  for (int d = 0; d < 10; ++d) {
    std::shuffle(pool.begin(), pool.end(), rng);
    pp::Recognizer r;
    std::map<std::string, std::vector<pp::Feature>> cohort;
    for (int q = h; q < h + 5; ++q)
      for (int i = 1; i <= 10; ++i) cohort[orl_name(pool[q])].push_back(photo.at({pool[q], i}));
    r.set_cohort(cohort);
    for (int q = 0; q < h; ++q) {
      std::vector<pp::Feature> t;
      for (int i = 1; i <= 5; ++i) t.push_back(photo.at({pool[q], i}));
      r.add(orl_name(pool[q]), t);
    }
    int k = 0, total = 0, u = 0, st = 0;
    for (int q = 0; q < h; ++q)
      for (int i = 6; i <= 10; ++i) {
        ++total;
        const Detected& x = seen.at({pool[q], i});
        if (!x.found) continue;
        const auto id = r.identify(x.face);
        k += id.known && *id.person == orl_name(pool[q]);
      }
    for (int q = h + 5; q < 10; ++q)
      for (int i = 1; i <= 10; ++i) {
        ++st;
        const Detected& x = seen.at({pool[q], i});
        bool any = x.found && r.identify(x.face).known;
        for (const auto& f : x.others) any = any || r.identify(f).known;
        u += !any;
      }
    out.named += 100.0 * k / total / 10;
    out.rejected += 100.0 * u / st / 10;
  }
  return out;
}

// Cascade and its parameters, on s01-s10's frames and the development draws
// (docs/people.md, "Cascade parameters"): detection, false boxes, and
// identification after detection. 1.05 scale steps were measured too
// (they double the time and change nothing that matters; docs/people.md).
TEST(Frames, CascadeSweepOnTheDevelopmentPeople) {
  if (!data_present()) GTEST_SKIP() << "ORL faces, the PCL clouds or opencv-data absent";
  const pp::LbpExtractor ex;
  std::map<std::pair<int, int>, pp::Feature> photo;
  std::map<std::pair<int, int>, Frame> frames;
  for (int s = 1; s <= 10; ++s)
    for (int i = 1; i <= 10; ++i) {
      photo[{s, i}] = ex.extract(pp::aligned_crop(pp::read_image(orl_image(s, i)), pp::Target::Face));
      frames[{s, i}] = compose(s, i);
    }
  struct C { const char* cascade; pp::CascadeOptions o; };
  const std::string dir = "/usr/share/opencv4/haarcascades/";
  std::map<std::string, int> found_by;
  for (const C& c : std::vector<C>{{"haarcascade_frontalface_default.xml", {1.1, 4}},
                                   {"haarcascade_frontalface_default.xml", {1.1, 8}},
                                   {"haarcascade_frontalface_alt2.xml", {1.1, 4}}}) {
    const pp::FaceDetector det(dir + c.cascade, c.o);
    std::map<std::pair<int, int>, Detected> seen;
    int found = 0, falses = 0;
    double dsum = 0;
    for (auto& [k, f] : frames) {
      seen[k] = detect(f, det.detect(f.image), ex);
      found += seen[k].found;
      falses += static_cast<int>(seen[k].others.size());
      if (seen[k].found) dsum += distance(seen[k].face, photo[k]);
    }
    found_by[std::string(c.cascade) + (c.o.min_neighbours == 4 ? "" : " 8")] = found;
    for (int h : {1, 3}) {
      const DevelopmentFigures f = development_draws(h, photo, seen);
      std::printf("development, %d enrolled, %s scale %.2f neighbours %d: %d of 100 faces found, %d other boxes; "
                  "crop %.3f from its photo; frames named %.1f %%, strangers' frames with no one named %.1f %%\n",
                  h, c.cascade, c.o.scale_factor, c.o.min_neighbours, found, falses, found ? dsum / found : 0.0,
                  f.named, f.rejected);
    }
  }
  // Measured 2026-12-17: default 93 faces (22 other boxes), alt2 99 (0).
  EXPECT_GE(found_by["haarcascade_frontalface_alt2.xml"], 95);
  EXPECT_GE(found_by["haarcascade_frontalface_alt2.xml"], found_by["haarcascade_frontalface_default.xml"]);
}

}  // namespace

namespace {

// The mean face Hestia registers detected faces to: that of its shipped
// cohort (data/people/cohort, ORL s11-s20), as `hestia people` does.
const cv::Mat& shipped_mean_face() {
  static const cv::Mat mean = [] {
    std::vector<cv::Mat> crops;
    for (int s = 11; s <= 20; ++s)
      for (int i = 1; i <= 10; ++i)
        crops.push_back(pp::aligned_crop(
            pp::read_image(fs::path(HESTIA_SOURCE_DIR) / "data/people/cohort" / orl_name(s) / (std::to_string(i) + ".pgm")),
            pp::Target::Face));
    return pp::mean_face(crops);
  }();
  return mean;
}

// Issue #18, third pass: the detected box registered to the mean face
// (registered_crop) against the fixed framing, on s01-s10's frames and
// household_test's development draws (household 1 or 3, cohort 5 of the
// others, the rest strangers). The search's parameters were chosen here
// (docs/people.md, "Registration"); the --aligned figures do not change
// (enrolment crops are not registered).
TEST(Frames, RegistrationOnTheDevelopmentPeople) {
  if (!data_present()) GTEST_SKIP() << "ORL faces, the PCL clouds or opencv-data absent";
  const pp::LbpExtractor ex;
  const pp::FaceDetector det;
  std::map<std::pair<int, int>, pp::Feature> photo;
  std::map<std::pair<int, int>, Detected> fixed, registered;
  for (int s = 1; s <= 10; ++s)
    for (int i = 1; i <= 10; ++i) {
      photo[{s, i}] = ex.extract(pp::aligned_crop(pp::read_image(orl_image(s, i)), pp::Target::Face));
      const Frame f = compose(s, i);
      const std::vector<pp::Box> boxes = det.detect(f.image);
      fixed[{s, i}] = detect(f, boxes, ex);
      registered[{s, i}] = detect(f, boxes, ex, true);
    }
  std::map<std::pair<bool, int>, double> named_by;
  std::map<bool, double> distance_by;
  for (bool reg : {false, true}) {
    const auto& seen = reg ? registered : fixed;
    int found = 0;
    for (const auto& [k, x] : seen)
      if (x.found) {
        distance_by[reg] += distance(x.face, photo[k]);
        ++found;
      }
    distance_by[reg] /= found;
    for (int h : {1, 3}) {
      const DevelopmentFigures f = development_draws(h, photo, seen);
      named_by[{reg, h}] = f.named;
      std::printf("development, %d enrolled, %s: frames named %.1f %%, strangers' frames with no one named %.1f %%; a "
                  "frame's crop is %.3f from its own photo's (%d faces)\n",
                  h, reg ? "registered to the mean face" : "fixed framing (1.0 x 1.22, 8 % up)", f.named, f.rejected,
                  distance_by[reg], found);
    }
  }
  // Measured 2026-12-17: named 36.0 / 26.7 % fixed, 38.0 / 38.0 % registered.
  for (int h : {1, 3}) {
    const double registered_named = named_by[{true, h}], fixed_named = named_by[{false, h}];
    EXPECT_GE(registered_named, fixed_named) << h;
  }
  EXPECT_LT(distance_by[true], distance_by[false] - 0.02);
}

}  // namespace

namespace {

// Issue #18, third pass: the enrolment photos (and the cohort's) put
// through the same detector and framing as the frames (photo_as_detected),
// so that both sides are cut around a cascade box. s01-s10 only; chosen
// here, then measured once on the test draws
// (DetectionThenIdentificationOnCompositedRooms).
TEST(Frames, EnrolmentThroughTheDetectorOnTheDevelopmentPeople) {
  if (!data_present()) GTEST_SKIP() << "ORL faces, the PCL clouds or opencv-data absent";
  const pp::LbpExtractor ex;
  const pp::FaceDetector det;
  std::map<std::pair<int, int>, pp::Feature> photo, through;
  std::map<std::pair<int, int>, Detected> seen, photos_as_frames;
  int found = 0;
  for (int s = 1; s <= 10; ++s)
    for (int i = 1; i <= 10; ++i) {
      const cv::Mat g = pp::read_image(orl_image(s, i));
      photo[{s, i}] = ex.extract(pp::aligned_crop(g, pp::Target::Face));
      through[{s, i}] = through_detector(g, det, ex, &found);
      const Frame f = compose(s, i);
      seen[{s, i}] = detect(f, det.detect(f.image), ex);
      Detected x;  // the held-out photo itself, through the detector
      x.found = true;
      x.face = through[{s, i}];
      photos_as_frames[{s, i}] = x;
    }
  std::printf("enrolment photos through the detector: a face in %d of 100\n", found);
  for (int h : {1, 3}) {
    const DevelopmentFigures base = development_draws(h, photo, seen), both = development_draws(h, through, seen),
                             photos = development_draws(h, through, photos_as_frames);
    std::printf("development, %d enrolled: frames named %.1f %% (strangers' frames %.1f %%) enrolled from aligned "
                "crops; %.1f %% (%.1f %%) enrolled through the detector; the photos themselves through the detector "
                "%.1f %% (%.1f %%)\n",
                h, base.named, base.rejected, both.named, both.rejected, photos.named, photos.rejected);
  }
}

}  // namespace
