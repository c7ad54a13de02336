// Issue #8's accuracy protocol on real faces (AT&T/ORL): enrol s01-s15 with
// images 1-7, identify images 8-10, present s16-s20 as unknown. The
// figures asserted are a few points below those measured (docs/people.md),
// so that a regression fails.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "hestia/perception/people/detect.hpp"
#include "hestia/perception/people/features.hpp"
#include "hestia/perception/people/recognizer.hpp"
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

pp::Feature feature(int s, int i) {
  static const pp::LbpExtractor ex;
  return ex.extract(pp::aligned_crop(pp::read_image(orl_image(s, i)), pp::Target::Face));
}

Figures run(pp::OutlierMethod c1) {
  pp::RecognizerOptions o;
  o.c1 = c1;
  pp::Recognizer r(o);
  for (int s = 1; s <= 15; ++s) {
    std::vector<pp::Feature> train;
    for (int i = 1; i <= 7; ++i) train.push_back(feature(s, i));
    r.add(orl_name(s), train);
  }
  Figures f;
  for (int s = 1; s <= 15; ++s)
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
  for (int s = 16; s <= 20; ++s)
    for (int i = 1; i <= 10; ++i) {
      const pp::Identity id = r.identify(feature(s, i));
      ++f.unknown_total;
      f.unknown_rejected += !id.known;
      EXPECT_EQ(id.known, id.person.has_value());
    }
  std::printf("%s: C2 alone %d/%d; known %d correct, %d rejected, %d wrong; unknown %d/%d rejected\n",
              pp::to_string(c1), f.c2_correct, f.known_total, f.known_correct, f.known_rejected, f.known_wrong,
              f.unknown_rejected, f.unknown_total);
  return f;
}

TEST(Protocol, DefaultClusterDetectorMeetsTheTargets) {
  HESTIA_REQUIRE_ORL();
  const Figures f = run(pp::OutlierMethod::Cluster);
  EXPECT_EQ(f.known_total, 45);
  EXPECT_EQ(f.unknown_total, 50);
  // Measured: C2 alone 97.8 % (44/45); with C1 88.9 % (40/45: 5
  // rejected, 0 wrong) known and 100 % (50/50) unknown rejected.
  EXPECT_GE(f.c2(), 95.0);
  EXPECT_GE(f.known(), 86.0) << f.known_rejected << " rejected, " << f.known_wrong << " wrong";
  EXPECT_GE(f.unknown(), 96.0);
}

TEST(Protocol, LofDetectorAsMeasured) {
  HESTIA_REQUIRE_ORL();
  const Figures f = run(pp::OutlierMethod::Lof);
  // Measured: 95.6 % known (43/45: 1 rejected, 1 wrong), 56 % unknown
  // rejected (28/50): LOF keeps the known, lets the unknown through.
  EXPECT_GE(f.known(), 92.0);
  EXPECT_GE(f.unknown(), 50.0);
}

TEST(Protocol, WithoutC1EveryUnknownIsMistakenForSomeone) {
  HESTIA_REQUIRE_ORL();
  const Figures f = run(pp::OutlierMethod::None);
  EXPECT_GE(f.known(), 95.0);
  EXPECT_EQ(f.unknown_rejected, 0);
}

}  // namespace
