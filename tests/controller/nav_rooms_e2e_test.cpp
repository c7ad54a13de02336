// End-to-end: `hestia map rooms` as a user would run it: the draft it
// writes passes the real `hestia check`, and `hestia plan` plans over it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "temp_dir_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kExample = fs::path(HESTIA_SOURCE_DIR) / "examples" / "aws_small_house";

class MapRooms : public hestia::testing::TempDirTest {
 protected:
  // Two 4.9 m x 4.8 m rooms joined by a 0.8 m doorway, at 0.05 m: map.yaml
  // in a maps/ folder, so the draft must name it relative to itself.
  fs::path two_rooms() {
    fs::create_directories(dir_ / "maps");
    cv::Mat img(100, 200, CV_8UC1, cv::Scalar(254));
    cv::rectangle(img, cv::Rect(0, 0, 200, 100), cv::Scalar(0), 2);
    cv::rectangle(img, cv::Point(99, 0), cv::Point(100, 99), cv::Scalar(0), cv::FILLED);
    cv::rectangle(img, cv::Point(99, 42), cv::Point(100, 57), cv::Scalar(254), cv::FILLED);
    cv::imwrite((dir_ / "maps" / "house.pgm").string(), img);
    std::ofstream(dir_ / "maps" / "house.yaml") << "image: house.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\n"
                                                   "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    return dir_ / "maps" / "house.yaml";
  }

  // `hestia check` on the file: exit 0 and no error among the diagnostics.
  void expect_checks_clean(const fs::path& facts) {
    auto r = hestia({"check", facts.string(), "--json"});
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    for (const auto& d : json::parse(r.out)) EXPECT_NE(d["severity"], "error") << d.dump();
  }

};

TEST_F(MapRooms, DraftOfTwoRoomsChecksCleanAndPlans) {
  const fs::path yaml = two_rooms();
  fs::create_directories(dir_ / "house");
  const fs::path draft = dir_ / "house" / "draft.pl", png = dir_ / "rooms.png";
  auto r = hestia({"map", "rooms", yaml.string(), "--out", draft.string(), "--png", png.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("2 rooms, 1 doorway"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("draft: " + draft.string()), std::string::npos) << r.out;
  const std::string facts = hestia::testing::slurp(draft);
  EXPECT_NE(facts.find("map('../maps/house.yaml')."), std::string::npos) << facts;
  expect_checks_clean(draft);
  EXPECT_FALSE(cv::imread(png.string()).empty());
  // The draft is a house: route and metric plan through the doorway, with
  // the map its map/1 names.
  auto p = hestia({"plan", "room_1", "room_2", "--facts", draft.string(), "--json", "--state",
                   (dir_ / "state.db").string()});
  ASSERT_EQ(p.code, 0) << p.err;
  const json j = json::parse(p.out);
  EXPECT_EQ(j["route"]["path"], json({"room_1", "door_1", "room_2"}));
  EXPECT_EQ(j["segments"].size(), 2u);
}

TEST_F(MapRooms, JsonListsRoomsAndDoorsAndDraftGoesToStdoutWithoutOut) {
  const fs::path yaml = two_rooms();
  auto r = hestia({"map", "rooms", yaml.string(), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["rooms"].size(), 2u);
  ASSERT_EQ(j["doors"].size(), 1u);
  EXPECT_EQ(j["doors"][0]["between"], json({"room_1", "room_2"}));
  EXPECT_NEAR(j["doors"][0]["width_m"].get<double>(), 0.8, 0.11);
  EXPECT_NEAR(j["doors"][0]["pose"]["x"].get<double>(), 5.0, 0.15);
  EXPECT_GE(j["rooms"][0]["region"].size(), 3u);
  EXPECT_NE(j["draft"].get<std::string>().find("door(door_1)."), std::string::npos);

  auto t = hestia({"map", "rooms", yaml.string()});
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("connection(room_1, door_1, east, "), std::string::npos) << t.out;
  EXPECT_NE(t.err.find("2 rooms, 1 doorway"), std::string::npos) << t.err;
}

TEST_F(MapRooms, AwsHouseDraftChecksClean) {
  if (!fs::exists(kExample / "map.yaml")) GTEST_SKIP() << "examples/aws_small_house/map.yaml is absent";
  const fs::path draft = dir_ / "draft.pl";
  auto r = hestia({"map", "rooms", (kExample / "map.yaml").string(), "--door-width", "2.8", "--out",
                   draft.string(), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_GE(j["rooms"].size(), 3u);
  EXPECT_GE(j["doors"].size(), 3u);
  expect_checks_clean(draft);
}

TEST_F(MapRooms, BadMapNamesTheFileAndEmptyMapHasNoRooms) {
  auto r = hestia({"map", "rooms", (dir_ / "missing.yaml").string(), "--json"});
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(json::parse(r.out)["error"], "map_error");
  EXPECT_NE(r.err.find("missing.yaml"), std::string::npos) << r.err;

  cv::imwrite((dir_ / "unknown.pgm").string(), cv::Mat(50, 50, CV_8UC1, cv::Scalar(205)));
  std::ofstream(dir_ / "unknown.yaml") << "image: unknown.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n";
  auto u = hestia({"map", "rooms", (dir_ / "unknown.yaml").string()});
  EXPECT_EQ(u.code, 2);
  EXPECT_NE(u.err.find("no room found"), std::string::npos) << u.err;

  auto o = hestia({"map", "rooms", two_rooms().string(), "--out", (dir_ / "no" / "dir" / "d.pl").string()});
  EXPECT_EQ(o.code, 1);
  EXPECT_NE(o.err.find("d.pl"), std::string::npos) << o.err;
}

TEST_F(MapRooms, MapWithoutSubcommandStillDrawsTheHouse) {
  const fs::path png = dir_ / "thesis.png";
  auto r = hestia({"map", "--png", png.string(), "--state", (dir_ / "state.db").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(cv::imread(png.string()).empty());
}

}  // namespace
