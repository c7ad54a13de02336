// The readers of perceive's JSON inputs (detections_io.hpp): what they
// accept, and that bad input is refused with where and what, never with
// undefined behaviour (the fuzz target perception_json drives the same code).
#include <gtest/gtest.h>

#include <functional>

#include "hestia/perception/detections_io.hpp"

namespace hp = hestia::perception;

namespace {

std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const hp::InputFormatError& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST(DetectionsIo, BoxesRoundOutwardsAndScoresDefaultToOne) {
  const auto d = hp::parse_detections(R"({"detections": [{"label": "knife", "box": [1.5, 2.5, 3.2, 4.7]},
                                          {"label": "oven", "score": 0.25, "box": [0, 0, 10, 10]}]})",
                                      "d.json");
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].label, "knife");
  EXPECT_EQ(d[0].x0, 1);
  EXPECT_EQ(d[0].y0, 2);
  EXPECT_EQ(d[0].x1, 4);
  EXPECT_EQ(d[0].y1, 5);
  EXPECT_DOUBLE_EQ(d[0].score, 1.0);
  EXPECT_DOUBLE_EQ(d[1].score, 0.25);
}

TEST(DetectionsIo, BadDetectionsNameTheItemAndWhatIsWrong) {
  EXPECT_EQ(refusal([] { hp::parse_detections("[{\"label\": \"k\", \"box\": [1e300, 0, 1, 1]}]", "d.json"); }),
            "detections 'd.json': item 0: box value 1e+300 is outside +-1000000 pixels");
  EXPECT_NE(refusal([] { hp::parse_detections("[{\"label\": \"k\", \"box\": [0, 0, 1e400, 1]}]", "d.json"); })
                .find("detections 'd.json': not valid JSON ([json.exception.out_of_range.406] number overflow"),
            std::string::npos);
  EXPECT_NE(refusal([] { hp::parse_detections("[{\"box\": [0, 0, 1, 1]}]", "d.json"); }).find("item 0: needs a \"label\""),
            std::string::npos);
  EXPECT_NE(refusal([] { hp::parse_detections("[{\"label\": \"k\", \"score\": 2, \"box\": [0, 0, 1, 1]}]", "d.json"); })
                .find("score must be a number in [0, 1]"),
            std::string::npos);
  EXPECT_NE(refusal([] { hp::parse_detections("{", "d.json"); }).find("detections 'd.json': not valid JSON"),
            std::string::npos);
}

TEST(DetectionsIo, FrameLinesGiveTheirPlaceInErrors) {
  const auto f = hp::parse_frame_line(R"({"frame": 3, "cloud": "a.pcd", "pose": [1, 2, 3, 0, 0, 1.5], "labels": {"cup": 0.5}})",
                                      "f.jsonl", 7, true);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->cloud, "a.pcd");
  EXPECT_DOUBLE_EQ(f->pose.yaw, 1.5);
  EXPECT_TRUE(f->pose.optical);
  EXPECT_DOUBLE_EQ(f->labels.at("cup"), 0.5);
  EXPECT_FALSE(hp::parse_frame_line("  \r", "f.jsonl", 8, false));
  EXPECT_EQ(refusal([] { hp::parse_frame_line(R"({"cloud": "a.pcd", "pose": [0, 0, 1e999, 0, 0, 0], "labels": {}})",
                                              "f.jsonl", 9, false); })
                .rfind("f.jsonl:9:1: not valid JSON ([json.exception.out_of_range.406] number overflow", 0),
            0u);
  EXPECT_EQ(refusal([] { hp::parse_frame_line(R"({"cloud": "", "pose": [0, 0, 0, 0, 0, 0], "labels": {}})", "f.jsonl",
                                              5, false); }),
            "f.jsonl:5:1: \"cloud\" must name a .pcd file");
  EXPECT_EQ(refusal([] { hp::parse_frame_line("{\"cloud\": 1}", "f.jsonl", 2, false); }).rfind("f.jsonl:2:1: a frame is", 0),
            0u);
  EXPECT_EQ(refusal([] { hp::parse_frame_line("{oops", "f.jsonl", 4, false); }).rfind("f.jsonl:4:2: not valid JSON", 0),
            0u);
}
