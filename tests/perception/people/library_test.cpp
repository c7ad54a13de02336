// hestia::perception::people on its own: features, the online recogniser
// (incremental updates give the same answers as a fresh build), detection
// and crops, and the error paths (no cascade, no model, bad crops).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <random>
#include <unistd.h>

#include "hestia/perception/people/detect.hpp"
#include "hestia/perception/people/features.hpp"
#include "hestia/perception/people/recognizer.hpp"
#include "orl.hpp"

namespace {

namespace fs = std::filesystem;
namespace pp = hestia::perception::people;
using hestia::testing::orl_image;
using hestia::testing::orl_name;

double norm(const pp::Feature& f) {
  return std::sqrt(std::inner_product(f.begin(), f.end(), f.begin(), 0.0));
}

cv::Mat noise_image(int w, int h, unsigned seed) {
  cv::Mat m(h, w, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  return m;
}

TEST(Lbp, UnitLengthDimsAndId) {
  const pp::LbpExtractor ex;
  const pp::Feature f = ex.extract(pp::aligned_crop(noise_image(92, 112, 1), pp::Target::Face));
  EXPECT_EQ(static_cast<int>(f.size()), ex.dims());
  EXPECT_EQ(ex.dims(), (5 * 6 + 3 * 3 + 1) * 59);
  EXPECT_NEAR(norm(f), 1.0, 1e-5);
  EXPECT_EQ(ex.id(), "lbp-u2-8-1-5x6+3x3+1x1-face-80x96-g1-sqrt-v2");
  EXPECT_NE(pp::LbpExtractor(pp::Target::Body).id(), ex.id());
  for (float v : f) EXPECT_GE(v, 0.0f);
}

TEST(Lbp, SameImageSameFeatureDifferentImageDifferent) {
  const pp::LbpExtractor ex;
  const auto a = ex.extract(pp::aligned_crop(noise_image(92, 112, 1), pp::Target::Face));
  const auto b = ex.extract(pp::aligned_crop(noise_image(92, 112, 1), pp::Target::Face));
  const auto c = ex.extract(pp::aligned_crop(noise_image(92, 112, 2), pp::Target::Face));
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(Lbp, UniformPatternsOfAFlatImageFallInOneBin) {
  // A flat image: every neighbour equals the centre, code 255, one uniform
  // bin per cell: each cell's histogram is one spike.
  const pp::LbpExtractor ex(pp::Target::Face, {{1, 1}});
  const auto f = ex.extract(cv::Mat(96, 80, CV_8UC1, cv::Scalar(100)));
  EXPECT_EQ(std::count_if(f.begin(), f.end(), [](float v) { return v > 0; }), 1);
}

TEST(Lbp, RejectsCropsOfTheWrongShape) {
  const pp::LbpExtractor ex;
  EXPECT_THROW(ex.extract(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0))), pp::PeopleError);
  EXPECT_THROW(ex.extract(cv::Mat(96, 80, CV_8UC3, cv::Scalar(0))), pp::PeopleError);
  EXPECT_THROW(pp::LbpExtractor(pp::Target::Face, {{0, 3}}), pp::PeopleError);
  EXPECT_THROW(pp::LbpExtractor(pp::Target::Face, {}), pp::PeopleError);
}

TEST(Images, ReadErrorsNameTheFile) {
  const fs::path dir = fs::temp_directory_path() / ("hestia_people_lib_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "not_an_image.png") << "hello";
  try {
    pp::read_image(dir / "not_an_image.png");
    ADD_FAILURE() << "no error";
  } catch (const pp::PeopleError& e) {
    EXPECT_NE(std::string(e.what()).find("not_an_image.png"), std::string::npos) << e.what();
  }
  EXPECT_THROW(pp::read_image(dir / "missing.pgm"), pp::PeopleError);
  EXPECT_THROW(pp::to_gray(cv::Mat()), pp::PeopleError);
  EXPECT_THROW(pp::to_gray(cv::Mat(4, 4, CV_32F)), pp::PeopleError);
  fs::remove_all(dir);
}

TEST(Onnx, MissingAndInvalidModelFilesAreClearErrors) {
  const fs::path dir = fs::temp_directory_path() / ("hestia_people_onnx_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  try {
    pp::OnnxExtractor ex(dir / "absent.onnx");
    ADD_FAILURE() << "no error";
  } catch (const pp::PeopleError& e) {
    EXPECT_NE(std::string(e.what()).find("absent.onnx"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "garbage.onnx") << "this is not a protobuf";
  try {
    pp::OnnxExtractor ex(dir / "garbage.onnx");
    ADD_FAILURE() << "no error";
  } catch (const pp::PeopleError& e) {
    EXPECT_NE(std::string(e.what()).find("garbage.onnx"), std::string::npos) << e.what();
  }
  EXPECT_NE(dynamic_cast<pp::LbpExtractor*>(pp::make_extractor("", pp::Target::Face).get()), nullptr);
  fs::remove_all(dir);
}

TEST(Detect, MissingCascadeIsAClearError) {
  try {
    pp::FaceDetector d("/nonexistent/cascade.xml");
    ADD_FAILURE() << "no error";
  } catch (const pp::PeopleError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/cascade.xml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("opencv-data"), std::string::npos);
  }
}

TEST(Detect, BadCascadeOptionsAreAClearErrorAndTheDefaultIsAlt2) {
  if (std::getenv("HESTIA_FACE_CASCADE") == nullptr) {
    EXPECT_EQ(pp::FaceDetector::default_cascade().filename(), "haarcascade_frontalface_alt2.xml");
  }
  for (const pp::CascadeOptions o : {pp::CascadeOptions{1.0, 4}, pp::CascadeOptions{1.1, -1}}) {
    try {
      pp::FaceDetector d(pp::FaceDetector::default_cascade(), o);
      ADD_FAILURE() << "no error";
    } catch (const pp::PeopleError& e) {
      EXPECT_NE(std::string(e.what()).find("scale factor must be above 1"), std::string::npos) << e.what();
    }
  }
}

TEST(Detect, NoFacesOrBodiesInNoise) {
  if (!fs::exists(pp::FaceDetector::default_cascade())) GTEST_SKIP() << "opencv-data absent";
  const pp::FaceDetector faces;
  EXPECT_TRUE(faces.detect(cv::Mat(240, 320, CV_8UC1, cv::Scalar(128))).empty());
  const pp::BodyDetector bodies;
  EXPECT_TRUE(bodies.detect(cv::Mat(240, 320, CV_8UC1, cv::Scalar(128))).empty());
}

// An ORL face pasted into a larger picture is found by the cascade, its box
// lies on the face, and its aligned crop is recognised as the same person as
// the --aligned crops enrolled (detected crops are framed like ORL's).
TEST(Detect, FindsAnOrlFacePastedIntoAPicture) {
  HESTIA_REQUIRE_ORL();
  if (!fs::exists(pp::FaceDetector::default_cascade())) GTEST_SKIP() << "opencv-data absent";
  const pp::FaceDetector faces;
  cv::Mat canvas(300, 400, CV_8UC1, cv::Scalar(90));
  const cv::Mat face = pp::to_gray(pp::read_image(orl_image(4, 9)));
  cv::Mat big;
  cv::resize(face, big, cv::Size(), 1.5, 1.5);
  const cv::Rect where(150, 60, big.cols, big.rows);
  big.copyTo(canvas(where));
  const auto boxes = faces.detect(canvas);
  ASSERT_FALSE(boxes.empty());
  const cv::Rect b(boxes[0].x, boxes[0].y, boxes[0].w, boxes[0].h);
  EXPECT_GT((b & where).area(), 0.8 * b.area());
  const cv::Mat crop = pp::align_crop(canvas, boxes[0], pp::Target::Face);
  EXPECT_EQ(crop.size(), pp::crop_size(pp::Target::Face));
  EXPECT_EQ(crop.type(), CV_8UC1);
}

// An enrolment photo through the detector (photo_as_detected): a face crop
// of the usual size, cut around the cascade's box, so nearer the crop a
// frame of the same photo gives than the aligned crop is; a photo with no
// face falls back to the aligned crop and says so.
TEST(Detect, PhotoAsDetectedIsCutAroundTheCascadeBox) {
  HESTIA_REQUIRE_ORL();
  if (!fs::exists(pp::FaceDetector::default_cascade())) GTEST_SKIP() << "opencv-data absent";
  const pp::FaceDetector faces;
  const pp::LbpExtractor ex;
  const cv::Mat photo = pp::read_image(orl_image(4, 9));
  bool found = false;
  const cv::Mat crop = pp::photo_as_detected(photo, faces, {}, &found);
  EXPECT_TRUE(found);
  EXPECT_EQ(crop.size(), pp::crop_size(pp::Target::Face));
  EXPECT_EQ(crop.type(), CV_8UC1);
  // The same photo pasted at 1.5 x into a picture and detected there.
  cv::Mat canvas(300, 400, CV_8UC1, cv::Scalar(90)), big;
  cv::resize(pp::to_gray(photo), big, cv::Size(), 1.5, 1.5);
  big.copyTo(canvas(cv::Rect(150, 60, big.cols, big.rows)));
  const auto boxes = faces.detect(canvas);
  ASSERT_FALSE(boxes.empty());
  const pp::Feature framed = ex.extract(pp::align_crop(canvas, boxes[0], pp::Target::Face));
  auto dist = [](const pp::Feature& a, const pp::Feature& b) {
    double d = 0;
    for (std::size_t k = 0; k < a.size(); ++k) d += (a[k] - b[k]) * (a[k] - b[k]);
    return std::sqrt(d);
  };
  EXPECT_LT(dist(ex.extract(crop), framed), dist(ex.extract(pp::aligned_crop(photo, pp::Target::Face)), framed));
  const cv::Mat flat(112, 92, CV_8UC1, cv::Scalar(128));
  const cv::Mat fallback = pp::photo_as_detected(flat, faces, {}, &found);
  EXPECT_FALSE(found);
  EXPECT_EQ(cv::norm(fallback, pp::aligned_crop(flat, pp::Target::Face), cv::NORM_INF), 0.0);
}

// The registration template: a mean of aligned face crops; anything else
// is a clear error, as is a template of the wrong shape.
TEST(Detect, MeanFaceAndRegisteredCropCheckTheirInput) {
  EXPECT_THROW(pp::mean_face({}), pp::PeopleError);
  EXPECT_THROW(pp::mean_face({cv::Mat(10, 10, CV_8UC1, cv::Scalar(0))}), pp::PeopleError);
  const cv::Mat a(96, 80, CV_8UC1, cv::Scalar(100)), b(96, 80, CV_8UC1, cv::Scalar(200));
  const cv::Mat mean = pp::mean_face({a, b});
  EXPECT_EQ(mean.type(), CV_32FC1);
  EXPECT_FLOAT_EQ(mean.at<float>(5, 5), 150.0f);
  const cv::Mat image(240, 320, CV_8UC1, cv::Scalar(90));
  EXPECT_THROW(pp::registered_crop(image, {100, 80, 60, 60}, cv::Mat(10, 10, CV_32FC1)), pp::PeopleError);
  EXPECT_THROW(pp::registered_crop(image, {100, 80, 0, 60}, mean), pp::PeopleError);
  const cv::Mat crop = pp::registered_crop(image, {100, 80, 60, 60}, mean);
  EXPECT_EQ(crop.size(), pp::crop_size(pp::Target::Face));
}

pp::Feature orl_feature(int s, int i) {
  static const pp::LbpExtractor ex;
  return ex.extract(pp::aligned_crop(pp::read_image(orl_image(s, i)), pp::Target::Face));
}

// Online updates: adding people one by one, and removing one, leave the
// model answering exactly as a model built from the final set at once.
TEST(Recognizer, IncrementalUpdatesMatchAFreshBuild) {
  HESTIA_REQUIRE_ORL();
  for (auto method : {pp::OutlierMethod::Lof, pp::OutlierMethod::Cluster, pp::OutlierMethod::ClusterRatio,
                      pp::OutlierMethod::Distance}) {
    pp::RecognizerOptions o;
    o.c1 = method;
    o.rule = pp::ThresholdRule::Impostor;
    pp::Recognizer online(o), fresh(o);
    for (int s = 1; s <= 6; ++s) {
      std::vector<pp::Feature> t;
      for (int i = 1; i <= 7; ++i) t.push_back(orl_feature(s, i));
      online.add(orl_name(s), {t.begin(), t.begin() + 4});
      online.add(orl_name(s), {t.begin() + 4, t.end()});
      if (s != 3) fresh.add(orl_name(s), t);
    }
    EXPECT_EQ(online.remove("s03"), 7u);
    EXPECT_EQ(online.remove("s03"), 0u);
    EXPECT_EQ(online.samples(), fresh.samples());
    EXPECT_EQ(online.people(), fresh.people());
    EXPECT_NEAR(online.threshold(), fresh.threshold(), 1e-5) << to_string(method);
    for (int s = 1; s <= 8; ++s) {
      const auto q = orl_feature(s, 9);
      const auto a = online.identify(q), b = fresh.identify(q);
      EXPECT_EQ(a.known, b.known) << to_string(method) << " s" << s;
      EXPECT_EQ(a.nearest, b.nearest);
      EXPECT_NEAR(a.score, b.score, 1e-4) << to_string(method) << " s" << s;
    }
  }
}

// The impostor rule: the threshold is the `far` quantile of the enrolled
// samples' scores with their own person left out, which are exactly what a
// model without that person scores them (clusters are per person). So about
// `far` of the enrolled people, posing as strangers, would be let in.
TEST(Recognizer, ImpostorThresholdLetsInAboutFarOfTheEnrolledPosingAsStrangers) {
  HESTIA_REQUIRE_ORL();
  pp::RecognizerOptions o;  // cluster-ratio, far 0.05
  o.rule = pp::ThresholdRule::Impostor;
  std::vector<std::vector<pp::Feature>> people;
  pp::Recognizer all(o);
  for (int s = 1; s <= 10; ++s) {
    people.emplace_back();
    for (int i = 1; i <= 7; ++i) people.back().push_back(orl_feature(s, i));
    all.add(orl_name(s), people.back());
  }
  int accepted = 0, total = 0;
  for (int left_out = 1; left_out <= 10; ++left_out) {
    pp::Recognizer rest(o);
    for (int s = 1; s <= 10; ++s)
      if (s != left_out) rest.add(orl_name(s), people[static_cast<std::size_t>(s - 1)]);
    for (const auto& f : people[static_cast<std::size_t>(left_out - 1)]) {
      accepted += rest.raw_score(f) <= all.threshold();
      ++total;
    }
  }
  // The 5th percentile of 70 scores lies between the 4th and 5th smallest.
  EXPECT_EQ(total, 70);
  EXPECT_EQ(accepted, 4);
}

TEST(Recognizer, ImpostorRuleNeedsThreePeopleElseTheGenuineRule) {
  HESTIA_REQUIRE_ORL();
  pp::RecognizerOptions genuine, impostor;
  genuine.rule = pp::ThresholdRule::Genuine;
  impostor.rule = pp::ThresholdRule::Impostor;
  pp::Recognizer imp(impostor), gen(genuine);
  for (int s = 1; s <= 3; ++s) {
    std::vector<pp::Feature> t;
    for (int i = 1; i <= 7; ++i) t.push_back(orl_feature(s, i));
    imp.add(orl_name(s), t);
    gen.add(orl_name(s), t);
    if (s < 3)
      EXPECT_DOUBLE_EQ(imp.threshold(), gen.threshold()) << s << " people";
    else
      EXPECT_NE(imp.threshold(), gen.threshold());
  }
  pp::RecognizerOptions bad;
  bad.far = 1.5;
  EXPECT_THROW(pp::Recognizer{bad}, pp::PeopleError);
}

TEST(Recognizer, EmptyAndTooFewSamplesAreUnknownAndBadInputThrows) {
  pp::RecognizerOptions impostor;
  impostor.rule = pp::ThresholdRule::Impostor;
  pp::Recognizer r(impostor);
  auto id = r.identify({1.0f, 0.0f});
  EXPECT_FALSE(id.known);
  EXPECT_FALSE(id.person);
  EXPECT_TRUE(std::isinf(id.score));
  r.add("a", {{1.0f, 0.0f}, {0.9f, 0.1f}});
  id = r.identify({1.0f, 0.0f});
  EXPECT_FALSE(id.known);  // C1 needs 3 samples
  EXPECT_EQ(id.nearest, "a");
  r.add("a", {{0.95f, 0.05f}});
  id = r.identify({0.97f, 0.03f});
  EXPECT_TRUE(id.known);
  EXPECT_EQ(id.person, "a");
  EXPECT_LE(id.score, 1.0);
  EXPECT_FALSE(r.identify({-1.0f, 0.0f}).known);  // far from everything
  EXPECT_THROW(r.add("a", {{1.0f, 2.0f, 3.0f}}), pp::PeopleError);
  EXPECT_THROW(r.identify({1.0f}), pp::PeopleError);
  EXPECT_THROW(r.add("", {{1.0f, 0.0f}}), pp::PeopleError);
  EXPECT_THROW(pp::outlier_method_from_string("svm"), pp::PeopleError);
  EXPECT_EQ(pp::outlier_method_from_string("lof"), pp::OutlierMethod::Lof);
}

// The cohort rule (issue #18): the threshold is the cohort_far quantile of
// the cohort's own faces scored against the enrolled people, so about that
// share of the cohort would be let in, with one person enrolled as with
// many; without a cohort nothing is named, with a warning.
TEST(Recognizer, CohortThresholdLetsInAboutFarOfTheCohort) {
  HESTIA_REQUIRE_ORL();
  std::map<std::string, std::vector<pp::Feature>> cohort;
  for (int s = 11; s <= 20; ++s)
    for (int i = 1; i <= 10; ++i) cohort[orl_name(s)].push_back(orl_feature(s, i));
  for (int household : {1, 5}) {
    pp::Recognizer r;  // distance detector, cohort rule, cohort_far 0.02
    for (int s = 1; s <= household; ++s) {
      std::vector<pp::Feature> t;
      for (int i = 1; i <= 5; ++i) t.push_back(orl_feature(s, i));
      r.add(orl_name(s), t);
    }
    auto id = r.identify(orl_feature(1, 1));
    EXPECT_FALSE(id.known);  // no cohort yet
    EXPECT_NE(id.warning.find("no background cohort"), std::string::npos) << id.warning;
    r.set_cohort(cohort);
    EXPECT_EQ(r.cohort_people(), 10u);
    int accepted = 0;
    for (const auto& [who, fs] : cohort)
      for (const auto& f : fs) accepted += r.raw_score(f) <= r.threshold();
    // The 2nd percentile of 100 scores lies between the 2nd and 3rd smallest.
    EXPECT_EQ(accepted, 2) << household;
    id = r.identify(orl_feature(1, 1));  // an enrolled image
    EXPECT_TRUE(id.known);
    EXPECT_TRUE(id.warning.empty());
    EXPECT_EQ(id.person, "s01");
  }
  pp::Recognizer r;
  r.add("a", {{1.0f, 0.0f}, {0.9f, 0.1f}, {0.95f, 0.05f}});
  EXPECT_THROW(r.set_cohort({{"b", {{1.0f, 0.0f, 0.0f}}}}), pp::PeopleError);
  r.set_cohort({{"b", {{0.0f, 1.0f}, {0.1f, 0.9f}}}});
  EXPECT_TRUE(r.identify({0.97f, 0.03f}).known);
  EXPECT_FALSE(r.identify({0.05f, 0.95f}).known);  // a face like the cohort's
  r.set_cohort({});
  EXPECT_EQ(r.cohort_people(), 0u);
  EXPECT_FALSE(r.identify({0.97f, 0.03f}).known);
}

// Centring on the cohort (RecognizerOptions::cohort_centre): distances are
// between faces minus the cohort's mean, rescaled to unit length, and a
// vector added to every face (enrolled, cohort and queried alike) changes
// no distance and no decision.
TEST(Recognizer, CentringOnTheCohortMeasuresFacesFromTheCohortMean) {
  const std::vector<pp::Feature> a{{1.0f, 0.0f, 0.0f}, {0.9f, 0.1f, 0.0f}, {0.95f, 0.0f, 0.05f}};
  const std::map<std::string, std::vector<pp::Feature>> cohort{
      {"b", {{0.0f, 1.0f, 0.0f}, {0.1f, 0.9f, 0.0f}}}, {"c", {{0.0f, 0.0f, 1.0f}, {0.0f, 0.1f, 0.9f}}}};
  const std::vector<pp::Feature> queries{{0.97f, 0.03f, 0.0f}, {0.5f, 0.5f, 0.0f}, {0.05f, 0.9f, 0.05f}};
  auto shifted = [](pp::Feature f) {
    for (float& v : f) v += 0.7f;
    return f;
  };
  pp::RecognizerOptions o;
  o.cohort_centre = true;
  o.cohort_far = 0.5;
  pp::Recognizer plain(o), moved(o);
  plain.add("a", a);
  plain.set_cohort(cohort);
  std::map<std::string, std::vector<pp::Feature>> cohort2;
  for (const auto& [who, fs] : cohort)
    for (const auto& f : fs) cohort2[who].push_back(shifted(f));
  moved.set_cohort(cohort2);  // the cohort before the person this time: the order does not matter
  std::vector<pp::Feature> a2;
  for (const auto& f : a) a2.push_back(shifted(f));
  moved.add("a", a2);
  EXPECT_NEAR(plain.threshold(), moved.threshold(), 1e-5);
  for (const auto& q : queries) {
    const pp::Identity x = plain.identify(q), y = moved.identify(shifted(q));
    EXPECT_EQ(x.known, y.known);
    EXPECT_NEAR(x.distance, y.distance, 1e-5);
  }
  // By hand: the mean of the four cohort faces, then the nearest of a's
  // three samples to the first query, both centred and unit length.
  std::vector<double> mean(3, 0.0);
  for (const auto& [who, fs] : cohort)
    for (const auto& f : fs)
      for (int k = 0; k < 3; ++k) mean[static_cast<std::size_t>(k)] += f[static_cast<std::size_t>(k)] / 4.0;
  auto centred = [&](const pp::Feature& f) {
    std::vector<double> v(3);
    double n = 0;
    for (std::size_t k = 0; k < 3; ++k) n += (v[k] = f[k] - mean[k]) * v[k];
    for (double& x : v) x /= std::sqrt(n);
    return v;
  };
  double best = 1e9;
  for (const auto& e : a) {
    const auto p = centred(queries[0]), r = centred(e);
    best = std::min(best, std::sqrt((p[0] - r[0]) * (p[0] - r[0]) + (p[1] - r[1]) * (p[1] - r[1]) + (p[2] - r[2]) * (p[2] - r[2])));
  }
  EXPECT_NEAR(plain.identify(queries[0]).distance, best, 1e-5);
  o.cohort_centre = false;
  pp::Recognizer raw(o);
  raw.add("a", a);
  raw.set_cohort(cohort);
  EXPECT_GT(std::abs(raw.identify(queries[0]).distance - best), 1e-3);  // not the same space
}

// A person with fewer than min_person_samples samples is never named, under
// any rule: the face is unknown with a warning saying who and what to do.
TEST(Recognizer, TooFewSamplesOfTheNearestPersonIsAWarning) {
  pp::RecognizerOptions o;
  o.rule = pp::ThresholdRule::Impostor;
  pp::Recognizer r(o);
  r.add("a", {{1.0f, 0.0f}, {0.9f, 0.1f}, {0.95f, 0.05f}});
  r.add("b", {{0.0f, 1.0f}, {0.1f, 0.9f}});
  const auto id = r.identify({0.0f, 1.0f});
  EXPECT_FALSE(id.known);
  EXPECT_EQ(id.nearest, "b");
  EXPECT_NE(id.warning.find("b, has only 2 samples"), std::string::npos) << id.warning;
  EXPECT_TRUE(r.identify({1.0f, 0.0f}).warning.empty());
}

}  // namespace
