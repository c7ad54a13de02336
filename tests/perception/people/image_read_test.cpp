// people::read_image bounds an image before decoding it: the file size,
// and the width and height its header declares (a PNG of a few hundred
// bytes can declare 30 000 x 30 000 pixels, which OpenCV would allocate).
// Images are made here by OpenCV's encoders and, for the bombs, their size
// fields patched: the refusal comes before the decoder would see the
// damaged checksum.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "hestia/perception/people/detect.hpp"

namespace pp = hestia::perception::people;
namespace fs = std::filesystem;

namespace {

class ImageRead : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hestia_image_read_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::vector<unsigned char>& bytes) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                             static_cast<std::streamsize>(bytes.size()));
    return p;
  }
  static std::vector<unsigned char> encode(const std::string& ext, int width, int height) {
    std::vector<unsigned char> out;
    cv::imencode(ext, cv::Mat(height, width, ext == ".ppm" ? CV_8UC3 : CV_8UC1, cv::Scalar::all(90)), out);
    return out;
  }
  static void put_be(std::vector<unsigned char>& b, std::size_t at, std::uint32_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<unsigned char>(v >> (8 * (bytes - 1 - i)));
  }
  static void put_le(std::vector<unsigned char>& b, std::size_t at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<unsigned char>(v >> (8 * i));
  }
  // The message of read_image's refusal of `file`.
  static std::string refusal(const fs::path& file) {
    try {
      (void)pp::read_image(file);
    } catch (const pp::PeopleError& e) {
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
      return e.what();
    }
    ADD_FAILURE() << "read " << file;
    return "";
  }
  fs::path dir_;
};

TEST_F(ImageRead, ReadsEachFormatItBoundsAtItsSize) {
  for (const char* ext : {".png", ".jpg", ".pgm", ".ppm", ".bmp"}) {
    const cv::Mat m = pp::read_image(write(std::string("ok") + ext, encode(ext, 21, 13)));
    EXPECT_EQ(m.cols, 21) << ext;
    EXPECT_EQ(m.rows, 13) << ext;
    EXPECT_EQ(m.channels(), 3) << ext;
  }
}

// The bound reads a PNM header as the decoder does: here 3 x 7, maximum 2.
TEST_F(ImageRead, APnmHeaderIsBoundedAsOpenCvDecodesIt) {
  std::string pgm = "P2\n3#7\n2\n";
  for (int i = 0; i < 21; ++i) pgm += std::to_string(i % 3) + " ";
  const cv::Mat m = pp::read_image(write("hash.pgm", std::vector<unsigned char>(pgm.begin(), pgm.end())));
  EXPECT_EQ(m.cols, 3);
  EXPECT_EQ(m.rows, 7);
}

TEST_F(ImageRead, APngDeclaringHugeDimensionsIsRefusedBeforeDecoding) {
  std::vector<unsigned char> png = encode(".png", 4, 4);
  put_be(png, 16, 30000, 4);  // IHDR width
  put_be(png, 20, 30000, 4);  // IHDR height
  const std::string e = refusal(write("bomb.png", png));
  EXPECT_NE(e.find("is a PNG of 30000 x 30000 pixels"), std::string::npos) << e;
  EXPECT_NE(e.find("16384 pixels a side and 50 megapixels at most"), std::string::npos) << e;
}

// A photo cut short (an interrupted copy) is refused from its header: its
// bytes cannot hold the pixels it declares. OpenCV would allocate them and
// decode a part, or nothing.
TEST_F(ImageRead, AFileCutShortIsRefusedBeforeDecoding) {
  std::vector<unsigned char> ppm = encode(".ppm", 300, 200);
  ppm.resize(1000);
  const std::string e = refusal(write("cut.ppm", ppm));
  EXPECT_NE(e.find("is cut short or damaged: its PNM header declares 300 x 200 pixels, and its 1000 bytes hold at most "
                   "333; copy or export the photo again"),
            std::string::npos)
      << e;
  std::vector<unsigned char> png = encode(".png", 4, 4);
  put_be(png, 16, 16000, 4);  // within every bound but what 80-odd bytes can inflate to
  put_be(png, 20, 3000, 4);
  EXPECT_NE(refusal(write("short.png", png)).find("its PNG header declares 16000 x 3000 pixels"), std::string::npos);
}

TEST_F(ImageRead, EachLimitAndFormatIsChecked) {
  // A real, decodable image one pixel too wide.
  EXPECT_NE(refusal(write("wide.png", encode(".png", 16385, 1))).find("16385 x 1 pixels"), std::string::npos);
  // Within the sides, beyond the pixels: 8000 x 8000 = 64 megapixels.
  std::vector<unsigned char> jpg = encode(".jpg", 8, 8);
  std::size_t sof = 2;
  while (!(jpg[sof] == 0xFF && jpg[sof + 1] == 0xC0)) sof += 2 + (std::size_t{jpg[sof + 2]} << 8 | jpg[sof + 3]);
  put_be(jpg, sof + 5, 8000, 2);  // height
  put_be(jpg, sof + 7, 8000, 2);  // width
  EXPECT_NE(refusal(write("big.jpg", jpg)).find("is a JPEG of 8000 x 8000 pixels"), std::string::npos);
  const std::string pgm = "P5\n# a comment\n20000 3\n255\n";
  EXPECT_NE(refusal(write("tall.pgm", std::vector<unsigned char>(pgm.begin(), pgm.end())))
                .find("is a PNM of 20000 x 3 pixels"),
            std::string::npos);
  // A '#' right after the width starts no comment for OpenCV, which reads
  // the height after it (fuzz finding 23: netpbm's reading would say 1255 x 5).
  const std::string hash = "P2\n1255#539111\n5P";
  EXPECT_NE(refusal(write("hash.pgm", std::vector<unsigned char>(hash.begin(), hash.end())))
                .find("is a PNM of 1255 x 539111 pixels"),
            std::string::npos);
  std::vector<unsigned char> bmp = encode(".bmp", 4, 4);
  put_le(bmp, 22, static_cast<std::uint32_t>(-70000));  // a top-down image 70 000 rows tall
  EXPECT_NE(refusal(write("tall.bmp", bmp)).find("is a BMP of 4 x 70000 pixels"), std::string::npos);
  const std::string gif = "GIF89a\x01\x00\x01\x00";
  EXPECT_NE(refusal(write("x.gif", std::vector<unsigned char>(gif.begin(), gif.end())))
                .find("Hestia reads PNG, JPEG, PGM/PPM and BMP files"),
            std::string::npos);
  // The file size first (a sparse file: no 100 MiB written).
  const fs::path huge = write("huge.png", encode(".png", 4, 4));
  fs::resize_file(huge, pp::kMaxImageBytes + 1);
  EXPECT_NE(refusal(huge).find("bytes; Hestia reads image files of 100 MiB at most"), std::string::npos);
}

}  // namespace
