// pp::cohort_features (issue #18): the background cohort's features, and
// their cache between runs. On a copy of part of the bundled cohort
// (data/people/cohort) in a temporary folder, with the LBP features (no
// model file needed; the cache is the same for every extractor).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "hestia/perception/people/cohort.hpp"
#include "hestia/perception/people/features.hpp"

namespace {

namespace fs = std::filesystem;
namespace pp = hestia::perception::people;

class CohortCache : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("hestia-cohort-" + std::to_string(::getpid()) + "-" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    cohort_ = root_ / "cohort";
    cache_ = root_ / "cache";
    make_cohort(cohort_, {"s11", "s12"}, 3);
  }
  void TearDown() override { fs::remove_all(root_); }

  void make_cohort(const fs::path& dir, std::initializer_list<const char*> people, int images) {
    const fs::path bundled = fs::path(HESTIA_SOURCE_DIR) / "data" / "people" / "cohort";
    for (const char* p : people) {
      fs::create_directories(dir / p);
      for (int i = 1; i <= images; ++i)
        fs::copy_file(bundled / p / (std::to_string(i) + ".pgm"), dir / p / (std::to_string(i) + ".pgm"));
    }
  }
  int cache_files() const {
    int n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(cache_, ec)) n += e.path().extension() == ".bin";
    return n;
  }

  fs::path root_, cohort_, cache_;
  const pp::LbpExtractor lbp_;
};

TEST_F(CohortCache, SecondReadComesFromTheCacheWithTheSameFeatures) {
  bool cached = true;
  const pp::CohortFeatures fresh = pp::cohort_features(cohort_, lbp_, pp::Target::Face, cache_, &cached);
  EXPECT_FALSE(cached);
  ASSERT_EQ(fresh.size(), 2u);
  EXPECT_EQ(fresh.at("s11").size(), 3u);
  EXPECT_EQ(cache_files(), 1);
  const pp::CohortFeatures again = pp::cohort_features(cohort_, lbp_, pp::Target::Face, cache_, &cached);
  EXPECT_TRUE(cached);
  EXPECT_EQ(again, fresh);  // bit for bit
  // Without a cache: the same features, computed.
  EXPECT_EQ(pp::cohort_features(cohort_, lbp_, pp::Target::Face, {}, &cached), fresh);
  EXPECT_FALSE(cached);
}

TEST_F(CohortCache, AnEditedCohortAnotherExtractorOrADamagedCacheIsNotRead) {
  bool cached = false;
  const pp::CohortFeatures fresh = pp::cohort_features(cohort_, lbp_, pp::Target::Face, cache_, &cached);
  // An image replaced by another (a newer modification time, another size).
  fs::copy_file(cohort_ / "s12" / "1.pgm", cohort_ / "s11" / "3.pgm", fs::copy_options::overwrite_existing);
  fs::last_write_time(cohort_ / "s11" / "3.pgm", fs::file_time_type::clock::now() + std::chrono::seconds(5));
  const pp::CohortFeatures edited = pp::cohort_features(cohort_, lbp_, pp::Target::Face, cache_, &cached);
  EXPECT_FALSE(cached);
  EXPECT_EQ(edited.at("s11")[2], fresh.at("s12")[0]);
  // Another extractor (other grids: other features, other length).
  const pp::LbpExtractor coarse(pp::Target::Face, {{3, 3}, {1, 1}});
  const pp::CohortFeatures other = pp::cohort_features(cohort_, coarse, pp::Target::Face, cache_, &cached);
  EXPECT_FALSE(cached);
  EXPECT_NE(other.at("s11")[0].size(), fresh.at("s11")[0].size());
  // Every cache file cut short, or its bytes changed: recomputed, and right.
  for (const auto& e : fs::directory_iterator(cache_)) fs::resize_file(e.path(), fs::file_size(e.path()) - 7);
  EXPECT_EQ(pp::cohort_features(cohort_, lbp_, pp::Target::Face, cache_, &cached), edited);
  EXPECT_FALSE(cached);
  EXPECT_EQ(pp::cohort_features(cohort_, lbp_, pp::Target::Face, cache_, &cached), edited);
  EXPECT_TRUE(cached);  // rewritten whole
}

// Cut as a face detector would cut them (photo_as_detected): other
// features, cached apart from the aligned ones and from another detector's.
TEST_F(CohortCache, FacesCutByADetectorAreCachedApart) {
  bool cached = true;
  const pp::CohortFeatures aligned = pp::cohort_features(cohort_, lbp_, pp::Target::Face, cache_, &cached);
  const pp::FaceDetector faces;
  const pp::CohortFeatures detected = pp::cohort_features(cohort_, lbp_, pp::Target::Face, cache_, &cached, &faces);
  EXPECT_FALSE(cached);
  EXPECT_EQ(cache_files(), 2);
  ASSERT_EQ(detected.at("s11").size(), 3u);
  EXPECT_NE(detected.at("s11")[0], aligned.at("s11")[0]);
  EXPECT_EQ(detected.at("s11")[0],
            lbp_.extract(pp::photo_as_detected(pp::read_image(cohort_ / "s11" / "1.pgm"), faces)));
  EXPECT_EQ(pp::cohort_features(cohort_, lbp_, pp::Target::Face, cache_, &cached, &faces), detected);
  EXPECT_TRUE(cached);
  const pp::FaceDetector stricter(pp::FaceDetector::default_cascade(), {1.1, 6});
  (void)pp::cohort_features(cohort_, lbp_, pp::Target::Face, cache_, &cached, &stricter);
  EXPECT_FALSE(cached);
  EXPECT_THROW((void)pp::cohort_features(cohort_, lbp_, pp::Target::Body, cache_, &cached, &faces), pp::PeopleError);
}

TEST_F(CohortCache, KeepsAtMostEightCachesAndNeedsNoWritableFolder) {
  for (int k = 0; k < 11; ++k) {
    const fs::path dir = root_ / ("cohort" + std::to_string(k));
    make_cohort(dir, {"s13"}, 1 + k % 3);
    (void)pp::cohort_features(dir, lbp_, pp::Target::Face, cache_);
  }
  EXPECT_EQ(cache_files(), static_cast<int>(pp::kMaxCacheFiles));
  // A cache "folder" that is a file: no cache, the features all the same.
  const fs::path blocked = root_ / "not-a-folder";
  std::ofstream(blocked) << "x";
  bool cached = true;
  const auto c = pp::cohort_features(cohort_, lbp_, pp::Target::Face, blocked, &cached);
  EXPECT_FALSE(cached);
  EXPECT_EQ(c, pp::cohort_features(cohort_, lbp_, pp::Target::Face));
}

TEST_F(CohortCache, AnUnreadableImageIsAPeopleErrorNamingIt) {
  std::ofstream(cohort_ / "s12" / "broken.pgm") << "P5 not an image";
  try {
    (void)pp::cohort_features(cohort_, lbp_, pp::Target::Face, cache_);
    FAIL() << "no error";
  } catch (const pp::PeopleError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.pgm"), std::string::npos) << e.what();
  }
  EXPECT_EQ(cache_files(), 0);
}

}  // namespace
