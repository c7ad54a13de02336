#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <opencv2/imgproc.hpp>

#include "hestia/navigation/render.hpp"
#include "test_util.hpp"

namespace hestia::navigation {
namespace {

class Render : public test::TempDir {};
namespace fs = std::filesystem;
using test::pixels_near;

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
  const Picture pic = draw(m, s, o);
  const cv::Mat& img = pic.image;
  ASSERT_EQ(img.type(), CV_8UC3);
  EXPECT_EQ(pic.map_area, cv::Rect(0, 0, 240, 160));  // the map on top, the key below it
  EXPECT_EQ(img.cols, 360);                           // the key's minimum width
  EXPECT_EQ(pic.key_area.y, 160);
  EXPECT_EQ(img.rows, 160 + pic.key_area.height);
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
  const Picture pic = draw(m, {}, RenderOptions{.scale = 1, .crop = true, .margin_m = 0.1});
  EXPECT_EQ(pic.map_area.width, 24);
  EXPECT_EQ(pic.map_area.height, 14);
  const cv::Mat img = render(m, {}, RenderOptions{.scale = 1, .crop = true, .margin_m = 0.1, .key = false});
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


// ---------------------------------------------------------------------------
// The key: legend, scale bar, north; start and goal markers; UTF-8 names.

Scene busy_scene() {
  Scene s;
  s.nodes = {{"kitchen", SceneNode::Kind::Room, 1.0, 1.0, ""},
             {"door_a", SceneNode::Kind::Door, 3.0, 1.0, "open"},
             {"door_b", SceneNode::Kind::Door, 5.0, 1.0, "closed"}};
  s.edges = {{"kitchen", "door_a"}, {"door_a", "door_b"}};
  s.hazards = {{"stove", "stove", Circle{3.0, 3.0, 0.5}}};
  Segment seg;
  seg.poses = {{1.0, 2.0, 0}, {3.0, 2.5, 0}, {5.0, 2.0, 0}};
  s.segments = {seg};
  return s;
}

std::vector<std::string> labels(const Picture& p) {
  std::vector<std::string> out;
  for (const auto& e : p.legend) out.push_back(e.label);
  return out;
}

const LegendEntry* entry(const Picture& p, const std::string& label) {
  for (const auto& e : p.legend)
    if (e.label == label) return &e;
  return nullptr;
}

cv::Vec3b centre(const cv::Mat& img, const cv::Rect& r) { return img.at<cv::Vec3b>(r.y + r.height / 2, r.x + r.width / 2); }

cv::Rect around(const OccupancyMap& m, double x, double y, int scale, int half) {
  const cv::Point2d p = m.world_to_image(x, y);
  return {static_cast<int>(p.x * scale) - half, static_cast<int>(p.y * scale) - half, 2 * half + 1, 2 * half + 1};
}

TEST_F(Render, LegendListsWhatThePictureUses) {
  const OccupancyMap m = free_map();  // free floor and a wall, nothing unknown
  const int scale = 4;
  const Picture pic = draw(m, busy_scene(), RenderOptions{.scale = scale, .crop = false});
  EXPECT_EQ(labels(pic), (std::vector<std::string>{"free floor", "wall / obstacle", "hazard", "connection", "door open",
                                                   "door closed", "room", "path", "start", "goal"}));
  for (const auto& e : pic.legend) {
    EXPECT_TRUE((pic.key_area & e.sample) == e.sample) << e.label << " is drawn outside the key";
    EXPECT_GT(pixels_near(pic.image, e.sample, cv::Vec3b(static_cast<uchar>(e.colour[0]), static_cast<uchar>(e.colour[1]),
                                                        static_cast<uchar>(e.colour[2])), 2),
              4)
        << e.label << ": its colour is not drawn in its sample";
  }
  // The legend's samples are the colours the map uses: the open door's
  // square, the closed one's, the path.
  EXPECT_EQ(centre(pic.image, entry(pic, "door open")->sample), at(pic.image, m, 3.0, 1.0, scale));
  EXPECT_EQ(centre(pic.image, entry(pic, "door closed")->sample), at(pic.image, m, 5.0, 1.0, scale));
  EXPECT_EQ(centre(pic.image, entry(pic, "wall / obstacle")->sample), at(pic.image, m, 3.0, 3.95, scale));

  // Another scene, another legend: an unknown door, unknown cells, no path.
  cv::Mat v(40, 60, CV_8SC1, cv::Scalar(0));
  v(cv::Rect(40, 0, 20, 40)).setTo(-1);
  MapMetadata meta;
  meta.resolution = 0.1;
  Scene s;
  s.nodes = {{"door_u", SceneNode::Kind::Door, 1.0, 1.0, "unknown"}, {"hall", SceneNode::Kind::Other, 2.0, 2.0, ""}};
  const Picture other = draw(OccupancyMap(v, meta), s, RenderOptions{.scale = 2, .crop = false});
  EXPECT_EQ(labels(other), (std::vector<std::string>{"free floor", "unknown", "door unknown", "other node"}));
  // No key, no legend.
  EXPECT_TRUE(draw(m, busy_scene(), RenderOptions{.key = false}).legend.empty());
}

// The longest run of pure black pixels on one row of the key.
int longest_black_run(const cv::Mat& img, const cv::Rect& area) {
  int best = 0;
  for (int r = area.y; r < area.y + area.height; ++r) {
    int run = 0;
    for (int c = area.x; c < area.x + area.width; ++c) {
      run = img.at<cv::Vec3b>(r, c) == cv::Vec3b(0, 0, 0) ? run + 1 : 0;
      best = std::max(best, run);
    }
  }
  return best;
}

TEST_F(Render, ScaleBarIsARoundLengthInMetres) {
  for (const auto& [res, scale] : {std::pair{0.1, 4}, {0.05, 2}, {0.05, 1}, {0.02, 3}}) {
    cv::Mat v(60, 200, CV_8SC1, cv::Scalar(0));
    MapMetadata meta;
    meta.resolution = res;
    const Picture pic = draw(OccupancyMap(v, meta), {}, RenderOptions{.scale = scale, .crop = false});
    const double m = pic.scale_bar_m;
    bool round = false;
    for (double d = 0.1; d < 1e4; d *= 10)
      for (const double f : {1.0, 2.0, 5.0}) round = round || std::abs(m - f * d) < 1e-9;
    EXPECT_TRUE(round) << m;
    const int expected = static_cast<int>(std::lround(m / res * scale));
    EXPECT_EQ(longest_black_run(pic.image, pic.key_area), expected) << res << " m/cell x" << scale;
    EXPECT_GE(expected, 30);  // readable, and at most a third of the picture
    EXPECT_LE(expected, pic.image.cols / 3);
    // Its label is written right of it.
    const cv::Rect label(pic.scale_bar.x + pic.scale_bar.width + 2, pic.scale_bar.y - 10, 40, 18);
    EXPECT_GT(pixels_near(pic.image, label, cv::Vec3b(20, 20, 20), 60), 10);
  }
}

TEST_F(Render, StartAndGoalAreMarked) {
  const OccupancyMap m = free_map();
  const int scale = 4;
  const Picture pic = draw(m, busy_scene(), RenderOptions{.scale = scale, .crop = false});
  const cv::Vec3b teal(160, 160, 0), black(0, 0, 0);
  EXPECT_GT(pixels_near(pic.image, around(m, 1.0, 2.0, scale, 7), teal), 60);   // start
  EXPECT_GT(pixels_near(pic.image, around(m, 5.0, 2.0, scale, 7), black, 2), 60);  // goal: the free floor is white
  EXPECT_EQ(pixels_near(pic.image, around(m, 5.0, 2.0, scale, 7), teal), 0);
  EXPECT_EQ(pixels_near(pic.image, around(m, 1.0, 2.0, scale, 7), black, 2), 0);
  // Several segments: the start of the first, the goal of the last.
  Scene two = busy_scene();
  Segment back;
  back.poses = {{5.0, 2.0, 0}, {5.0, 3.5, 0}};
  two.segments.push_back(back);
  const Picture p2 = draw(m, two, RenderOptions{.scale = scale, .crop = false});
  EXPECT_GT(pixels_near(p2.image, around(m, 5.0, 3.5, scale, 7), black, 2), 60);
  EXPECT_LT(pixels_near(p2.image, around(m, 5.0, 2.0, scale, 7), black, 2), 10);
  // Without a path there are no markers.
  Scene none = busy_scene();
  none.segments.clear();
  const Picture p3 = draw(m, none, RenderOptions{.scale = scale, .crop = false});
  EXPECT_EQ(pixels_near(p3.image, p3.map_area, teal), 0);
  EXPECT_EQ(entry(p3, "start"), nullptr);
}

// The arrow's direction on the image, unit length.
cv::Point2d arrow(const Picture& p) {
  const cv::Point2d d = *p.north_to - *p.north_from;
  return d / std::hypot(d.x, d.y);
}

TEST_F(Render, NorthArrowOnlyWhereTheMapHasOne) {
  cv::Mat v(40, 60, CV_8SC1, cv::Scalar(0));
  MapMetadata meta;
  meta.resolution = 0.1;
  const Picture none = draw(OccupancyMap(v, meta), {}, RenderOptions{.crop = false});
  EXPECT_FALSE(none.north_to.has_value());
  const cv::Vec3b ink(60, 20, 20);
  EXPECT_EQ(pixels_near(none.image, none.key_area, ink, 4), 0);

  meta.north = std::numbers::pi / 2;  // +y is north (REP-103's ENU)
  const Picture up = draw(OccupancyMap(v, meta), {}, RenderOptions{.crop = false});
  ASSERT_TRUE(up.north_to.has_value());
  EXPECT_NEAR(arrow(up).x, 0.0, 0.05);
  EXPECT_NEAR(arrow(up).y, -1.0, 0.05);  // up the picture
  EXPECT_GT(pixels_near(up.image, cv::Rect(*up.north_from, *up.north_to + cv::Point(1, 1)) + cv::Size(6, 0) - cv::Point(3, 0),
                        ink, 4),
            10);
  // North along +x: the arrow points right.
  Scene east;
  east.north = 0.0;
  const Picture right = draw(OccupancyMap(v, meta), east, RenderOptions{.crop = false});
  EXPECT_NEAR(arrow(right).x, 1.0, 0.05);
  // A map turned by its origin's yaw (+90 degrees: the image's columns run
  // along the world's +y, its rows down along +x) turns the arrow with it.
  meta.origin.yaw = std::numbers::pi / 2;
  const Picture turned = draw(OccupancyMap(v, meta), {}, RenderOptions{.crop = false});
  EXPECT_NEAR(arrow(turned).x, 1.0, 0.05);
  EXPECT_NEAR(arrow(turned).y, 0.0, 0.05);
  const Picture turned_east = draw(OccupancyMap(v, meta), east, RenderOptions{.crop = false});
  EXPECT_NEAR(arrow(turned_east).x, 0.0, 0.05);
  EXPECT_NEAR(arrow(turned_east).y, 1.0, 0.05);
}

TEST_F(Render, NorthIsReadFromTheMapYaml) {
  const fs::path yaml = write_map(cv::Mat(10, 10, CV_8UC1, cv::Scalar(254)), "north: 1.5708\n");
  const OccupancyMap m = load_map_yaml(yaml);
  ASSERT_TRUE(m.metadata().north.has_value());
  EXPECT_DOUBLE_EQ(*m.metadata().north, 1.5708);
  save_map_yaml(m, dir_ / "again.yaml");
  EXPECT_NEAR(load_map_yaml(dir_ / "again.yaml").metadata().north.value_or(0), 1.5708, 1e-6);
  try {
    load_map_yaml(write_map(cv::Mat(10, 10, CV_8UC1, cv::Scalar(254)), "north: 90\n"));
    FAIL() << "no error";
  } catch (const MapError& e) {
    EXPECT_NE(std::string(e.what()).find("'north'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("radians"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(load_map_yaml(write_map(cv::Mat(10, 10, CV_8UC1, cv::Scalar(254)))).metadata().north.has_value());
}

// Where two pictures differ, as a box (empty when they are the same).
cv::Rect difference(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d, grey;
  cv::absdiff(a, b, d);
  cv::cvtColor(d, grey, cv::COLOR_BGR2GRAY);
  std::vector<cv::Point> pts;
  cv::findNonZero(grey > 40, pts);
  return pts.empty() ? cv::Rect() : cv::boundingRect(pts);
}

Picture room_named(const std::string& name, const RenderOptions& o) {
  cv::Mat v(40, 60, CV_8SC1, cv::Scalar(0));
  MapMetadata meta;
  meta.resolution = 0.1;
  Scene s;
  s.nodes = {{name, SceneNode::Kind::Room, 1.0, 2.0, ""}};
  RenderOptions no_key = o;
  no_key.key = false;
  return draw(OccupancyMap(v, meta), s, no_key);
}

// 'salón' and 'María' are drawn as written: each differs from its
// unaccented spelling only by an accent (a mark a few pixels across above
// one letter), where '??' or a missing-glyph box would change the width.
TEST_F(Render, UnicodeNamesAreDrawnAsWritten) {
  const RenderOptions o{.scale = 4, .crop = false};
  for (const auto& [accented, plain] : {std::pair{"salón", "salon"}, {"María", "Maria"}}) {
    const Picture a = room_named(accented, o), b = room_named(plain, o);
    ASSERT_TRUE(a.freetype) << (a.warnings.empty() ? "" : a.warnings[0]);
    EXPECT_TRUE(a.warnings.empty());
    const cv::Rect d = difference(a.image, b.image);
    EXPECT_GT(d.area(), 0) << accented << " is drawn as " << plain;
    EXPECT_LE(d.width, 8) << accented;
    EXPECT_LE(d.height, 8) << accented;
    // The accent is above the letters' x-height: the text's ink ends lower.
    const cv::Rect ink = difference(a.image, room_named("", o).image);
    EXPECT_LE(d.y, ink.y + 4) << accented << ": the difference is not at the top of the name";
  }
  // Hershey's '?' would be a wider change (and two of them, byte by byte).
  const Picture q = room_named("sal??n", o), plain = room_named("salon", o);
  EXPECT_GT(difference(q.image, plain.image).width, 12);
}

TEST_F(Render, WithoutTheFontNamesFallBackToAsciiWithAWarning) {
  const RenderOptions o{.scale = 4, .crop = false, .font_file = dir_ / "no-such-font.ttf"};
  const Picture a = room_named("salón", o);
  EXPECT_FALSE(a.freetype);
  ASSERT_EQ(a.warnings.size(), 1u);
  EXPECT_NE(a.warnings[0].find("no-such-font.ttf"), std::string::npos) << a.warnings[0];
  EXPECT_NE(a.warnings[0].find("fonts-dejavu-core"), std::string::npos) << a.warnings[0];
  // One '?' per letter it cannot draw, not one per UTF-8 byte.
  EXPECT_EQ(difference(a.image, room_named("sal?n", o).image).area(), 0);
  EXPECT_GT(difference(a.image, room_named("sal??n", o).image).area(), 0);
}

// render()'s warnings go to the stream it is given (a command's error
// stream, so tests and the console can capture them), not to std::cerr.
TEST_F(Render, WarningsGoToTheGivenStream) {
  Scene s;
  s.nodes = {{"salón", SceneNode::Kind::Room, 1.0, 1.0, ""}};
  const RenderOptions o{.scale = 2, .crop = false, .font_file = dir_ / "no-such-font.ttf"};
  std::ostringstream warnings;
  ::testing::internal::CaptureStderr();
  const cv::Mat img = render(free_map(), s, o, warnings);
  const std::string on_stderr = ::testing::internal::GetCapturedStderr();
  EXPECT_FALSE(img.empty());
  EXPECT_EQ(on_stderr, "");
  EXPECT_EQ(warnings.str().rfind("hestia: warning: cannot load the font ", 0), 0u) << warnings.str();
  EXPECT_NE(warnings.str().find("no-such-font.ttf"), std::string::npos) << warnings.str();
}

}  // namespace
}  // namespace hestia::navigation
