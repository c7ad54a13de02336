// End-to-end: the real `hestia people` commands on AT&T/ORL faces, with a
// state file in the test's folder: enrol, identify (text, --json, --room),
// list, forget, and proof from the raw bytes of the database and its -wal
// file (and from the sqlite3 shell) that a forgotten person's name is gone.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "face_model.hpp"
#include "orl.hpp"
#include "run_hestia.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using hestia::testing::orl_image;
using hestia::testing::slurp;

struct Result {
  int code = -1;
  std::string out, err;
};

unsigned mode_of(const fs::path& p) {
  struct stat st {};
  if (::stat(p.c_str(), &st) != 0) return 0;
  return st.st_mode & 07777;
}

std::vector<json> json_lines(const std::string& text) {
  std::vector<json> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(json::parse(line));
  return out;
}

class PeopleCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hestia_people_e2e_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    state_ = dir_ / "state.db";
    // identify caches the cohort's features (pp::cohort_features): here in
    // the test's own folder, never in the user's ~/.cache.
    ::setenv("HESTIA_CACHE_DIR", (dir_ / "cache").c_str(), 1);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Result run(const std::string& bin, std::vector<std::string> args, const fs::path& input = "/dev/null",
             const std::vector<std::string>& env = {}) {
    const auto r = ::hestia::testing::run_program(bin, std::move(args), dir_, input, env);
    if (!r.started) ADD_FAILURE() << "cannot start " << bin;
    return {r.code, r.out, r.err};
  }
  Result hestia(std::vector<std::string> args) {
    args.push_back("--state");
    args.push_back(state_.string());
    return run(HESTIA_BIN, std::move(args));
  }
  // The same with extra environment entries (NAME=value).
  Result hestia_env(std::vector<std::string> args, const std::vector<std::string>& env) {
    args.push_back("--state");
    args.push_back(state_.string());
    return run(HESTIA_BIN, std::move(args), "/dev/null", env);
  }
  // enroll ID with ORL subject s, images first..last, --aligned.
  Result enroll(const std::string& id, int s, int first = 1, int last = 7, std::vector<std::string> extra = {}) {
    std::vector<std::string> args{"people", "enroll", id};
    for (int i = first; i <= last; ++i) args.push_back(orl_image(s, i).string());
    args.push_back("--aligned");
    args.insert(args.end(), extra.begin(), extra.end());
    return hestia(args);
  }
  // ORL subject s's image i, scaled x 1.5 into a 400 x 300 grey picture
  // (x 120 + 10 i, y 50): a face the cascade finds in a larger frame.
  std::string picture(int s, int i) const {
    cv::Mat canvas(300, 400, CV_8UC3, cv::Scalar(90, 90, 90)), big;
    cv::resize(cv::imread(orl_image(s, i).string()), big, cv::Size(), 1.5, 1.5);
    big.copyTo(canvas(cv::Rect(120 + 10 * i, 50, big.cols, big.rows)));
    const fs::path p = dir_ / ("s" + std::to_string(s) + "_" + std::to_string(i) + ".png");
    cv::imwrite(p.string(), canvas);
    return p.string();
  }

  fs::path dir_, state_;
};

// The cohort's features are extracted once and read back on later runs
// (1.1 s of face-net work per identify otherwise): the answers are the
// same, one cache file is kept, and HESTIA_CACHE_DIR=off keeps none.
TEST_F(PeopleCli, IdentifyCachesTheCohortsFeaturesBetweenRuns) {
  HESTIA_REQUIRE_ORL();
  ASSERT_EQ(enroll("s01", 1, 1, 5).code, 0);
  const std::vector<std::string> ask{"people", "identify", hestia::testing::orl_image(1, 8).string(),
                                     hestia::testing::orl_image(2, 1).string(), "--aligned", "--json"};
  auto count_caches = [&] {
    int n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir_ / "cache", ec)) n += e.path().extension() == ".bin";
    return n;
  };
  const Result first = hestia(ask);
  ASSERT_EQ(first.code, 0) << first.err;
  EXPECT_EQ(count_caches(), 1);
  const Result second = hestia(ask);
  ASSERT_EQ(second.code, 0) << second.err;
  EXPECT_EQ(json_lines(second.out), json_lines(first.out));
  EXPECT_EQ(count_caches(), 1);
  fs::remove_all(dir_ / "cache");
  const Result off = hestia_env(ask, {"HESTIA_CACHE_DIR=off"});
  ASSERT_EQ(off.code, 0) << off.err;
  EXPECT_EQ(json_lines(off.out), json_lines(first.out));
  EXPECT_FALSE(fs::exists(dir_ / "cache"));
}

// quintessa is ORL s03: s01, the first subject, is one the cohort rule
// rejects (its images 8-10 score 1.05-1.12, docs/people.md).
TEST_F(PeopleCli, EnrolIdentifyListAndTheConsole) {
  HESTIA_REQUIRE_ORL();
  auto r = enroll("quintessa", 3, 1, 7, {"--name", "Quintessa Vole", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_EQ(j["person"], "quintessa");
  EXPECT_EQ(j["name"], "Quintessa Vole");
  EXPECT_EQ(j["samples"], 7);
  EXPECT_EQ(j["images_kept"], false);
  EXPECT_GE(j["update_ms"].get<double>(), 0.0);
  EXPECT_EQ(mode_of(state_), 0600u);  // created by the enrolment
  r = enroll("s02", 2);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("enrolled s02: 7 samples"), std::string::npos) << r.out;

  // Identify: text, then --json (one object per face and line).
  r = hestia({"people", "identify", orl_image(2, 9).string(), "--aligned"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("s02"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[0,0,92,112]"), std::string::npos) << r.out;
  r = hestia({"people", "identify", orl_image(3, 8).string(), orl_image(2, 10).string(), "--aligned", "--json"});
  EXPECT_EQ(r.code, 0) << r.err;
  const auto lines = json_lines(r.out);
  ASSERT_EQ(lines.size(), 2u) << r.out;
  EXPECT_EQ(lines[0]["person"], "quintessa");
  EXPECT_EQ(lines[0]["name"], "Quintessa Vole");
  EXPECT_EQ(lines[0]["known"], true);
  EXPECT_LE(lines[0]["score"].get<double>(), 1.0);
  EXPECT_EQ(lines[0]["box"], json::array({0, 0, 92, 112}));
  EXPECT_TRUE(lines[0]["warning"].is_null());
  EXPECT_EQ(lines[1]["person"], "s02");

  r = hestia({"people", "list", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  j = json::parse(r.out);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["person"], "quintessa");
  EXPECT_EQ(j[0]["samples"], 7);
  // When enrolled: ISO 8601 UTC, as every time in JSON (docs/json.md).
  EXPECT_TRUE(std::regex_match(j[0]["enrolled"].get<std::string>(),
                               std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d(\.\d{1,3})?Z)")))
      << j[0];

  // The console's `people` command shows enrolled people.
  std::ofstream(dir_ / "script.txt") << "people\n";
  r = run(HESTIA_BIN, {"console", "--state", state_.string()}, dir_ / "script.txt");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("quintessa"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Quintessa Vole"), std::string::npos) << r.out;
}

TEST_F(PeopleCli, SightingThenForgetLeavesNoNameInTheDbOrWal) {
  HESTIA_REQUIRE_ORL();
  // Distinctive names, so that finding them in the file's bytes means something.
  auto r = enroll("quintessa", 3, 1, 7, {"--name", "Quintessa Vole", "--keep-images"});
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(enroll("s02", 2, 1, 4).code, 0);
  // --room records a sighting the rules and `hestia state` see.
  r = hestia({"people", "identify", orl_image(3, 8).string(), "--aligned", "--room", "kitchen"});
  ASSERT_EQ(r.code, 0) << r.err;
  r = hestia({"query", "person(quintessa, N), person_location(quintessa, R, seen(_))", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  ASSERT_EQ(j.size(), 1u) << r.out;
  EXPECT_EQ(j[0]["R"], "kitchen");
  EXPECT_EQ(j[0]["N"], "Quintessa Vole");

  ASSERT_NE(slurp(state_).find("Quintessa Vole") + slurp(state_.string() + "-wal").find("Quintessa Vole"),
            2 * std::string::npos);
  r = hestia({"people", "forget", "quintessa", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  j = json::parse(r.out);
  EXPECT_EQ(j["samples"], 7);
  EXPECT_EQ(j["sightings"], 1);
  EXPECT_EQ(j["events"], 2);  // enrolled, seen
  for (const char* suffix : {"", "-wal"}) {
    const std::string bytes = slurp(state_.string() + suffix);
    EXPECT_EQ(bytes.find("quintessa"), std::string::npos) << suffix;
    EXPECT_EQ(bytes.find("Quintessa"), std::string::npos) << suffix;
  }
  // The sqlite3 shell agrees, and the log keeps only a nameless record.
  if (fs::exists("/usr/bin/sqlite3")) {
    auto q = run("/usr/bin/sqlite3", {state_.string(),
                                      "SELECT count(*) FROM person WHERE id = 'quintessa';"
                                      "SELECT count(*) FROM person_sample WHERE person = 'quintessa';"
                                      "SELECT count(*) FROM person_sample WHERE image IS NOT NULL;"
                                      "SELECT count(*) FROM event WHERE kind = 'person_forgotten' AND subject = '';"
                                      "SELECT count(*) FROM person_sample;"});
    // The 4 samples of the two people left, each image also cut as the face
    // detector cuts it (kb::kSecondFramingSuffix): 8 rows.
    EXPECT_EQ(q.out, "0\n0\n0\n1\n8\n") << q.err;
  }
  r = hestia({"log", "--json"});
  EXPECT_EQ(r.out.find("quintessa"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("person_forgotten"), std::string::npos);
  r = hestia({"query", "person(quintessa, _)"});
  EXPECT_EQ(r.code, 2) << r.out;
}

TEST_F(PeopleCli, UnknownPeopleAreRejectedWithExitCode2) {
  HESTIA_REQUIRE_ORL();
  for (int s = 1; s <= 3; ++s) ASSERT_EQ(enroll(hestia::testing::orl_name(s), s).code, 0);
  std::vector<std::string> args{"people", "identify", "--aligned", "--json"};
  for (int i = 1; i <= 10; ++i) args.push_back(orl_image(18, i).string());
  auto r = hestia(args);
  const auto lines = json_lines(r.out);
  ASSERT_EQ(lines.size(), 10u) << r.out << r.err;
  int rejected = 0;
  for (const auto& l : lines) {
    if (l["known"].get<bool>()) continue;
    ++rejected;
    EXPECT_TRUE(l["person"].is_null());
    EXPECT_GT(l["score"].get<double>(), 1.0);
  }
  EXPECT_GE(rejected, 8) << r.out;
  EXPECT_EQ(r.code, rejected == 10 ? 2 : 0);
}

TEST_F(PeopleCli, EnrolFromVideoWithFrameskip) {
  HESTIA_REQUIRE_ORL();
  const fs::path video = dir_ / "s05.avi";
  {
    cv::VideoWriter w(video.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, cv::Size(92, 112), true);
    ASSERT_TRUE(w.isOpened());
    for (int rep = 0; rep < 3; ++rep)
      for (int i = 1; i <= 7; ++i) w.write(cv::imread(orl_image(5, i).string(), cv::IMREAD_COLOR));
  }
  auto r = hestia({"people", "enroll", "s05", "--video", video.string(), "--frameskip", "2", "--aligned", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["video"]["frames_read"], 21);
  EXPECT_EQ(j["video"]["frames_used"], 11);
  // Frames 0, 2, ..., 20 show images 1, 3, 5, 7, 2, 4, 6, then 1, 3, 5, 7
  // again: the repeats are skipped as near-duplicates.
  EXPECT_EQ(j["samples"], 7);
  EXPECT_EQ(j["duplicates_skipped"], 4);
  r = hestia({"people", "list", "--json"});
  EXPECT_EQ(json::parse(r.out).at(0)["samples"], 7) << r.out;
}

// ORL faces scaled into larger pictures: the cascade finds them (those it
// misses are skipped with a warning), and identify reports boxes on them.
TEST_F(PeopleCli, DetectsFacesWithoutAligned) {
  HESTIA_REQUIRE_ORL();
  std::vector<std::string> args{"people", "enroll", "s04", "--json"};
  for (int i = 1; i <= 7; ++i) args.push_back(picture(4, i));
  auto r = hestia(args);
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_GE(j["samples"].get<int>(), 4) << r.out;
  EXPECT_EQ(j["samples"].get<int>() + j["images_skipped"].get<int>() + j["duplicates_skipped"].get<int>(), 7);
  r = hestia({"people", "identify", picture(4, 9), "--json"});
  const auto lines = json_lines(r.out);
  ASSERT_GE(lines.size(), 1u) << r.err;
  const auto& box = lines[0]["box"];
  EXPECT_GE(box[0].get<int>(), 120);  // on the pasted face (x 210..348, y 50..218)
  EXPECT_LE(box[0].get<int>() + box[2].get<int>(), 360);
  EXPECT_GE(box[1].get<int>(), 40);
  EXPECT_LE(box[1].get<int>() + box[3].get<int>(), 230);
  // A picture with no face: a clear error naming it, suggesting --aligned.
  const fs::path blank = dir_ / "blank.png";
  cv::imwrite(blank.string(), cv::Mat(200, 200, CV_8UC1, cv::Scalar(128)));
  r = hestia({"people", "identify", blank.string(), "--json"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("no face found in image '" + blank.string() + "'"), std::string::npos) << r.err;
  r = hestia({"people", "enroll", "s07", blank.string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("no face found in image '" + blank.string() + "'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--aligned"), std::string::npos) << r.err;
}

TEST_F(PeopleCli, InputErrorsHaveClearMessagesAndExitCodes) {
  HESTIA_REQUIRE_ORL();
  const std::string img = orl_image(1, 1).string();
  auto r = hestia({"people", "identify", img, "--aligned"});
  EXPECT_EQ(r.code, 2) << r.err;  // nobody enrolled
  EXPECT_NE(r.err.find("nobody is enrolled"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(state_));  // reading never creates the state file

  r = hestia({"people", "enroll", "Ana Garcia", img, "--aligned", "--json"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("'Ana Garcia' is not a person id"), std::string::npos) << r.err;
  EXPECT_EQ(json::parse(r.out)["error"], "bad_name");

  r = hestia({"people", "enroll", "ana", (dir_ / "missing.pgm").string(), "--aligned"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("missing.pgm' does not exist"), std::string::npos) << r.err;

  r = hestia({"people", "enroll", "ana", img, "--aligned", "--model", (dir_ / "absent.onnx").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("absent.onnx' does not exist"), std::string::npos) << r.err;
  std::ofstream(dir_ / "bad.onnx") << "not a model";
  r = hestia({"people", "enroll", "ana", img, "--aligned", "--model", (dir_ / "bad.onnx").string(), "--json"});
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(json::parse(r.out)["error"], "model_error");

  r = hestia({"people", "enroll", "ana", img, "--cascade", "/nonexistent.xml"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("/nonexistent.xml"), std::string::npos) << r.err;

  r = hestia({"people", "enroll", "ana"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("give images of the person"), std::string::npos) << r.err;

}

TEST_F(PeopleCli, ErrorsAfterEnrolment) {
  HESTIA_REQUIRE_ORL();
  const std::string img = orl_image(1, 1).string();
  ASSERT_EQ(enroll("ana", 1, 1, 3).code, 0);  // ana: the thesis house's person
  auto r = hestia({"people", "identify", img, "--aligned", "--room", "kitchn"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("did you mean kitchen"), std::string::npos) << r.err;
  r = hestia({"people", "identify", img, "--aligned", "--body"});
  EXPECT_EQ(r.code, 2);  // bodies: nobody enrolled with those features
  EXPECT_NE(r.err.find("other options"), std::string::npos) << r.err;

  // Forgetting a person the facts declare says the facts still do.
  r = hestia({"people", "forget", "ana"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.err.find("facts files still declare person(ana"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("3 samples"), std::string::npos) << r.out;
}

// Photos enrolled --aligned are also cut as the face detector cuts a face
// in a whole frame (docs/people.md, "Enrolment through the detector": 90.0
// -> 96.4 % of five people's frames named), and frames are compared with
// those; list counts each photo once. A state from before keeps working,
// compared as enrolled, with a note saying to enrol again.
TEST_F(PeopleCli, FramesAreComparedWithEachPhotoCutAsTheDetectorCutsIt) {
  HESTIA_REQUIRE_ORL();
  auto r = enroll("s04", 4, 1, 5, {"--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_EQ(j["samples"], 5);
  const std::string as_enrolled = j["extractor"], second = j["second_framing"];
  EXPECT_EQ(second, as_enrolled + "+detected");
  ASSERT_EQ(enroll("s07", 7, 1, 5).code, 0);
  r = hestia({"people", "list", "--json"});
  j = json::parse(r.out);
  ASSERT_EQ(j.size(), 2u) << r.out;
  EXPECT_EQ(j[0]["samples"], 5) << r.out;
  EXPECT_EQ(j[0]["extractors"], json::array({as_enrolled, second})) << r.out;

  for (int i : {8, 9}) {
    r = hestia({"people", "identify", picture(4, i), "--json"});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err.find("note:"), std::string::npos) << r.err;
    ASSERT_EQ(json_lines(r.out).size(), 1u) << r.out << r.err;
    EXPECT_EQ(json_lines(r.out)[0]["person"], "s04") << r.out;
  }
  r = hestia({"people", "identify", orl_image(4, 9).string(), "--aligned", "--json"});
  EXPECT_EQ(json_lines(r.out).at(0)["person"], "s04") << r.out;
  // The cohort cut so too, for frames and (with the face net) photos alike:
  // one cache file; with LBP --aligned photos stay aligned crops: a second.
  auto caches = [&] {
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator(dir_ / "cache")) n += e.path().extension() == ".bin";
    return n;
  };
  const bool net = hestia::testing::face_model_present();  // else the default is LBP, and photos stay aligned
  EXPECT_EQ(caches(), net ? 1u : 2u);
  ASSERT_EQ(enroll("s05", 5, 1, 5, {"--features", "lbp"}).code, 0);
  r = hestia({"people", "identify", orl_image(5, 9).string(), "--aligned", "--features", "lbp", "--json"});
  EXPECT_EQ(json_lines(r.out).at(0)["person"], "s05") << r.out;
  r = hestia({"people", "identify", picture(5, 9), "--features", "lbp", "--json"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(caches(), net ? 3u : 2u);

  if (!fs::exists("/usr/bin/sqlite3")) GTEST_SKIP() << "/usr/bin/sqlite3 absent: the older state is not made";
  // s04 as enrolled before the second framing: the frame is compared as
  // enrolled, for everyone, and the note names whom to enrol again.
  ASSERT_EQ(run("/usr/bin/sqlite3", {state_.string(), "DELETE FROM person_sample WHERE person = 's04' AND "
                                                      "extractor LIKE '%+detected';"})
                .code,
            0);
  r = hestia({"people", "identify", picture(4, 9), "--json"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("hestia: note: s04 was enrolled before Hestia cut each photo as its face detector does"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("forget, then enroll"), std::string::npos) << r.err;
  EXPECT_EQ(json_lines(r.out).at(0)["person"], "s04") << r.out;
}

// A state file from before the pyramid extractor (v1, one 5 x 6 grid): its
// samples are kept but never compared with new features; identify says so,
// and enrolling again makes the person known with the new features.
TEST_F(PeopleCli, SamplesOfAnOlderExtractorAreKeptApart) {
  HESTIA_REQUIRE_ORL();
  if (!fs::exists("/usr/bin/sqlite3")) GTEST_SKIP() << "/usr/bin/sqlite3 absent";
  ASSERT_EQ(enroll("s03", 3).code, 0);
  const std::string v1 = "lbp-u2-8-1-5x6-face-80x96-g1-sqrt-v1";
  // As such a file was: one sample per image (no second framing).
  auto r = run("/usr/bin/sqlite3", {state_.string(), "DELETE FROM person_sample WHERE extractor LIKE '%+detected';"
                                                     "UPDATE person_sample SET extractor = '" + v1 + "';"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string img = orl_image(3, 9).string();
  r = hestia({"people", "identify", img, "--aligned"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("7 samples were made with other options (--features, --model, --body) or an older feature "
                       "extractor"),
            std::string::npos)
      << r.err;
  ASSERT_EQ(enroll("s03", 3).code, 0);
  r = hestia({"people", "identify", img, "--aligned", "--json"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json_lines(r.out).at(0)["person"], "s03") << r.out;
  r = hestia({"people", "list", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find(v1), std::string::npos) << r.out;
  // The features in use: the face net's when its weights are built in, else LBP's.
  EXPECT_TRUE(r.out.find("resnet-dlib-v1-") != std::string::npos || r.out.find("5x6+3x3+1x1") != std::string::npos)
      << r.out;
}

// The face net (issue #18) is the default face features when its weights
// are found; --features lbp keeps LBP, and the two never meet; without the
// weights the default falls back to LBP with a warning saying what to do,
// and --features resnet is an error that says it.
TEST_F(PeopleCli, FaceNetByDefaultLbpOnRequestAndAMissingModelSaysWhatToDo) {
  HESTIA_REQUIRE_ORL();
  HESTIA_REQUIRE_FACE_MODEL();
  auto r = enroll("s03", 3, 1, 7, {"--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json_lines(r.out).at(0)["extractor"].get<std::string>().rfind("resnet-dlib-v1-", 0), 0u) << r.out;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  const std::string img = orl_image(3, 9).string();
  r = hestia({"people", "identify", img, "--aligned", "--json"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json_lines(r.out).at(0)["person"], "s03") << r.out;
  // LBP asked for: the face net's samples are not compared with it.
  r = hestia({"people", "identify", img, "--aligned", "--features", "lbp"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("nobody is enrolled with these features (lbp-"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("7 samples were made with other options (--features"), std::string::npos) << r.err;
  ASSERT_EQ(enroll("s03", 3, 1, 7, {"--features", "lbp"}).code, 0);
  r = hestia({"people", "identify", img, "--aligned", "--features", "lbp", "--json"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json_lines(r.out).at(0)["person"], "s03") << r.out;
  // The net describes faces only.
  r = hestia({"people", "enroll", "s04", orl_image(4, 1).string(), "--aligned", "--body", "--features", "resnet"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--body uses the LBP features"), std::string::npos) << r.err;
  // The weights missing.
  const fs::path empty = dir_ / "no-model";
  fs::create_directories(empty);
  const std::vector<std::string> env{"HESTIA_FACE_MODEL_DIR=" + empty.string()};
  r = hestia_env({"people", "enroll", "s05", orl_image(5, 1).string(), "--aligned", "--features", "resnet"}, env);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("were not found in " + empty.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("scripts/install-deps.sh"), std::string::npos) << r.err;
  r = hestia_env({"people", "identify", img, "--aligned", "--json"}, env);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: the face net's weights were not found"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--features lbp"), std::string::npos) << r.err;
  EXPECT_EQ(json_lines(r.out).at(0)["person"], "s03") << r.out;  // by the LBP samples
}

// `people list` and `identify` show the display name the facts give
// (person(maria, "María")), not the one given at enrolment, and the list
// lines up by display width. Any 92 x 112 crop can be enrolled --aligned,
// so noise images stand in for faces: the ORL set is not needed.
TEST_F(PeopleCli, ListAndIdentifyShowTheFactsDisplayName) {
  const std::string facts = (fs::path(HESTIA_SOURCE_DIR) / "tests" / "data" / "unicode_house" / "house.pl").string();
  cv::RNG rng(14);
  std::vector<std::string> crops;
  for (int k = 0; k < 6; ++k) {
    cv::Mat img(112, 92, CV_8UC1);
    rng.fill(img, cv::RNG::UNIFORM, 0, 256);
    crops.push_back((dir_ / ("crop" + std::to_string(k) + ".pgm")).string());
    ASSERT_TRUE(cv::imwrite(crops.back(), img));
  }
  // Three samples each: fewer and identify warns instead of naming (issue #18).
  auto r = hestia({"people", "enroll", "maria", crops[0], crops[1], crops[2], "--aligned", "--name", "Maria Enrolled",
                   "--facts", facts});
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(hestia({"people", "enroll", "jose", crops[3], crops[4], crops[5], "--aligned", "--facts", facts}).code, 0);

  r = hestia({"people", "list", "--json", "--facts", facts});
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  ASSERT_EQ(j.size(), 2u) << r.out;
  EXPECT_EQ(j[0]["person"], "jose");
  EXPECT_EQ(j[0]["name"], "José Núñez");
  EXPECT_EQ(j[1]["person"], "maria");
  EXPECT_EQ(j[1]["name"], "María");

  r = hestia({"people", "list", "--facts", facts});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("María (maria)"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("Maria Enrolled"), std::string::npos) << r.out;
  const auto head = hestia::testing::lines_with(r.out, "samples");
  const auto jose = hestia::testing::lines_with(r.out, "(jose)"), maria = hestia::testing::lines_with(r.out, "(maria)");
  ASSERT_EQ(head.size(), 1u);
  ASSERT_EQ(jose.size(), 1u);
  ASSERT_EQ(maria.size(), 1u);
  const auto samples_column = [](const std::string& row) {
    return hestia::testing::display_column(row, row.find_first_not_of(' ', row.find(')') + 1));
  };
  const std::size_t col = hestia::testing::display_column(head[0], head[0].find("samples"));
  EXPECT_EQ(samples_column(jose[0]), col) << r.out;
  EXPECT_EQ(samples_column(maria[0]), col) << r.out;

  r = hestia({"people", "identify", crops[0], "--aligned", "--facts", facts});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("María (maria)"), std::string::npos) << r.out;
  r = hestia({"people", "identify", crops[0], "--aligned", "--json", "--facts", facts});
  EXPECT_EQ(r.code, 0) << r.err;
  const auto lines = json_lines(r.out);
  ASSERT_EQ(lines.size(), 1u) << r.out;
  EXPECT_EQ(lines[0]["person"], "maria");
  EXPECT_EQ(lines[0]["name"], "María");
}

// Issue #18: when C1 cannot judge a face, identify says why in the text
// and in JSON ("warning"), reports the face unknown with exit 0 (not 2: it
// was not found to be a stranger), and records no sighting even with --room.
int sightings(const fs::path& state) {
  const auto r = ::hestia::testing::run_program("/usr/bin/sqlite3", {state.string(), "SELECT count(*) FROM person_seen;"},
                                                state.parent_path(), "/dev/null");
  return r.code == 0 ? std::stoi(r.out) : -1;
}

TEST_F(PeopleCli, APersonWithTooFewSamplesIsUnknownWithAWarningAndNoSighting) {
  HESTIA_REQUIRE_ORL();
  if (!fs::exists("/usr/bin/sqlite3")) GTEST_SKIP() << "/usr/bin/sqlite3 absent";
  ASSERT_EQ(enroll("s03", 3, 1, 2).code, 0);  // 2 samples
  const std::string img = orl_image(3, 1).string();  // one of them: distance 0
  auto r = hestia({"people", "identify", img, "--aligned", "--room", "kitchen"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("unknown (nearest: s03)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("warning: the nearest enrolled person, s03, has only 2 samples"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("enrol at least 3 images"), std::string::npos) << r.out;
  EXPECT_EQ(r.err.find("recorded"), std::string::npos) << r.err;
  r = hestia({"people", "identify", img, "--aligned", "--room", "kitchen", "--json"});
  EXPECT_EQ(r.code, 0) << r.err;
  const auto lines = json_lines(r.out);
  ASSERT_EQ(lines.size(), 1u) << r.out;
  EXPECT_EQ(lines[0]["known"], false);
  EXPECT_TRUE(lines[0]["person"].is_null());
  EXPECT_TRUE(lines[0]["score"].is_null());
  EXPECT_NE(lines[0]["warning"].get<std::string>().find("has only 2 samples"), std::string::npos) << r.out;
  EXPECT_EQ(sightings(state_), 0);
  r = hestia({"query", "person_location(s03, R, seen(_))"});
  EXPECT_EQ(r.code, 2) << r.out;
  // A third sample makes the same face known, and --room records it.
  ASSERT_EQ(enroll("s03", 3, 3, 3).code, 0);
  r = hestia({"people", "identify", img, "--aligned", "--room", "kitchen", "--json"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json_lines(r.out).at(0)["known"], true) << r.out;
  EXPECT_TRUE(json_lines(r.out).at(0)["warning"].is_null());
  EXPECT_EQ(sightings(state_), 1);
}

TEST_F(PeopleCli, NoCohortMeansUnknownWithAWarningAndNoSighting) {
  HESTIA_REQUIRE_ORL();
  if (!fs::exists("/usr/bin/sqlite3")) GTEST_SKIP() << "/usr/bin/sqlite3 absent";
  ASSERT_EQ(enroll("s03", 3).code, 0);
  const fs::path empty = dir_ / "no_cohort";
  fs::create_directories(empty);
  const std::string img = orl_image(3, 1).string();
  auto r = hestia({"people", "identify", img, "--aligned", "--room", "kitchen", "--cohort", empty.string()});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("unknown (nearest: s03)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("warning: no background cohort"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--cohort DIR"), std::string::npos) << r.out;
  r = hestia({"people", "identify", img, "--aligned", "--room", "kitchen", "--cohort", empty.string(), "--json"});
  EXPECT_EQ(r.code, 0) << r.err;
  const auto lines = json_lines(r.out);
  ASSERT_EQ(lines.size(), 1u) << r.out;
  EXPECT_EQ(lines[0]["known"], false);
  EXPECT_NE(lines[0]["warning"].get<std::string>().find("no background cohort"), std::string::npos) << r.out;
  EXPECT_EQ(sightings(state_), 0);
  // A --cohort that is not a folder is an input error; the bundled cohort
  // (the default) judges the same face: known, no warning.
  r = hestia({"people", "identify", img, "--aligned", "--cohort", (dir_ / "absent").string(), "--json"});
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(json::parse(r.out)["error"], "bad_cohort");
  EXPECT_NE(r.err.find("cohort folder '" + (dir_ / "absent").string() + "' does not exist"), std::string::npos)
      << r.err;
  r = hestia({"people", "identify", img, "--aligned", "--json"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json_lines(r.out).at(0)["known"], true) << r.out;
}

// The issue's case: one resident enrolled, every other ORL person not in
// the bundled cohort (s02-s10, all ten images) shown. Before the cohort 12
// of 19 strangers' first images were named as her; measured with the LBP
// features 0 of 90 (and her own images 8-10 rejected), with the face net
// (the default when its weights are built) 2 of 90, and her images 8-10
// named (scores 0.54-0.93; docs/people.md).
TEST_F(PeopleCli, OneResidentDoesNotLetStrangersIn) {
  HESTIA_REQUIRE_ORL();
  ASSERT_EQ(enroll("s01", 1).code, 0);
  std::vector<std::string> args{"people", "identify", "--aligned", "--json"};
  for (int s = 2; s <= 10; ++s)
    for (int i = 1; i <= 10; ++i) args.push_back(orl_image(s, i).string());
  const auto r = hestia(args);
  const auto lines = json_lines(r.out);
  ASSERT_EQ(lines.size(), 90u) << r.err;
  int accepted = 0;
  for (const auto& l : lines) accepted += l["known"].get<bool>();
  EXPECT_LE(accepted, 1) << r.out;  // measured: 0 (the net, each photo through the detector; LBP: 0)
  EXPECT_EQ(r.code, accepted ? 0 : 2);
  if (!hestia::testing::face_model_present()) return;
  const auto own = hestia({"people", "identify", orl_image(1, 8).string(), orl_image(1, 9).string(),
                           orl_image(1, 10).string(), "--aligned", "--json"});
  int named = 0;
  for (const auto& l : json_lines(own.out)) named += l["person"] == "s01";
  EXPECT_EQ(named, 3) << own.out << own.err;
}

}  // namespace
