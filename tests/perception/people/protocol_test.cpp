// Issue #8's accuracy protocol on real faces (AT&T/ORL): enrol s01-s15 with
// images 1-7, identify images 8-10, present s16-s20 as unknown. Every
// choice (features, detector, threshold rule) was made on the development
// split (s01-s10 enrolled with images 1-7, their images 8-10 as known,
// s11-s15 as unknown), never on s16-s20 (docs/people.md). The figures
// asserted are a few points below those measured, so that a regression
// fails.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <utility>
#include <string>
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

struct Figures {
  int known_total = 0, c2_correct = 0, known_correct = 0, known_rejected = 0, known_wrong = 0;
  int unknown_total = 0, unknown_rejected = 0;
  double c2() const { return 100.0 * c2_correct / known_total; }
  double known() const { return 100.0 * known_correct / known_total; }
  double unknown() const { return 100.0 * unknown_rejected / unknown_total; }
};

struct Split {
  const char* name;
  int enrolled_last;  // s01..this enrolled with images 1-7, their 8-10 known
  int unknown_first, unknown_last;  // all 10 images of these, never enrolled
};
constexpr Split kProtocol{"protocol", 15, 16, 20};
constexpr Split kDevelopment{"development", 10, 11, 15};

Figures run(const Split& split, pp::OutlierMethod c1, pp::ThresholdRule rule = pp::ThresholdRule::Impostor,
            const pp::FeatureExtractor* extractor = nullptr) {
  static const pp::LbpExtractor default_extractor;
  const pp::FeatureExtractor& ex = extractor ? *extractor : default_extractor;
  // Features of each extractor computed once (the sweep runs many detectors).
  static std::map<std::string, std::map<std::pair<int, int>, pp::Feature>> cache;
  auto& mine = cache[ex.id()];
  auto feature = [&](int s, int i) -> const pp::Feature& {
    auto it = mine.find({s, i});
    if (it == mine.end())
      it = mine.emplace(std::pair{s, i}, ex.extract(pp::aligned_crop(pp::read_image(orl_image(s, i)), pp::Target::Face)))
               .first;
    return it->second;
  };
  pp::RecognizerOptions o;
  o.c1 = c1;
  o.rule = rule;
  pp::Recognizer r(o);
  for (int s = 1; s <= split.enrolled_last; ++s) {
    std::vector<pp::Feature> train;
    for (int i = 1; i <= 7; ++i) train.push_back(feature(s, i));
    r.add(orl_name(s), train);
  }
  Figures f;
  for (int s = 1; s <= split.enrolled_last; ++s)
    for (int i = 8; i <= 10; ++i) {
      const pp::Identity id = r.identify(feature(s, i));
      ++f.known_total;
      f.c2_correct += id.nearest == orl_name(s);
      if (!id.known)
        ++f.known_rejected;
      else if (*id.person == orl_name(s))
        ++f.known_correct;
      else
        ++f.known_wrong;
    }
  for (int s = split.unknown_first; s <= split.unknown_last; ++s)
    for (int i = 1; i <= 10; ++i) {
      const pp::Identity id = r.identify(feature(s, i));
      ++f.unknown_total;
      f.unknown_rejected += !id.known;
      EXPECT_EQ(id.known, id.person.has_value());
    }
  std::printf("%s, %s, %s, %s rule: C2 alone %d/%d; known %d correct, %d rejected, %d wrong; unknown %d/%d rejected\n",
              split.name, ex.id().c_str(), pp::to_string(c1), rule == pp::ThresholdRule::Impostor ? "impostor" : "genuine",
              f.c2_correct, f.known_total, f.known_correct, f.known_rejected, f.known_wrong, f.unknown_rejected,
              f.unknown_total);
  return f;
}

struct AtLeast {
  double c2, known, unknown;  // percent
};

// The default pipeline on `split`, which has `known_total` known faces and
// 50 unknown ones.
void expect_default(const Split& split, int known_total, const AtLeast& min) {
  const Figures f = run(split, pp::OutlierMethod::ClusterRatio);
  EXPECT_EQ(f.known_total, known_total);
  EXPECT_EQ(f.unknown_total, 50);
  EXPECT_GE(f.c2(), min.c2);
  EXPECT_GE(f.known(), min.known) << f.known_rejected << " rejected, " << f.known_wrong << " wrong";
  EXPECT_GE(f.unknown(), min.unknown);
}

// The development split, where the choices were made: the default
// (pyramid LBP, cluster-ratio, impostor threshold) meets both targets
// there, as it must to have been chosen.
TEST(Protocol, DevelopmentSplitAsMeasured) {
  HESTIA_REQUIRE_ORL();
  // Measured: C2 100 % (30/30); known 96.7 % (29/30: 1 rejected), unknown
  // 98 % (49/50) rejected.
  expect_default(kDevelopment, 30, {95.0, 93.0, 94.0});
  for (auto c1 : {pp::OutlierMethod::Cluster, pp::OutlierMethod::Lof, pp::OutlierMethod::Distance})
    run(kDevelopment, c1);
  run(kDevelopment, pp::OutlierMethod::Cluster, pp::ThresholdRule::Genuine);
  run(kDevelopment, pp::OutlierMethod::ClusterRatio, pp::ThresholdRule::Genuine);
  run(kDevelopment, pp::OutlierMethod::Lof, pp::ThresholdRule::Genuine);
  run(kDevelopment, pp::OutlierMethod::Distance, pp::ThresholdRule::Genuine);
}

// How the choices were made, on the development split only: pyramids of
// LBP grids x detectors x threshold rules (docs/people.md's table). The
// default must beat the previous one (v1's single 5 x 6 grid, cluster,
// genuine rule) there.
TEST(Protocol, DevelopmentSweep) {
  HESTIA_REQUIRE_ORL();
  using G = std::vector<cv::Size>;
  const std::vector<G> pyramids{{{5, 6}}, {{4, 5}}, {{5, 6}, {2, 2}}, {{5, 6}, {3, 3}}, {{5, 6}, {7, 8}},
                                {{5, 6}, {3, 3}, {1, 1}}};
  double previous = 0, chosen = 0;
  for (const G& g : pyramids) {
    const pp::LbpExtractor ex(pp::Target::Face, g);
    for (auto c1 : {pp::OutlierMethod::ClusterRatio, pp::OutlierMethod::Cluster, pp::OutlierMethod::Distance})
      for (auto rule : {pp::ThresholdRule::Impostor, pp::ThresholdRule::Genuine}) {
        const Figures f = run(kDevelopment, c1, rule, &ex);
        const double both = f.known() + f.unknown();
        if (g.size() == 1 && g[0] == cv::Size(5, 6) && c1 == pp::OutlierMethod::Cluster &&
            rule == pp::ThresholdRule::Genuine)
          previous = both;
        // The choice among the rules that need no cohort (issue #8's default).
        if (ex.id() == pp::LbpExtractor().id() && c1 == pp::OutlierMethod::ClusterRatio && rule == pp::ThresholdRule::Impostor)
          chosen = both;
      }
  }
  EXPECT_GT(chosen, previous);
}

TEST(Protocol, DefaultDetectorMeetsTheTargets) {
  HESTIA_REQUIRE_ORL();
  // Measured: C2 alone 100 % (45/45); with C1 97.8 % (44/45: 1 rejected,
  // 0 wrong) known and 90 % (45/50) unknown rejected.
  expect_default(kProtocol, 45, {95.0, 93.0, 86.0});
}

TEST(Protocol, ClusterDetectorAsMeasured) {
  HESTIA_REQUIRE_ORL();
  // Measured: impostor rule 93.3 % known (42/45), 94 % unknown rejected
  // (47/50); genuine rule 91.1 % (41/45), 100 %.
  Figures f = run(kProtocol, pp::OutlierMethod::Cluster);
  EXPECT_GE(f.known(), 89.0);
  EXPECT_GE(f.unknown(), 90.0);
  f = run(kProtocol, pp::OutlierMethod::Cluster, pp::ThresholdRule::Genuine);
  EXPECT_GE(f.known(), 86.0);
  EXPECT_GE(f.unknown(), 96.0);
}

TEST(Protocol, LofDetectorAsMeasured) {
  HESTIA_REQUIRE_ORL();
  // Measured with the genuine rule: 97.8 % known (44/45: 1 rejected), 68 %
  // unknown rejected (34/50): LOF keeps the known, lets the unknown
  // through. With the impostor rule: 71.1 % (32/45), 96 % (48/50).
  Figures f = run(kProtocol, pp::OutlierMethod::Lof, pp::ThresholdRule::Genuine);
  EXPECT_GE(f.known(), 93.0);
  EXPECT_GE(f.unknown(), 62.0);
  f = run(kProtocol, pp::OutlierMethod::Lof);
  EXPECT_GE(f.known(), 66.0);
  EXPECT_GE(f.unknown(), 90.0);
}

TEST(Protocol, WithoutC1EveryUnknownIsMistakenForSomeone) {
  HESTIA_REQUIRE_ORL();
  const Figures f = run(kProtocol, pp::OutlierMethod::None);
  EXPECT_GE(f.known(), 95.0);
  EXPECT_EQ(f.unknown_rejected, 0);
}

// The previous default, in the same run: one 5 x 6 LBP grid (extractor
// v1's features), the cluster detector, the genuine rule. Measured 88.9 %
// known (40/45: 5 rejected), 100 % unknown rejected.
TEST(Protocol, PreviousDefaultAsMeasured) {
  HESTIA_REQUIRE_ORL();
  const pp::LbpExtractor v1(pp::Target::Face, {{5, 6}});
  const Figures f = run(kProtocol, pp::OutlierMethod::Cluster, pp::ThresholdRule::Genuine, &v1);
  EXPECT_GE(f.known(), 84.0);
  EXPECT_GE(f.unknown(), 96.0);
}

// Issue #8's protocol with the face-embedding network (issue #18), the
// impostor rule as for LBP (no cohort). Development split first, then the
// protocol; only the figures are asserted, a few points below measured.
TEST(Protocol, ResnetAsMeasured) {
  HESTIA_REQUIRE_ORL();
  HESTIA_REQUIRE_FACE_MODEL();
  const pp::ResnetExtractor ex(hestia::testing::face_model_dir());
  for (auto c1 : {pp::OutlierMethod::ClusterRatio, pp::OutlierMethod::Distance}) run(kDevelopment, c1, pp::ThresholdRule::Impostor, &ex);
  const Figures f = run(kProtocol, pp::OutlierMethod::ClusterRatio, pp::ThresholdRule::Impostor, &ex);
  run(kProtocol, pp::OutlierMethod::Distance, pp::ThresholdRule::Impostor, &ex);
  // Measured: C2 44/45; known 43 correct, 1 rejected, 1 wrong (95.6 %);
  // unknown 47/50 rejected (94 %). LBP: 45/45; 44 correct; 45/50.
  EXPECT_EQ(f.known_total, 45);
  EXPECT_GE(f.c2(), 95.0);
  EXPECT_GE(f.known(), 93.0);
  EXPECT_GE(f.unknown(), 92.0);
}

}  // namespace
