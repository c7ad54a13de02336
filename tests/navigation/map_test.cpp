#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "hestia/navigation/map.hpp"
#include "test_util.hpp"

namespace hestia::navigation {
namespace {

using test::TempDir;

class MapLoad : public TempDir {};

std::string error_of(const std::filesystem::path& yaml) {
  try {
    (void)load_map_yaml(yaml);
  } catch (const MapError& e) {
    return e.what();
  }
  return "(no error)";
}

// 4 rows x 6 cols: free (254) except a black cell at the top-left and a grey
// (unknown) cell at the bottom-right.
cv::Mat small_image() {
  cv::Mat img(4, 6, CV_8UC1, cv::Scalar(254));
  img.at<uchar>(0, 0) = 0;
  img.at<uchar>(3, 5) = 205;
  return img;
}

TEST_F(MapLoad, TrinaryCellsAndRowZeroIsTop) {
  const auto yaml = write_map(small_image(), "", 0.5, "[-1.0, 2.0, 0.0]");
  const OccupancyMap m = load_map_yaml(yaml);
  EXPECT_EQ(m.rows(), 4);
  EXPECT_EQ(m.cols(), 6);
  EXPECT_DOUBLE_EQ(m.resolution(), 0.5);
  EXPECT_EQ(m.state({0, 0}), CellState::Occupied);
  EXPECT_EQ(m.state({3, 5}), CellState::Unknown);
  EXPECT_EQ(m.state({1, 1}), CellState::Free);
  // Row 0 is the top: the black cell is at the largest y, smallest x.
  const Point2 top_left = m.cell_center({0, 0});
  EXPECT_DOUBLE_EQ(top_left.x, -1.0 + 0.25);
  EXPECT_DOUBLE_EQ(top_left.y, 2.0 + 4 * 0.5 - 0.25);
  const Point2 bottom_right = m.cell_center({3, 5});
  EXPECT_DOUBLE_EQ(bottom_right.x, -1.0 + 6 * 0.5 - 0.25);
  EXPECT_DOUBLE_EQ(bottom_right.y, 2.0 + 0.25);
  EXPECT_EQ(m.world_to_cell(-0.9, 3.9), (CellIndex{0, 0}));
  EXPECT_EQ(m.world_to_cell(-1.0 + 0.01, 2.0 + 0.01), (CellIndex{3, 0}));
  EXPECT_FALSE(m.contains(m.world_to_cell(-1.01, 2.5)));
  EXPECT_FALSE(m.contains(m.world_to_cell(0.0, 4.01)));
  EXPECT_EQ(m.metadata().image, yaml.parent_path() / "map.pgm");
}

TEST_F(MapLoad, CellCentreRoundTrips) {
  const OccupancyMap m = load_map_yaml(write_map(small_image(), "", 0.05, "[-12.5, -12.5, 0.3]"));
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) {
      const Point2 p = m.cell_center({r, c});
      EXPECT_EQ(m.world_to_cell(p.x, p.y), (CellIndex{r, c}));
    }
}

TEST_F(MapLoad, OriginYawRotatesTheGrid) {
  const OccupancyMap m = load_map_yaml(write_map(small_image(), "", 1.0, "[0.0, 0.0, 1.5707963267948966]"));
  // The image's x axis (columns) points north: the bottom-left cell's centre
  // is at (-0.5, 0.5), the next column's at (-0.5, 1.5).
  const Point2 a = m.cell_center({3, 0}), b = m.cell_center({3, 1});
  EXPECT_NEAR(a.x, -0.5, 1e-9);
  EXPECT_NEAR(a.y, 0.5, 1e-9);
  EXPECT_NEAR(b.x, -0.5, 1e-9);
  EXPECT_NEAR(b.y, 1.5, 1e-9);
}

TEST_F(MapLoad, NegateInvertsTheImage) {
  write_map(small_image());
  const OccupancyMap m =
      load_map_yaml(write("n.yaml", "image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 1\n"));
  EXPECT_EQ(m.state({0, 0}), CellState::Free);      // black = 0 -> p = 0
  EXPECT_EQ(m.state({1, 1}), CellState::Occupied);  // 254 -> p ~ 1
}

TEST_F(MapLoad, DefaultsWhenOptionalFieldsAreAbsent) {
  write_map(small_image());
  const OccupancyMap m = load_map_yaml(write("d.yaml", "image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n"));
  EXPECT_FALSE(m.metadata().negate);
  EXPECT_DOUBLE_EQ(m.metadata().occupied_thresh, 0.65);
  EXPECT_DOUBLE_EQ(m.metadata().free_thresh, 0.196);
  EXPECT_EQ(m.metadata().mode, "trinary");
}

TEST_F(MapLoad, ScaleModeKeepsIntermediateValues) {
  cv::Mat img(1, 3, CV_8UC1);
  img.at<uchar>(0, 0) = 254;  // free
  img.at<uchar>(0, 1) = 150;  // p = 0.41: between the thresholds
  img.at<uchar>(0, 2) = 10;   // occupied
  const OccupancyMap m = load_map_yaml(write_map(img, "mode: scale\n"));
  EXPECT_EQ(m.value({0, 0}), 0);
  EXPECT_GT(m.value({0, 1}), 0);
  EXPECT_LT(m.value({0, 1}), 100);
  EXPECT_EQ(m.value({0, 2}), 100);
  EXPECT_EQ(m.state({0, 1}), CellState::Unknown);
  const OccupancyMap t = load_map_yaml(write_map(img));
  EXPECT_EQ(t.value({0, 1}), -1);
}

TEST_F(MapLoad, ReadsPngAndColour) {
  cv::Mat img(2, 2, CV_8UC3, cv::Scalar(254, 254, 254));
  img.at<cv::Vec3b>(1, 1) = cv::Vec3b(0, 0, 0);
  const OccupancyMap m = load_map_yaml(write_map(img, "", 0.1, "[0, 0, 0]", "map.png"));
  EXPECT_EQ(m.state({0, 0}), CellState::Free);
  EXPECT_EQ(m.state({1, 1}), CellState::Occupied);
}

// A PGM sample is a fraction of the header's maxval (map_server's reading),
// whatever OpenCV does with it (it scales only text 8-bit samples), and a
// 16-bit PNG is scaled to 8 bits. Found by the map fuzz target (a PGM of
// maxval 510), which first hit an in-place conversion of a const image,
// before that change landed.
TEST_F(MapLoad, PgmSamplesAreFractionsOfTheirMaxvalAnd16BitImagesRead) {
  const auto yaml = write("m.yaml", "image: deep.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  static const char k16[] = "P5\n3 2\n510\n\x01\xfc\x00\x00\x01\x90\x00\x00\x01\xfc\x01\xfc";
  static const char k15[] = "P5\n3 2\n15\n\x0f\x00\x0c\x00\x0f\x0f";
  for (const std::string& pgm : {std::string("P2\n3 2\n510\n508 0 400\n0 508 508\n"), std::string(k16, sizeof k16 - 1),
                                 std::string(k15, sizeof k15 - 1), std::string("P2\n3 2\n15\n15 0 12\n0 15 15\n")}) {
    write("deep.pgm", pgm);
    SCOPED_TRACE(pgm.substr(0, 9));
    const OccupancyMap m = load_map_yaml(yaml);
    EXPECT_EQ(m.state({0, 0}), CellState::Free);
    EXPECT_EQ(m.state({0, 1}), CellState::Occupied);
    EXPECT_EQ(m.state({0, 2}), CellState::Unknown);  // 400/510 or 12/15 of white: p = 0.22 or 0.2, between the thresholds
  }
  cv::Mat png(2, 2, CV_16UC1, cv::Scalar(65535));
  png.at<std::uint16_t>(1, 0) = 0;
  EXPECT_EQ(load_map_yaml(write_map(png, "", 0.1, "[0, 0, 0]", "deep.png")).state({1, 0}), CellState::Occupied);
}

TEST_F(MapLoad, AbsoluteImagePath) {
  write_map(small_image());
  const auto yaml = write("sub.yaml", "image: " + (dir_ / "map.pgm").string() + "\nresolution: 0.1\norigin: [0, 0, 0]\n");
  EXPECT_EQ(load_map_yaml(yaml).cols(), 6);
}

TEST_F(MapLoad, MissingImageNamesTheFileAndField) {
  const auto yaml = write("m.yaml", "image: nothere.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  const std::string e = error_of(yaml);
  EXPECT_NE(e.find(yaml.string()), std::string::npos) << e;
  EXPECT_NE(e.find("field 'image'"), std::string::npos) << e;
  EXPECT_NE(e.find("nothere.pgm"), std::string::npos) << e;
}

TEST_F(MapLoad, UnreadableImage) {
  write("junk.pgm", "this is not an image");
  const std::string e = error_of(write("m.yaml", "image: junk.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n"));
  EXPECT_NE(e.find("cannot read"), std::string::npos) << e;
}

// A map image cut short (an interrupted copy) is refused from its header,
// before OpenCV allocates what the header declares.
TEST_F(MapLoad, AnImageCutShortIsRefusedBeforeDecoding) {
  std::vector<unsigned char> pgm;
  cv::imencode(".pgm", cv::Mat(400, 500, CV_8UC1, cv::Scalar(254)), pgm);
  const auto yaml = write("m.yaml", "image: cut.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  std::ofstream(dir_ / "cut.pgm", std::ios::binary).write(reinterpret_cast<const char*>(pgm.data()), 4000);
  const std::string e = error_of(yaml);
  EXPECT_NE(e.find(yaml.string()), std::string::npos) << e;
  EXPECT_NE(e.find("cut.pgm is cut short or damaged: its PNM header declares 500 x 400 pixels, and its 4000 bytes "
                   "hold at most 4000; copy or save the map again"),
            std::string::npos)
      << e;
  // The whole file reads.
  std::ofstream(dir_ / "cut.pgm", std::ios::binary).write(reinterpret_cast<const char*>(pgm.data()),
                                                          static_cast<std::streamsize>(pgm.size()));
  EXPECT_EQ(load_map_yaml(yaml).cols(), 500);
}

TEST_F(MapLoad, AnImageBeyondTheCellBoundIsRefusedFromItsHeader) {
  const auto yaml = write("m.yaml", "image: big.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  write("big.pgm", "P5\n20000 20000\n255\n");  // 4 * 10^8 cells, declared in 20 bytes
  const std::string e = error_of(yaml);
  EXPECT_NE(e.find("is a PNM of 20000 x 20000 pixels; Hestia reads maps of 268435456 cells at most"), std::string::npos)
      << e;
}

TEST_F(MapLoad, MissingFields) {
  write_map(small_image());
  EXPECT_NE(error_of(write("a.yaml", "resolution: 0.1\norigin: [0, 0, 0]\n")).find("missing field 'image'"),
            std::string::npos);
  EXPECT_NE(error_of(write("b.yaml", "image: map.pgm\norigin: [0, 0, 0]\n")).find("missing field 'resolution'"),
            std::string::npos);
  EXPECT_NE(error_of(write("c.yaml", "image: map.pgm\nresolution: 0.1\n")).find("missing field 'origin'"),
            std::string::npos);
}

TEST_F(MapLoad, BadResolution) {
  write_map(small_image());
  for (const char* r : {"0", "-0.05"}) {
    const std::string e =
        error_of(write("r.yaml", std::string("image: map.pgm\nresolution: ") + r + "\norigin: [0, 0, 0]\n"));
    EXPECT_NE(e.find("'resolution' (line 2:13) must be > 0"), std::string::npos) << e;
  }
  const std::string e = error_of(write("s.yaml", "image: map.pgm\nresolution: fine\norigin: [0, 0, 0]\n"));
  EXPECT_NE(e.find("field 'resolution' (line 2:13) must be metres per cell"), std::string::npos) << e;
}

TEST_F(MapLoad, BadOrigin) {
  write_map(small_image());
  const std::string e = error_of(write("o.yaml", "image: map.pgm\nresolution: 0.1\norigin: [0, 0]\n"));
  EXPECT_NE(e.find("'origin' (line 3:9) must be [x, y, yaw]"), std::string::npos) << e;
}

TEST_F(MapLoad, BadThresholds) {
  write_map(small_image());
  const std::string head = "image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n";
  std::string e = error_of(write("t1.yaml", head + "occupied_thresh: 1.5\n"));
  EXPECT_NE(e.find("'occupied_thresh' (line 4:18) must be in [0, 1], not 1.5"), std::string::npos) << e;
  e = error_of(write("t2.yaml", head + "free_thresh: -0.1\n"));
  EXPECT_NE(e.find("'free_thresh' (line 4:14) must be in [0, 1]"), std::string::npos) << e;
  e = error_of(write("t3.yaml", head + "occupied_thresh: 0.3\nfree_thresh: 0.3\n"));
  EXPECT_NE(e.find("free_thresh (0.3) must be below occupied_thresh (0.3)"), std::string::npos) << e;
}

TEST_F(MapLoad, BadMode) {
  write_map(small_image());
  const std::string e = error_of(write("m.yaml", "image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nmode: raw\n"));
  EXPECT_NE(e.find("must be trinary or scale, not 'raw'"), std::string::npos) << e;
}

TEST_F(MapLoad, SyntaxErrorHasLineAndColumn) {
  const auto yaml = write("bad.yaml", "image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0\n");
  const std::string e = error_of(yaml);
  EXPECT_NE(e.find(yaml.string() + ": line "), std::string::npos) << e;
  EXPECT_NE(e.find("not valid YAML"), std::string::npos) << e;
}

TEST_F(MapLoad, MissingYaml) {
  const std::string e = error_of(dir_ / "none.yaml");
  EXPECT_NE(e.find("none.yaml: cannot open the map YAML"), std::string::npos) << e;
}

TEST_F(MapLoad, NotAMapping) {
  const std::string e = error_of(write("l.yaml", "- 1\n- 2\n"));
  EXPECT_NE(e.find("not a map_server YAML"), std::string::npos) << e;
}

TEST(MapAws, LoadsTheRealHouse) {
  const auto yaml = test::aws_map_yaml();
  if (yaml.empty()) GTEST_SKIP() << "../shared/data/aws_small_house is absent: the real-map test needs it";
  const OccupancyMap m = load_map_yaml(yaml);
  EXPECT_EQ(m.rows(), 500);
  EXPECT_EQ(m.cols(), 500);
  EXPECT_DOUBLE_EQ(m.resolution(), 0.05);
  EXPECT_DOUBLE_EQ(m.origin().x, -12.5);
  // The image has 63021 free (254), 3442 occupied (0) and the rest unknown (205).
  int free = 0, occ = 0, unk = 0;
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) {
      const auto s = m.state({r, c});
      (s == CellState::Free ? free : s == CellState::Occupied ? occ : unk)++;
    }
  EXPECT_EQ(free, 63021);
  EXPECT_EQ(occ, 3442);
  EXPECT_EQ(unk, 500 * 500 - 63021 - 3442);
  // The house spans about x in [-9.4, 9.5], y in [-5.8, 5.6]: the centre of
  // the living room is free, a point far north of the house is unknown.
  EXPECT_EQ(m.state(m.world_to_cell(1.0, 0.0)), CellState::Free);
  EXPECT_EQ(m.state(m.world_to_cell(0.0, 8.0)), CellState::Unknown);
  // North is up: the house's north wall near y = 5.55 is in the image's upper half.
  EXPECT_LT(m.world_to_cell(0.0, 5.5).row, 250);
}

}  // namespace
}  // namespace hestia::navigation
