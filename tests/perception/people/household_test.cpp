// Issue #18: stranger rejection that does not depend on how many people are
// enrolled. Households of 1, 2, 3 and 5 ORL people, each enrolled with
// images 1-5 (aligned), their images 6-10 held out; a background cohort of
// other ORL people (never enrolled); strangers who are in neither. The 20
// people are split three ways at random, over 10 draws per household size.
//
// The decision (detector, rule, cohort_far) was chosen on the development
// draws, which use s01-s10 only (household 1-3, cohort 5, the rest
// strangers); the test draws use all 20 people and were run once after
// that choice. Assertions are just below the measured figures (one image
// is 2-10 points; docs/people.md, "Households"), so that a change that
// loses a face fails.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <opencv2/objdetect.hpp>
#include <map>
#include <memory>
#include <numeric>
#include <tuple>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "hestia/perception/people/detect.hpp"
#include "hestia/perception/people/features.hpp"
#include "hestia/perception/people/recognizer.hpp"
#include "face_model.hpp"
#include "orl.hpp"

namespace {

namespace pp = hestia::perception::people;
using hestia::testing::orl_image;
using hestia::testing::orl_name;

const pp::Feature& feature(int s, int i) {
  static std::map<std::pair<int, int>, pp::Feature> cache;
  static const pp::LbpExtractor ex;
  auto it = cache.find({s, i});
  if (it == cache.end())
    it = cache.emplace(std::pair{s, i}, ex.extract(pp::aligned_crop(pp::read_image(orl_image(s, i)), pp::Target::Face)))
             .first;
  return it->second;
}

// The face-embedding network's features (issue #18), each ORL image's
// computed once per process and framing (about 15 ms each).
const pp::Feature& resnet_feature(int s, int i, pp::SquareFraming framing = {}) {
  using Key = std::tuple<int, int, double, double>;
  static std::map<Key, pp::Feature> cache;
  static std::map<std::pair<double, double>, std::unique_ptr<pp::ResnetExtractor>> extractors;
  const Key key{s, i, framing.side, framing.centre_y};
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  auto& ex = extractors[{framing.side, framing.centre_y}];
  if (!ex) ex = std::make_unique<pp::ResnetExtractor>(hestia::testing::face_model_dir(), pp::Target::Face, framing);
  return cache
      .emplace(key,
               ex->extract(pp::aligned_crop(pp::read_image(orl_image(s, i)), pp::Target::Face)))
      .first->second;
}

// The same, of each ORL photo cut as the face detector cuts a face in a
// whole frame (photo_as_detected): what `hestia people` compares with the
// net (docs/people.md, "Every photo through the detector").
const pp::Feature& resnet_detected_feature(int s, int i) {
  static std::map<std::pair<int, int>, pp::Feature> cache;
  static const pp::FaceDetector det;
  static std::unique_ptr<pp::ResnetExtractor> ex;
  auto it = cache.find({s, i});
  if (it != cache.end()) return it->second;
  if (!ex) ex = std::make_unique<pp::ResnetExtractor>(hestia::testing::face_model_dir(), pp::Target::Face);
  return cache.emplace(std::pair{s, i}, ex->extract(pp::photo_as_detected(pp::read_image(orl_image(s, i)), det)))
      .first->second;
}

struct Draw {
  std::vector<int> household, cohort, strangers;
};

// `draws` splits of the people `pool` (ORL subject numbers): `household`
// people, then `cohort` people, the rest strangers. Seeded, so every run
// draws the same splits.
std::vector<Draw> draws(std::vector<int> pool, int household, int cohort, int draws, unsigned seed) {
  std::vector<Draw> out;
  std::mt19937 rng(seed);
  for (int d = 0; d < draws; ++d) {
    std::shuffle(pool.begin(), pool.end(), rng);
    Draw x;
    x.household.assign(pool.begin(), pool.begin() + household);
    x.cohort.assign(pool.begin() + household, pool.begin() + household + cohort);
    x.strangers.assign(pool.begin() + household + cohort, pool.end());
    out.push_back(x);
  }
  return out;
}

std::vector<int> people(int first, int last) {
  std::vector<int> v(static_cast<std::size_t>(last - first + 1));
  std::iota(v.begin(), v.end(), first);
  return v;
}

struct Figures {
  double known_mean = 0, known_min = 100, stranger_mean = 0, stranger_min = 100;
  int known_wrong = 0;     // named as another household member, over all draws
  int known_rejected = 0;  // household images called strangers, over all draws
};

// The enrolment images with, when `jitter` > 0, six shifted or scaled
// copies of each (+-jitter of the crop's width or height, x 1 +- jitter):
// the framing a face detector's box varies by (docs/people.md, "Faces in
// whole frames"). Used only by the jitter measurement below.
std::vector<pp::Feature> with_jitter(int s, int i, double jitter) {
  static const pp::LbpExtractor ex;
  static std::map<std::tuple<int, int, double>, std::vector<pp::Feature>> cache;  // the draws share images
  if (jitter <= 0) return {feature(s, i)};
  if (auto it = cache.find({s, i, jitter}); it != cache.end()) return it->second;
  std::vector<pp::Feature> out{feature(s, i)};
  const cv::Mat g = pp::to_gray(pp::read_image(orl_image(s, i)));
  for (auto [dx, dy, z] : std::vector<std::tuple<double, double, double>>{
           {jitter, 0, 1}, {-jitter, 0, 1}, {0, jitter, 1}, {0, -jitter, 1}, {0, 0, 1 + jitter}, {0, 0, 1 - jitter}}) {
    cv::Mat m = cv::getRotationMatrix2D(cv::Point2f(g.cols / 2.0f, g.rows / 2.0f), 0, z), w;
    m.at<double>(0, 2) += dx * g.cols;
    m.at<double>(1, 2) += dy * g.rows;
    cv::warpAffine(g, w, m, g.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    out.push_back(ex.extract(pp::aligned_crop(w, pp::Target::Face)));
  }
  cache[{s, i, jitter}] = out;
  return out;
}

struct Jitter {
  double enrol = 0;     // jitter of the household's enrolment images
  bool cohort = false;  // the cohort's images jittered the same way
};

// Where an image's features come from: feature() unless a variant is
// measured (FeatureVariantsOnTheDevelopmentPeople).
using Source = std::function<pp::Feature(int, int)>;

// Enrols each draw's household (images 1-5), gives the recogniser its
// cohort (all 10 images of each cohort person), identifies the household's
// images 6-10 and every image of the strangers.
// `per_draw`: print each draw's confusion (named, rejected, wrong).
Figures run(const char* what, const std::vector<Draw>& ds, pp::RecognizerOptions o, Jitter jitter = {},
            bool per_draw = false, const Source& source = {}) {
  Figures f;
  auto features_of = [&](int s, int i, double j) {
    return source ? std::vector<pp::Feature>{source(s, i)} : with_jitter(s, i, j);
  };
  auto one = [&](int s, int i) { return source ? source(s, i) : feature(s, i); };
  for (const Draw& d : ds) {
    pp::Recognizer r(o);
    std::map<std::string, std::vector<pp::Feature>> cohort;
    for (int s : d.cohort)
      for (int i = 1; i <= 10; ++i) {
        const auto fs = features_of(s, i, jitter.cohort ? jitter.enrol : 0);
        cohort[orl_name(s)].insert(cohort[orl_name(s)].end(), fs.begin(), fs.end());
      }
    r.set_cohort(cohort);
    for (int s : d.household) {
      std::vector<pp::Feature> train;
      for (int i = 1; i <= 5; ++i) {
        const auto fs = features_of(s, i, jitter.enrol);
        train.insert(train.end(), fs.begin(), fs.end());
      }
      r.add(orl_name(s), train);
    }
    int known = 0, total = 0, rejected = 0, strangers = 0, known_rejected = 0, wrong = 0;
    for (int s : d.household)
      for (int i = 6; i <= 10; ++i) {
        const pp::Identity id = r.identify(one(s, i));
        ++total;
        known += id.known && *id.person == orl_name(s);
        wrong += id.known && *id.person != orl_name(s);
        known_rejected += !id.known;
      }
    f.known_wrong += wrong;
    f.known_rejected += known_rejected;
    for (int s : d.strangers)
      for (int i = 1; i <= 10; ++i) {
        const pp::Identity id = r.identify(one(s, i));
        ++strangers;
        rejected += !id.known;
        EXPECT_TRUE(id.warning.empty()) << id.warning;
      }
    const double k = 100.0 * known / total, u = 100.0 * rejected / strangers;
    if (per_draw) {
      std::string who;
      for (int s : d.household) who += (who.empty() ? "" : " ") + orl_name(s);
      std::printf("  draw (%s): %d of %d named, %d rejected, %d wrong; strangers %d of %d rejected\n", who.c_str(), known,
                  total, known_rejected, wrong, rejected, strangers);
    }
    f.known_mean += k / static_cast<double>(ds.size());
    f.stranger_mean += u / static_cast<double>(ds.size());
    f.known_min = std::min(f.known_min, k);
    f.stranger_min = std::min(f.stranger_min, u);
  }
  std::printf("%s, %s, %s rule, %s norm, cohort_far %.3g, %zu people enrolled, %zu in the cohort, %zu draws: household "
              "named %.1f %% (worst %.1f %%, %d rejected and %d wrong in all), strangers rejected %.1f %% (worst %.1f %%)%s\n",
              what, pp::to_string(o.c1), pp::to_string(o.rule), pp::to_string(o.cohort_norm), o.cohort_far, ds.front().household.size(),
              ds.front().cohort.size(), ds.size(), f.known_mean, f.known_min, f.known_rejected, f.known_wrong, f.stranger_mean,
              f.stranger_min,
              jitter.enrol > 0 ? (jitter.cohort ? ", enrolment and cohort jittered" : ", enrolment jittered") : "");
  return f;
}

pp::RecognizerOptions options(pp::OutlierMethod c1, pp::ThresholdRule rule, double cohort_far = 0.05,
                              bool per_person = true, pp::CohortNorm norm = pp::CohortNorm::None) {
  pp::RecognizerOptions o;
  o.cohort_norm = norm;
  o.cohort_per_person = per_person;
  o.c1 = c1;
  o.rule = rule;
  o.cohort_far = cohort_far;
  return o;
}

constexpr int kDraws = 10;

// The development draws (s01-s10 only), where the decision was chosen:
// detectors x rules x cohort_far. Prints the table; asserts only that the
// chosen default meets the targets there, as it must have to be
// chosen.
TEST(HouseholdProtocol, DevelopmentSweep) {
  HESTIA_REQUIRE_ORL();
  for (int h : {1, 2, 3}) {
    const auto ds = draws(people(1, 10), h, 5, kDraws, 100u + static_cast<unsigned>(h));
    for (auto c1 : {pp::OutlierMethod::ClusterRatio, pp::OutlierMethod::Cluster, pp::OutlierMethod::Distance,
                    pp::OutlierMethod::Lof})
      for (bool per_person : {false, true})
        for (double far : {0.01, 0.02, 0.03, 0.05, 0.10})
          run(per_person ? "development, per person" : "development, one threshold", ds,
              options(c1, pp::ThresholdRule::Cohort, far, per_person));
    run("development", ds, options(pp::OutlierMethod::ClusterRatio, pp::ThresholdRule::Impostor));
    for (auto norm : {pp::CohortNorm::Ratio, pp::CohortNorm::TNorm})
      for (bool per_person : {false, true})
        for (double far : {0.01, 0.02, 0.03, 0.05, 0.10})
          run(per_person ? "development, per person" : "development, one threshold", ds,
              options(pp::OutlierMethod::Distance, pp::ThresholdRule::Cohort, far, per_person, norm));

    const Figures f = run("development, default", ds, pp::RecognizerOptions{});
    // Measured: 98 / 91.5, 98 / 96.3, 95.3 / 96 % for 1, 2, 3 people.
    EXPECT_GE(f.known_mean, 93.0) << h;
    EXPECT_GE(f.stranger_mean, 89.0) << h;
  }
}

// The test draws (all 20 people, cohort 10, the rest strangers), run once
// after the choice: the targets are a mean of >= 95 % named and >=
// 90 % rejected, and a worst draw of >= 85 % and >= 80 %.
struct Targets {
  double known_mean, stranger_mean, known_min, stranger_min;
};

void expect_households(int household, const Targets& t) {
  const auto ds = draws(people(1, 20), household, 10, kDraws, 200u + static_cast<unsigned>(household));
  const Figures f = run("test", ds, pp::RecognizerOptions{}, {}, true);
  EXPECT_GE(f.known_mean, t.known_mean);
  EXPECT_GE(f.stranger_mean, t.stranger_mean);
  EXPECT_GE(f.known_min, t.known_min);
  EXPECT_GE(f.stranger_min, t.stranger_min);
  EXPECT_EQ(f.known_wrong, 0);
}

// The same test draws with the face-embedding network (issue #18), with
// the decision chosen for it on the development draws
// (ResnetInputAndRuleOnTheDevelopmentDraws: cluster-ratio detector, cohort_far 0.01).
pp::RecognizerOptions resnet_options() {
  pp::RecognizerOptions o;
  o.c1 = pp::OutlierMethod::ClusterRatio;
  o.cohort_far = 0.01;
  return o;
}

Figures resnet_households(int household) {
  const auto ds = draws(people(1, 20), household, 10, kDraws, 200u + static_cast<unsigned>(household));
  return run("test, resnet", ds, resnet_options(), {}, true, [](int s, int i) { return resnet_feature(s, i); });
}

// What `hestia people` does since the sixth pass: every photo through the
// detector, cohort_far 0.005 (ResnetFramingsOnTheDevelopmentPeople).
Figures resnet_detected_households(int household) {
  const auto ds = draws(people(1, 20), household, 10, kDraws, 200u + static_cast<unsigned>(household));
  pp::RecognizerOptions o = resnet_options();
  o.cohort_far = 0.005;
  return run("test, resnet, every photo through the detector", ds, o, {}, true,
             [](int s, int i) { return resnet_detected_feature(s, i); });
}

void expect_resnet_households(int household, const Targets& t, int wrong = 0, bool detected = false) {
  const Figures f = detected ? resnet_detected_households(household) : resnet_households(household);
  EXPECT_GE(f.known_mean, t.known_mean);
  EXPECT_GE(f.stranger_mean, t.stranger_mean);
  EXPECT_GE(f.known_min, t.known_min);
  EXPECT_GE(f.stranger_min, t.stranger_min);
  EXPECT_LE(f.known_wrong, wrong);
}

TEST(HouseholdProtocol, ResnetOnePerson) {
  HESTIA_REQUIRE_ORL();
  HESTIA_REQUIRE_FACE_MODEL();
  // Measured: named 100 % (worst 100 %), rejected 94.4 % (worst 84.4 %);
  // LBP: 100 (100) / 95.6 (81.1) %.
  expect_resnet_households(1, {99.0, 93.5, 99.0, 83.5});
}

TEST(HouseholdProtocol, ResnetTwoPeople) {
  HESTIA_REQUIRE_ORL();
  HESTIA_REQUIRE_FACE_MODEL();
  // Measured: named 94.0 % (worst 60 %), rejected 94.6 % (worst 78.8 %);
  // LBP: 91.0 (70) / 96.0 (85) %.
  expect_resnet_households(2, {93.0, 93.5, 59.0, 77.5});
}

TEST(HouseholdProtocol, ResnetThreePeople) {
  HESTIA_REQUIRE_ORL();
  HESTIA_REQUIRE_FACE_MODEL();
  // Measured: named 100 % (worst 100 %), rejected 95.7 % (worst 87.1 %);
  // LBP: 93.3 (73.3) / 97.0 (92.9) %.
  expect_resnet_households(3, {99.0, 95.0, 99.0, 86.0});
}

TEST(HouseholdProtocol, ResnetFivePeople) {
  HESTIA_REQUIRE_ORL();
  HESTIA_REQUIRE_FACE_MODEL();
  // Measured: named 92.4 % (worst 84 %; 17 rejected, 2 named wrongly in
  // all), rejected 96.4 % (worst 86 %); LBP: 89.2 (80) / 97.8 (92) %.
  expect_resnet_households(5, {91.5, 95.5, 83.0, 85.0}, 2);
}

// What `hestia people` does (the sixth pass): every photo through the
// detector, cohort_far 0.005, chosen on the development people
// (ResnetFramingsOnTheDevelopmentPeople) and then run once here.
TEST(HouseholdProtocol, ResnetDetectedOnePerson) {
  HESTIA_REQUIRE_ORL();
  HESTIA_REQUIRE_FACE_MODEL();
  // Measured: named 100 % (worst 100 %), rejected 97.9 % (worst 88.9 %).
  expect_resnet_households(1, {99.0, 97.0, 99.0, 88.0}, 0, true);
}

TEST(HouseholdProtocol, ResnetDetectedTwoPeople) {
  HESTIA_REQUIRE_ORL();
  HESTIA_REQUIRE_FACE_MODEL();
  // Measured: named 100 % (worst 100 %), rejected 94.8 % (worst 86.2 %).
  expect_resnet_households(2, {99.0, 94.0, 99.0, 85.5}, 0, true);
}

TEST(HouseholdProtocol, ResnetDetectedThreePeople) {
  HESTIA_REQUIRE_ORL();
  HESTIA_REQUIRE_FACE_MODEL();
  // Measured: named 100 % (worst 100 %), rejected 97.6 % (worst 87.1 %).
  expect_resnet_households(3, {99.0, 97.0, 99.0, 86.5}, 0, true);
}

TEST(HouseholdProtocol, ResnetDetectedFivePeople) {
  HESTIA_REQUIRE_ORL();
  HESTIA_REQUIRE_FACE_MODEL();
  // Measured: named 98.8 % (worst 92 %; 3 rejected, none named wrongly),
  // rejected 96.0-96.2 % (worst 80-82 %: the draw s02 s05 s06 s17 s04
  // rejects 40 or 41 of its 50 strangers from one run to another, one image
  // lying at the threshold, so its bound is the issue's own 80 %).
  expect_resnet_households(5, {98.0, 95.5, 91.0, 80.0}, 0, true);
}

TEST(HouseholdProtocol, OnePerson) {
  HESTIA_REQUIRE_ORL();
  // Measured: named 100 % (worst draw 100 %), strangers rejected 95.6 %
  // (worst 81.1 %): all four of the targets met.
  expect_households(1, {99.0, 95.0, 99.0, 80.5});
}

TEST(HouseholdProtocol, TwoPeople) {
  HESTIA_REQUIRE_ORL();
  // Measured: named 91.0 % (worst 70 %), rejected 96.0 % (worst 85 %):
  // below the 95 % / 85 % for the household (docs/people.md).
  expect_households(2, {90.0, 95.0, 69.0, 84.0});
}

TEST(HouseholdProtocol, ThreePeople) {
  HESTIA_REQUIRE_ORL();
  // Measured: named 93.3 % (worst 73.3 %), rejected 97.0 % (worst 92.9 %).
  expect_households(3, {92.5, 96.5, 72.5, 92.0});
}

TEST(HouseholdProtocol, FivePeople) {
  HESTIA_REQUIRE_ORL();
  // Measured: named 89.2 % (worst 80 %), rejected 97.8 % (worst 92 %).
  expect_households(5, {88.5, 97.0, 79.0, 91.0});
}

// Issue #8's 15-person protocol (s01-s15 enrolled with images 1-7, their
// images 8-10 held out) with the cohort rule: of s16-s20, 2 are the cohort
// and 3 the strangers, over the 10 ways to choose the 2.
struct Fifteen {
  double known_mean, stranger_mean, known_min, stranger_min;
  int wrong, n;
};

Fifteen fifteen_people(const char* what, pp::RecognizerOptions o, const Source& source) {
  double known_mean = 0, stranger_mean = 0, known_min = 100, stranger_min = 100;
  int wrong = 0, n = 0;
  for (int a = 16; a <= 20; ++a)
    for (int b = a + 1; b <= 20; ++b) {
      pp::Recognizer r(o);
      std::map<std::string, std::vector<pp::Feature>> cohort;
      for (int s : {a, b})
        for (int i = 1; i <= 10; ++i) cohort[orl_name(s)].push_back(source(s, i));
      r.set_cohort(cohort);
      for (int s = 1; s <= 15; ++s) {
        std::vector<pp::Feature> train;
        for (int i = 1; i <= 7; ++i) train.push_back(source(s, i));
        r.add(orl_name(s), train);
      }
      int known = 0, rejected = 0, strangers = 0;
      for (int s = 1; s <= 15; ++s)
        for (int i = 8; i <= 10; ++i) {
          const pp::Identity id = r.identify(source(s, i));
          known += id.known && *id.person == orl_name(s);
          wrong += id.known && *id.person != orl_name(s);
        }
      for (int s = 16; s <= 20; ++s)
        if (s != a && s != b)
          for (int i = 1; i <= 10; ++i) {
            rejected += !r.identify(source(s, i)).known;
            ++strangers;
          }
      const double k = 100.0 * known / 45, u = 100.0 * rejected / strangers;
      known_mean += k / 10;
      stranger_mean += u / 10;
      known_min = std::min(known_min, k);
      stranger_min = std::min(stranger_min, u);
      ++n;
    }
  std::printf("%s, 15 people enrolled, cohort 2 of s16-s20, strangers the other 3, %d draws: named %.1f %% (worst %.1f "
              "%%, %d wrong in all), strangers rejected %.1f %% (worst %.1f %%)\n",
              what, n, known_mean, known_min, wrong, stranger_mean, stranger_min);
  return {known_mean, stranger_mean, known_min, stranger_min, wrong, n};
}

TEST(HouseholdProtocol, FifteenPeopleWithASmallCohort) {
  HESTIA_REQUIRE_ORL();
  const auto [known_mean, stranger_mean, known_min, stranger_min, wrong, n] =
      fifteen_people("lbp", pp::RecognizerOptions{}, [](int s, int i) { return feature(s, i); });
  // Measured: named 91.1 % (every draw; 0 wrong), rejected 88.3 % (worst
  // 63.3 %). The impostor rule, which needs no cohort, does better here
  // (97.8 % / 90 %, people.Protocol.DefaultDetectorMeetsTheTargets).
  EXPECT_EQ(n, 10);
  EXPECT_EQ(wrong, 0);
  EXPECT_GE(known_mean, 90.5);
  EXPECT_GE(stranger_mean, 87.5);
}

TEST(HouseholdProtocol, ResnetDetectedFifteenPeopleWithASmallCohort) {
  HESTIA_REQUIRE_ORL();
  HESTIA_REQUIRE_FACE_MODEL();
  pp::RecognizerOptions o = resnet_options();
  o.cohort_far = 0.005;
  const auto [known_mean, stranger_mean, known_min, stranger_min, wrong, n] =
      fifteen_people("resnet, every photo through the detector", o,
                     [](int s, int i) { return resnet_detected_feature(s, i); });
  // Measured: named 100 % (every draw, none wrongly), rejected 94.3 %
  // (worst 70 %); as enrolled (below): 94.0 / 93.0 %, 6 named wrongly.
  EXPECT_EQ(n, 10);
  EXPECT_EQ(wrong, 0);
  EXPECT_GE(known_mean, 99.0);
  EXPECT_GE(stranger_mean, 93.5);
  EXPECT_GE(known_min, 99.0);
}

TEST(HouseholdProtocol, ResnetFifteenPeopleWithASmallCohort) {
  HESTIA_REQUIRE_ORL();
  HESTIA_REQUIRE_FACE_MODEL();
  const auto [known_mean, stranger_mean, known_min, stranger_min, wrong, n] =
      fifteen_people("resnet", resnet_options(), [](int s, int i) { return resnet_feature(s, i); });
  // Measured: named 94.0 % (worst 91.1 %, 6 named wrongly in all),
  // rejected 93.0 % (worst 66.7 %); LBP: 91.1 / 88.3 %.
  EXPECT_EQ(n, 10);
  EXPECT_LE(wrong, 6);
  EXPECT_GE(known_mean, 93.0);
  EXPECT_GE(stranger_mean, 92.0);
  EXPECT_GE(known_min, 90.0);
}

}  // namespace


namespace {

// Enrolment images jittered as a face detector's box is (issue #18: the
// crops of whole frames are shifted and scaled by a few per cent from the
// enrolled photo's framing), on the development draws only. Measured, not
// adopted: docs/people.md ("Households: why naming stalls").
TEST(HouseholdProtocol, EnrolmentJitterOnTheDevelopmentDraws) {
  HESTIA_REQUIRE_ORL();
  for (int h : {1, 2, 3}) {
    const auto ds = draws(people(1, 10), h, 5, kDraws, 100u + static_cast<unsigned>(h));
    const Figures none = run("development", ds, pp::RecognizerOptions{});
    run("development", ds, pp::RecognizerOptions{}, {0.03, false});
    run("development", ds, pp::RecognizerOptions{}, {0.03, true});
    run("development", ds, pp::RecognizerOptions{}, {0.05, false});
    const Figures both = run("development", ds, pp::RecognizerOptions{}, {0.05, true});
    // Measured: +-5 % jitter on both sides named 100 / 98 / 96 % and
    // rejected 92.2 / 98.7 / 98.0 % (without: 98 / 98 / 95.3 and 91.5 /
    // 96.3 / 96.0 %).
    EXPECT_GE(both.known_mean + both.stranger_mean, none.known_mean + none.stranger_mean) << h;
  }
}

}  // namespace

namespace {

// Issue #18, third pass: features centred on the cohort's mean
// (RecognizerOptions::cohort_centre), on the development people only, in
// two designs: household_test's development draws (cohort 5 of s01-s10),
// and the shipped cohort's case (cohort s11-s20, as data/people/cohort;
// household and strangers from s01-s10). Measured, not adopted: the test
// draws (run once after) did not follow (docs/people.md).
TEST(HouseholdProtocol, CohortCentringOnTheDevelopmentPeople) {
  HESTIA_REQUIRE_ORL();
  std::map<std::pair<int, bool>, Figures> got;
  for (bool shipped : {false, true})
    for (int h : {1, 2, 3}) {
      auto ds = draws(people(1, 10), h, shipped ? 0 : 5, kDraws, 100u + static_cast<unsigned>(h));
      if (shipped)
        for (Draw& d : ds) d.cohort = people(11, 20);
      for (bool centre : {false, true}) {
        pp::RecognizerOptions o;
        o.cohort_centre = centre;
        const Figures f = run(centre ? (shipped ? "development, cohort s11-s20, centred" : "development, centred")
                                     : (shipped ? "development, cohort s11-s20" : "development"),
                              ds, o);
        if (shipped) got[{h, centre}] = f;
      }
    }
  // Measured 2026-12-17, cohort s11-s20: named 94.0 / 95.0 / 94.7 % (worst
  // 40 / 60 / 73.3) uncentred, 100 / 99.0 / 96.0 % (worst 100 / 90 / 86.7)
  // centred; rejected 96.1 / 96.6 / 97.3 % against 95.9 / 95.8 / 95.4 %.
  for (int h : {1, 2, 3}) {
    EXPECT_GE((got[std::pair{h, true}].known_mean), (got[std::pair{h, false}].known_mean)) << h;
    EXPECT_GE((got[std::pair{h, true}].stranger_mean), 94.0) << h;
  }
}

}  // namespace

namespace {

// Issue #18, third pass: other features for the open-set decision, on the
// development people only (s01-s10 households and strangers), in both
// development designs: household_test's development draws (cohort 5 of
// s01-s10) and the shipped cohort's (cohort s11-s20, data/people/cohort).
TEST(HouseholdProtocol, FeatureVariantsOnTheDevelopmentPeople) {
  HESTIA_REQUIRE_ORL();
  const cv::Size size = pp::crop_size(pp::Target::Face);
  auto crop = [](int s, int i) { return pp::aligned_crop(pp::read_image(orl_image(s, i)), pp::Target::Face); };
  auto cached = [](std::function<pp::Feature(int, int)> f) {
    auto cache = std::make_shared<std::map<std::pair<int, int>, pp::Feature>>();
    return Source([f, cache](int s, int i) {
      auto it = cache->find({s, i});
      if (it == cache->end()) it = cache->emplace(std::pair{s, i}, f(s, i)).first;
      return it->second;
    });
  };
  auto unit = [](pp::Feature f) {
    double n = 0;
    for (float v : f) n += static_cast<double>(v) * v;
    for (float& v : f) v = static_cast<float>(v / std::sqrt(std::max(n, 1e-12)));
    return f;
  };
  const pp::LbpExtractor lbp;
  const cv::HOGDescriptor hog(size, cv::Size(16, 16), cv::Size(8, 8), cv::Size(8, 8), 9);
  auto hog_of = [&](const cv::Mat& c) {
    std::vector<float> d;
    hog.compute(c, d);
    for (float& v : d) v = std::sqrt(std::max(0.0f, v));
    return unit(d);
  };
  struct Variant {
    const char* what;
    Source source;
  };
  std::vector<Variant> vs{
      {"as shipped", {}},
      {"crop blurred sigma 1.5 first", cached([&](int s, int i) {
         cv::Mat c = crop(s, i);
         cv::GaussianBlur(c, c, cv::Size(0, 0), 1.5);
         return lbp.extract(c);
       })},
      {"LBP + its mirror image's LBP", cached([&](int s, int i) {
         cv::Mat c = crop(s, i), m;
         cv::flip(c, m, 1);
         pp::Feature a = lbp.extract(c);
         const pp::Feature b = lbp.extract(m);
         for (std::size_t k = 0; k < a.size(); ++k) a[k] += b[k];
         return unit(a);
       })},
      {"LBP and HOG (8 px cells, square-rooted), equal weight", cached([&](int s, int i) {
         const cv::Mat c = crop(s, i);
         pp::Feature a = lbp.extract(c);
         const pp::Feature b = hog_of(c);
         a.insert(a.end(), b.begin(), b.end());
         return unit(a);
       })},
      {"LBP grids 5x6 + 3x3 + 2x2 + 1x1", cached([&, ex = pp::LbpExtractor(pp::Target::Face, {{5, 6}, {3, 3}, {2, 2}, {1, 1}})](
                                                    int s, int i) { return ex.extract(crop(s, i)); })},
      {"LBP grids 3x3 + 1x1", cached([&, ex = pp::LbpExtractor(pp::Target::Face, {{3, 3}, {1, 1}})](int s, int i) {
         return ex.extract(crop(s, i));
       })},
  };
  for (bool shipped : {false, true})
    for (int h : {1, 2, 3}) {
      auto ds = draws(people(1, 10), h, shipped ? 0 : 5, kDraws, 100u + static_cast<unsigned>(h));
      if (shipped)
        for (Draw& d : ds) d.cohort = people(11, 20);
      for (const Variant& v : vs) {
        const Figures f = run((std::string(shipped ? "development, cohort s11-s20, " : "development, ") + v.what).c_str(),
                              ds, {}, {}, false, v.source);
        if (&v == &vs.front() && !shipped) {  // as people.HouseholdProtocol.DevelopmentSweep's default
          EXPECT_GE(f.known_mean, 93.0) << h;
          EXPECT_GE(f.stranger_mean, 89.0) << h;
        }
      }
    }
  // Measured 2026-12-17 (docs/people.md, "Other features"): no variant beats
  // the shipped features on both designs and the worst draws; the blurred
  // crop comes nearest (better means, worst rejection 80 / 75 % at 2 / 3
  // people in the first design against 93.3 / 90 %).
}

}  // namespace

namespace {

// The face-embedding network (ResnetExtractor, issue #18) on the
// development draws only: how the crop is made square, and the cohort
// rule's detector and cohort_far for its distance scale. Prints the table
// (docs/people.md, "A face embedding network") and checks that the chosen
// setting (side 1.15, centre 0.65, cluster-ratio, cohort_far 0.01) meets
// the targets there, as it had to to be chosen.
TEST(HouseholdProtocol, ResnetInputAndRuleOnTheDevelopmentDraws) {
  HESTIA_REQUIRE_ORL();
  HESTIA_REQUIRE_FACE_MODEL();
  for (int h : {1, 2, 3}) {
    const auto ds = draws(people(1, 10), h, 5, kDraws, 100u + static_cast<unsigned>(h));
    for (double side : {0.85, 1.0, 1.15, 1.3})
      for (double cy : {0.55, 0.65, 0.7, 0.75}) {
        const pp::SquareFraming framing{side, cy};
        const Source src = [framing](int s, int i) { return resnet_feature(s, i, framing); };
        char name[64];
        std::snprintf(name, sizeof name, "development, resnet side %.2f y %.2f", side, cy);
        for (auto c1 : {pp::OutlierMethod::Distance, pp::OutlierMethod::ClusterRatio})
          for (double far : {0.01, 0.02, 0.05})
            run(name, ds, options(c1, pp::ThresholdRule::Cohort, far, false), {}, false, src);
      }
    // Measured: 100 / 96.2, 99.0 / 95.3, 97.3 / 97.5 % (worst draws 100 / 85,
    // 90 / 86.7, 93.3 / 80).
    const Figures f = run("development, resnet chosen", ds, resnet_options(), {}, false,
                          [](int s, int i) { return resnet_feature(s, i); });
    EXPECT_GE(f.known_mean, 96.5) << h;
    EXPECT_GE(f.stranger_mean, 94.5) << h;
    EXPECT_GE(f.known_min, 89.0) << h;
    EXPECT_GE(f.stranger_min, 79.0) << h;
  }
}

}  // namespace

namespace {

// The face-embedding network with the cohort rule's other decisions
// (issue #18, fifth pass), on the development people only, in both
// development designs: household_test's development draws (s01-s10,
// cohort 5 of them, households of 1-3) and the shipped cohort's (cohort
// s11-s20, as data/people/cohort; households of 1-5 and the strangers from
// s01-s10, so 5 people leave 5 strangers). The rules: the distance and
// cluster-ratio detectors with one threshold or one per enrolled person,
// and the distance detector's score normalised by the cohort (ratio to the
// nearest cohort person, T-norm). Prints the table of docs/people.md ("The
// net's decision, again"); asserts only that the shipped decision is
// among those measured, at the figures its choice was made on.
TEST(HouseholdProtocol, ResnetDecisionRulesOnTheDevelopmentPeople) {
  HESTIA_REQUIRE_ORL();
  HESTIA_REQUIRE_FACE_MODEL();
  const Source src = [](int s, int i) { return resnet_feature(s, i); };
  struct Rule {
    const char* what;
    pp::OutlierMethod c1;
    bool per_person;
    pp::CohortNorm norm;
  };
  const std::vector<Rule> rules{
      {"cluster-ratio, one threshold", pp::OutlierMethod::ClusterRatio, false, pp::CohortNorm::None},
      {"cluster-ratio, per person", pp::OutlierMethod::ClusterRatio, true, pp::CohortNorm::None},
      {"distance, one threshold", pp::OutlierMethod::Distance, false, pp::CohortNorm::None},
      {"distance, per person", pp::OutlierMethod::Distance, true, pp::CohortNorm::None},
      {"distance, ratio to the nearest cohort person", pp::OutlierMethod::Distance, false, pp::CohortNorm::Ratio},
      {"distance, ratio, per person", pp::OutlierMethod::Distance, true, pp::CohortNorm::Ratio},
      {"distance, T-norm", pp::OutlierMethod::Distance, false, pp::CohortNorm::TNorm},
      {"distance, T-norm, per person", pp::OutlierMethod::Distance, true, pp::CohortNorm::TNorm},
  };
  Figures shipped_rule;
  for (bool shipped : {false, true})
    for (int h = 1; h <= (shipped ? 5 : 3); ++h) {
      auto ds = draws(people(1, 10), h, shipped ? 0 : 5, kDraws, 100u + static_cast<unsigned>(h));
      if (shipped)
        for (Draw& d : ds) d.cohort = people(11, 20);
      for (const Rule& r : rules)
        for (double far : {0.005, 0.01, 0.02, 0.05}) {
          const std::string what =
              std::string(shipped ? "development, cohort s11-s20, resnet, " : "development, resnet, ") + r.what;
          const Figures f = run(what.c_str(), ds, options(r.c1, pp::ThresholdRule::Cohort, far, r.per_person, r.norm),
                                {}, false, src);
          if (!shipped && h == 1 && r.c1 == pp::OutlierMethod::ClusterRatio && !r.per_person && far == 0.01)
            shipped_rule = f;
        }
    }
  // As ResnetInputAndRuleOnTheDevelopmentDraws measured for h = 1.
  EXPECT_GE(shipped_rule.known_mean, 96.5);
  EXPECT_GE(shipped_rule.stranger_mean, 94.5);
}

}  // namespace

namespace {

// Issue #18, sixth pass (2026-12-25): every photo (enrolment, cohort,
// held-out, strangers) cut as the face detector cuts a face in a whole
// frame (photo_as_detected), against the aligned crops, and the two
// descriptors added ("both"); the net's shipped rule (cluster-ratio, one
// threshold) at three cohort_far values; both development designs. Prints
// the table of docs/people.md ("Every photo through the detector");
// asserts that the choice made on it (detected, 0.005) meets the issue's
// targets at every size of the shipped cohort's design, as it must have to
// be chosen.
TEST(HouseholdProtocol, ResnetFramingsOnTheDevelopmentPeople) {
  HESTIA_REQUIRE_ORL();
  HESTIA_REQUIRE_FACE_MODEL();
  const Source detected = [](int s, int i) { return resnet_detected_feature(s, i); };
  const Source aligned = [](int s, int i) { return resnet_feature(s, i); };
  const Source both = [&](int s, int i) {
    pp::Feature a = resnet_feature(s, i), d = detected(s, i);
    double n = 0;
    for (std::size_t k = 0; k < a.size(); ++k) { a[k] += d[k]; n += double(a[k]) * a[k]; }
    for (float& v : a) v = static_cast<float>(v / std::sqrt(n));
    return a;
  };
  for (bool shipped : {false, true})
    for (int h = 1; h <= (shipped ? 5 : 3); ++h) {
      auto ds = draws(people(1, 10), h, shipped ? 0 : 5, kDraws, 100u + static_cast<unsigned>(h));
      if (shipped)
        for (Draw& d : ds) d.cohort = people(11, 20);
      for (double far : {0.005, 0.01, 0.02}) {
        const auto o = options(pp::OutlierMethod::ClusterRatio, pp::ThresholdRule::Cohort, far, false);
        run(shipped ? "development, cohort s11-s20, aligned" : "development, aligned", ds, o, {}, false, aligned);
        const Figures f =
            run(shipped ? "development, cohort s11-s20, detected" : "development, detected", ds, o, {}, false, detected);
        run(shipped ? "development, cohort s11-s20, both" : "development, both", ds, o, {}, false, both);
        if (shipped && far == 0.005) {
          SCOPED_TRACE(h);
          EXPECT_GE(f.known_mean, 95.0);
          EXPECT_GE(f.stranger_mean, 90.0);
          EXPECT_GE(f.known_min, 85.0);
          EXPECT_GE(f.stranger_min, 80.0);
        }
      }
    }
}

}  // namespace

