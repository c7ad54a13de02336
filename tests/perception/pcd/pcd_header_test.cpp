// The PCD header check every PCD reader runs before PCL (pcd_header.hpp):
// what it accepts (the fuzz seeds, what Hestia writes), what it refuses and
// where it says the fault is, and that load_pcd and read_pcd report through
// it. The refusals include the headers the fuzz target pcd found crashing or
// exhausting PCL (tests/fuzz/regressions/pcd).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "hestia/navigation/map.hpp"
#include "hestia/navigation/octomap.hpp"
#include "hestia/perception/cloud.hpp"
#include "hestia/perception/pcd_header.hpp"

namespace hestia::perception::pcd {
namespace {

namespace fs = std::filesystem;

const std::string kHead = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n";

class PcdHeader : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hestia_pcd_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& bytes) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }
  // The refusal of `bytes`, checked to name the file and `line`.
  std::string refusal(const std::string& bytes, int line) const {
    const fs::path p = write("h.pcd", bytes);
    try {
      (void)check_header(p);
    } catch (const HeaderError& e) {
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind(p.string() + ":" + std::to_string(line) + ":1: not a readable PCD file: ", 0),
                0u)
          << e.what();
      return e.problem();
    }
    ADD_FAILURE() << "accepted: " << bytes;
    return "";
  }
  fs::path dir_;
};

TEST_F(PcdHeader, AcceptsTheFuzzSeedsInEveryEncoding) {
  const fs::path seeds = fs::path(HESTIA_SOURCE_DIR) / "tests" / "fuzz" / "seeds" / "pcd";
  int n = 0;
  for (const auto& e : fs::directory_iterator(seeds)) {
    const Header h = check_header(e.path());
    EXPECT_NE(h.field("x"), nullptr) << e.path();
    EXPECT_EQ(h.width * h.height, h.points) << e.path();
    ++n;
  }
  EXPECT_GE(n, 3);
}

TEST_F(PcdHeader, ReadsWhatSavePcdWrites) {
  Cloud c;
  c.points = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
  c.width = 3;
  const fs::path p = dir_ / "saved.pcd";
  save_pcd(p, c);
  const Header h = check_header(p);
  EXPECT_EQ(h.points, 3u);
  EXPECT_EQ(h.point_step(), 12u);
  EXPECT_EQ(h.data, Encoding::binary);
  EXPECT_GE(fs::file_size(p) - h.data_offset, 36u);  // PCL pads the file to a page
  EXPECT_EQ(load_pcd(p).points.size(), 3u);
}

TEST_F(PcdHeader, AsciiWithoutCountAndHeightTakesOneOfEach) {
  const Header h = check_header(
      write("a.pcd", "# comment\nFIELDS x y z rgb\nSIZE 4 4 4 8\nTYPE F F F U\nWIDTH 2\nPOINTS 2\nDATA ascii\n"
                     "1 2 3 4\n5 6 7 8\n"));
  EXPECT_EQ(h.height, 1u);
  EXPECT_EQ(h.point_step(), 20u);
  EXPECT_EQ(h.data_line, 7);
  ASSERT_NE(h.field("rgb"), nullptr);
  EXPECT_EQ(h.field("rgb")->type, 'U');
}

// Each from a fuzzing finding or a way PCL 1.13 reads a header otherwise
// than it is written: the problem named, on the line at fault.
TEST_F(PcdHeader, RefusesWhatPclWouldMisreadNamingTheLine) {
  struct Case {
    std::string bytes;
    int line;
    std::string says;
  };
  // The size words of a binary_compressed body: compressed, uncompressed.
  const auto words = [](std::uint32_t packed, std::uint32_t unpacked) {
    const std::uint32_t sizes[2] = {packed, unpacked};
    return std::string(reinterpret_cast<const char*>(sizes), sizeof sizes);
  };
  const Case cases[] = {
      // SIZE 10^52: PCL's readHeader cleared gigabytes (fuzz target pcd,
      // regressions/pcd/size_10e52_allocates_in_read_header.pcd).
      {"FIELDS x y z\nSIZE 5555555555555555555555555555555555555555555555555554 4 4\n", 2, "is not a whole number"},
      {"FIELDS x y z\nSIZE 3 4 4\n", 2, "1, 2, 4 or 8 bytes"},
      {"FIELDS x y z\nSIZE 2 4 4\nTYPE F F F\n", 3, "a float is 4 or 8 bytes"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F X\n", 3, "I, U or F"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 0 1\n", 4, "a COUNT of 0 (field y)"},
      {"FIELDS x y z\nSIZE 4 4\n", 2, "SIZE has 2 entries for 3 FIELDS"},
      {"FIELDSX x y z\n", 1, "'FIELDSX' is not a PCD header key"},
      {"FIELDS x y z\nFIELDS x y z\n", 2, "a second FIELDS line"},
      {"FIELDS x y z\nTYPE F F F\nSIZE 4 4 4\n", 3, "SIZE after TYPE"},
      {kHead + "WIDTH 2\n", 8, "a second WIDTH line"},
      {kHead + "POINTS 3\n", 8, "WIDTH x HEIGHT (2 x 1) is not POINTS (3)"},
      {kHead + "POINTS 2\nDATA binary\n" + std::string(23, '\0'), 9, "binary data is shorter than POINTS says"},
      {kHead + "POINTS 2\nDATA ascii\n1 2\n", 9, "ascii data is shorter"},
      {kHead + "POINTS 2\nDATA binary_compressed\n" + words(8, 24) + std::string(4, 'a'), 9,
       "the compressed data is shorter than its size word says"},
      {kHead + "POINTS 2\nDATA binary_compressed\n" + words(8, 30) + std::string(8, 'a'), 9,
       "does not hold WIDTH x HEIGHT points"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 100\nPOINTS 100\nDATA binary_compressed\n" + words(4, 1200) +
           std::string(4, 'a'),
       6, "cannot expand to POINTS points"},
      {kHead + "POINTS 2\nDATA text\n", 9, "DATA must be ascii, binary or binary_compressed"},
      {kHead + "POINTS 2\n", 8, "no DATA line"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 0\n", 5, "HEIGHT 0"},
      {"FIELDS x y z\nSIZE 8 4 4\nTYPE F F F\nCOUNT 1000000 1 1\nWIDTH 1\nPOINTS 1\nDATA binary\n", 7, "more than 1 MiB"},
      {"FIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nCOUNT 1000 1 1\nWIDTH 100000000\nPOINTS 100000000\nDATA binary\n", 7,
       "more than 2 GiB"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\n", 4, "WIDTH x HEIGHT (0 x 1) is not POINTS (1)"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 0\nDATA ascii\n", 5, "no POINTS line before DATA"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n", 6, "ascii data is shorter"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nVIEWPOINT 0 0 0 1 0 0\n", 5, "VIEWPOINT takes 7 numbers"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nVIEWPOINT 0 0 nan 1 0 0 0\n", 5, "not a finite number"},
      {"FIELDS x y z\n SIZE 4 4 4\n", 2, "white space before the key"},
      {"FIELDS x\vy z\n", 1, "a control character (byte 11)"},
      {"FIELDS x y z\n\r\n", 2, "only a carriage return"},
      {"VERSION 0.7\n", 1, "no DATA line"},
      // PCL reads header lines after DATA too: a FIELDS line there made
      // its ascii reader write past the buffer (fuzz target pcd,
      // regressions/pcd/fields_after_data_overflows_ascii_body.pcd).
      {kHead + "POINTS 2\nDATA ascii\n\n# c\nFIELDS x y z w\n1 2 3 4\n1 2 3 4\n", 12,
       "a FIELDS line after DATA, which PCL would take as header"},
      {kHead + "POINTS 2\nDATA ascii\n  DATAX\n1 2 3\n1 2 3\n", 10, "a DATA line after DATA"},
      {kHead + "POINTS 2\nDATA binary\nCOLUMNS" + std::string(17, '\0'), 10, "a COLUMNS line after DATA"},
      {"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 0\nPOINTS 0\nDATA ascii\n", 7, ""},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.bytes);
    if (c.says.empty()) {  // no points at all: an empty cloud, accepted
      EXPECT_EQ(check_header(write("empty.pcd", c.bytes)).points, 0u);
      continue;
    }
    const std::string problem = refusal(c.bytes, c.line);
    EXPECT_NE(problem.find(c.says), std::string::npos) << problem;
  }
  try {
    (void)check_header(dir_ / "missing.pcd");
    ADD_FAILURE() << "no error";
  } catch (const HeaderError& e) {
    EXPECT_NE(e.problem().find("cannot be opened"), std::string::npos) << e.what();
  }
}

TEST_F(PcdHeader, RefusesEveryFuzzRegressionInput) {
  const fs::path dir = fs::path(HESTIA_SOURCE_DIR) / "tests" / "fuzz" / "regressions" / "pcd";
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_THROW((void)check_header(e.path()), HeaderError) << e.path();
}

// Both readers of PCD files refuse through the one check, each in its own
// error type, naming the file and the line.
TEST_F(PcdHeader, LoadPcdAndReadPcdReportTheSharedCheck) {
  const fs::path p = write("big.pcd", "FIELDS x y z\nSIZE 5555555555555555555555555555555555555 4 4\n");
  try {
    (void)load_pcd(p);
    ADD_FAILURE() << "no error";
  } catch (const CloudError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(p.string() + ":2:1: not a readable PCD file: SIZE '", 0), 0u) << e.what();
  }
  try {
    (void)navigation::read_pcd(p);
    ADD_FAILURE() << "no error";
  } catch (const navigation::MapError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(p.string() + ": line 2: not a readable PCD file: SIZE '", 0), 0u)
        << e.what();
  }
  // Navigation needs x, y, z as single 4-byte floats; perception takes doubles too.
  const fs::path doubles = write("d.pcd", "FIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
  EXPECT_EQ(load_pcd(doubles).points.size(), 1u);
  try {
    (void)navigation::read_pcd(doubles);
    ADD_FAILURE() << "no error";
  } catch (const navigation::MapError& e) {
    EXPECT_NE(std::string(e.what()).find("field x must be one 4-byte float"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hestia::perception::pcd
