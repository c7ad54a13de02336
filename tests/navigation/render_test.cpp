#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "hestia/navigation/render.hpp"
#include "test_util.hpp"

namespace hestia::navigation {
namespace {

class Render : public test::TempDir {};

OccupancyMap free_map() {
  cv::Mat v(40, 60, CV_8SC1, cv::Scalar(0));
  v(cv::Rect(0, 0, 60, 2)).setTo(100);
  MapMetadata meta;
  meta.resolution = 0.1;
  return OccupancyMap(v, meta);
}

cv::Vec3b at(const cv::Mat& img, const OccupancyMap& m, double x, double y, int scale) {
  const cv::Point2d p = m.world_to_image(x, y);
  return img.at<cv::Vec3b>(static_cast<int>(p.y * scale), static_cast<int>(p.x * scale));
}

TEST_F(Render, DrawsDoorsByStateHazardsAndPaths) {
  const OccupancyMap m = free_map();
  Scene s;
  s.nodes = {{"kitchen", SceneNode::Kind::Room, 1.0, 1.0, ""},
             {"door_a", SceneNode::Kind::Door, 3.0, 1.0, "open"},
             {"door_b", SceneNode::Kind::Door, 5.0, 1.0, "closed"}};
  s.edges = {{"kitchen", "door_a"}, {"door_a", "door_b"}, {"door_a", "nowhere"}};
  s.hazards = {{"stove", "stove", Circle{3.0, 3.0, 0.5}}};
  Segment seg;
  seg.poses = {{1.0, 2.0, 0}, {5.0, 2.0, 0}};
  s.segments = {seg};
  const RenderOptions o{.scale = 4, .crop = false};
  const cv::Mat img = render(m, s, o);
  ASSERT_EQ(img.type(), CV_8UC3);
  EXPECT_EQ(img.cols, 240);
  EXPECT_EQ(img.rows, 160);
  const cv::Vec3b open = at(img, m, 3.0, 1.0, 4), closed = at(img, m, 5.0, 1.0, 4);
  EXPECT_GT(open[1], 120);  // green
  EXPECT_LT(open[2], 100);
  EXPECT_GT(closed[2], 180);  // red
  EXPECT_LT(closed[1], 80);
  const cv::Vec3b hazard = at(img, m, 3.2, 3.2, 4);
  EXPECT_LT(hazard[0], 200);  // shaded orange: less blue than the white floor
  EXPECT_GT(hazard[2], 200);
  const cv::Vec3b path = at(img, m, 2.0, 2.0, 4);
  EXPECT_GT(path[0], 150);  // magenta
  EXPECT_LT(path[1], 80);
  const cv::Vec3b wall = at(img, m, 3.0, 3.95, 4);
  EXPECT_EQ(wall, cv::Vec3b(0, 0, 0));

  write_png(dir_ / "scene.png", img);
  const cv::Mat back = cv::imread((dir_ / "scene.png").string());
  EXPECT_EQ(back.size(), img.size());
}

TEST_F(Render, CropsToTheKnownPart) {
  cv::Mat v(100, 100, CV_8SC1, cv::Scalar(-1));
  v(cv::Rect(40, 40, 20, 10)).setTo(0);
  MapMetadata meta;
  meta.resolution = 0.05;
  const OccupancyMap m(v, meta);
  const cv::Mat img = render(m, {}, RenderOptions{.scale = 1, .crop = true, .margin_m = 0.1});
  EXPECT_EQ(img.cols, 24);
  EXPECT_EQ(img.rows, 14);
}

TEST_F(Render, BlankMapCoversTheScene) {
  Scene s;
  s.nodes = {{"a", SceneNode::Kind::Room, -2.0, 1.0, ""}, {"b", SceneNode::Kind::Room, 3.0, -1.0, ""}};
  const OccupancyMap m = blank_map_for(s, 0.05, 1.0);
  for (const auto& n : s.nodes) {
    const CellIndex c = m.world_to_cell(n.x, n.y);
    EXPECT_TRUE(m.contains(c));
    EXPECT_EQ(m.state(c), CellState::Free);
  }
  EXPECT_NEAR(m.cols() * 0.05, 8.5, 0.06);
}

// Dark-red text pixels (door names) in the box below and right of a door.
int door_text_pixels(const cv::Mat& img, const OccupancyMap& m, double x, double y, int scale) {
  const cv::Point2d p = m.world_to_image(x, y);
  const cv::Rect box(static_cast<int>(p.x * scale) + 6, static_cast<int>(p.y * scale) + 2, 60, 14);
  int n = 0;
  for (int r = box.y; r < box.y + box.height && r < img.rows; ++r)
    for (int c = box.x; c < box.x + box.width && c < img.cols; ++c) {
      const cv::Vec3b px = img.at<cv::Vec3b>(r, c);
      if (px[2] > px[0] + 40 && px[2] > px[1] + 40 && px[0] < 160) ++n;
    }
  return n;
}

TEST_F(Render, WritesDoorNamesBesideTheirDoors) {
  const OccupancyMap m = free_map();
  Scene named, unnamed;
  named.nodes = {{"door_a", SceneNode::Kind::Door, 2.0, 1.5, "closed"}};
  unnamed.nodes = {{"", SceneNode::Kind::Door, 2.0, 1.5, "closed"}};
  const RenderOptions o{.scale = 4, .crop = false};
  EXPECT_GT(door_text_pixels(render(m, named, o), m, 2.0, 1.5, 4), 10);
  EXPECT_EQ(door_text_pixels(render(m, unnamed, o), m, 2.0, 1.5, 4), 0);
}

TEST_F(Render, TintsSegmentedRoomsByLabel) {
  const OccupancyMap m = free_map();
  Scene s;
  s.room_labels = cv::Mat::zeros(m.rows(), m.cols(), CV_32SC1);
  s.room_labels(cv::Rect(0, 10, 30, 30)).setTo(1);
  s.room_labels(cv::Rect(30, 10, 30, 30)).setTo(2);
  const cv::Mat img = render(m, s, RenderOptions{.scale = 1, .crop = false});
  const cv::Vec3b a = img.at<cv::Vec3b>(20, 10), b = img.at<cv::Vec3b>(20, 50), plain = img.at<cv::Vec3b>(5, 10);
  EXPECT_EQ(plain, cv::Vec3b(255, 255, 255));
  EXPECT_NE(a, plain);
  EXPECT_NE(b, plain);
  EXPECT_NE(a, b);
  EXPECT_EQ(img.at<cv::Vec3b>(0, 10), cv::Vec3b(0, 0, 0));  // walls stay black
}

TEST_F(Render, WriteErrorNamesTheFile) {
  try {
    write_png(dir_ / "no" / "such" / "dir" / "x.png", cv::Mat(2, 2, CV_8UC3, cv::Scalar(0)));
    FAIL() << "no error";
  } catch (const MapError& e) {
    EXPECT_NE(std::string(e.what()).find("x.png"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hestia::navigation
