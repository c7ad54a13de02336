// perception::image::declared_size: the size a header declares, and the
// bound on the pixels a file of that many bytes can hold. The bound must
// never refuse a complete file, so it is checked against OpenCV's own
// encoders at their densest (a uniform image, the strongest compression),
// and it must refuse files cut far short of what they declare.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "hestia/perception/image/declared_size.hpp"

namespace img = hestia::perception::image;

namespace {

std::vector<unsigned char> encode(const std::string& ext, const cv::Mat& m, const std::vector<int>& params = {}) {
  std::vector<unsigned char> out;
  EXPECT_TRUE(cv::imencode(ext, m, out, params)) << ext;
  return out;
}

img::DeclaredSize size_of(const std::vector<unsigned char>& b) {
  const auto s = img::declared_size(b.data(), b.size());
  EXPECT_TRUE(s.has_value());
  return s.value_or(img::DeclaredSize{});
}

struct Encoding {
  const char* ext;
  int type;
  std::vector<int> params;
  const char* format;
};

const std::vector<Encoding>& encodings() {
  static const std::vector<Encoding> all = {
      {".png", CV_8UC1, {cv::IMWRITE_PNG_COMPRESSION, 9}, "PNG"},
      {".png", CV_8UC3, {cv::IMWRITE_PNG_COMPRESSION, 9}, "PNG"},
      {".png", CV_8UC1, {cv::IMWRITE_PNG_BILEVEL, 1}, "PNG"},
      {".jpg", CV_8UC1, {cv::IMWRITE_JPEG_QUALITY, 1}, "JPEG"},
      {".jpg", CV_8UC3, {cv::IMWRITE_JPEG_QUALITY, 1, cv::IMWRITE_JPEG_PROGRESSIVE, 1}, "JPEG"},
      {".pbm", CV_8UC1, {cv::IMWRITE_PXM_BINARY, 1}, "PNM"},
      {".pgm", CV_8UC1, {cv::IMWRITE_PXM_BINARY, 1}, "PNM"},
      {".pgm", CV_8UC1, {cv::IMWRITE_PXM_BINARY, 0}, "PNM"},
      {".ppm", CV_8UC3, {cv::IMWRITE_PXM_BINARY, 1}, "PNM"},
      {".bmp", CV_8UC1, {}, "BMP"},
      {".bmp", CV_8UC3, {}, "BMP"},
  };
  return all;
}

TEST(DeclaredSize, EveryCompleteFileOfTheEncodersIsHoldable) {
  for (const Encoding& e : encodings())
    for (const cv::Size wh : {cv::Size(1, 1), cv::Size(3000, 2000), cv::Size(8000, 1), cv::Size(1, 8000)}) {
      const std::vector<unsigned char> b = encode(e.ext, cv::Mat(wh, e.type, cv::Scalar::all(0)), e.params);
      const img::DeclaredSize s = size_of(b);
      SCOPED_TRACE(std::string(e.ext) + " " + std::to_string(wh.width) + " x " + std::to_string(wh.height) + ", " +
                   std::to_string(b.size()) + " bytes");
      EXPECT_EQ(s.format, e.format);
      EXPECT_EQ(s.width, static_cast<std::uint64_t>(wh.width));
      EXPECT_EQ(s.height, static_cast<std::uint64_t>(wh.height));
      EXPECT_TRUE(s.holdable()) << "at most " << s.most_pixels;
    }
}

TEST(DeclaredSize, AFileCutFarShortIsNotHoldable) {
  cv::Mat noise(1000, 1000, CV_8UC3);
  cv::randu(noise, cv::Scalar::all(0), cv::Scalar::all(255));
  for (const Encoding& e : encodings()) {
    std::vector<unsigned char> b = encode(e.ext, e.type == CV_8UC1 ? cv::Mat(1000, 1000, CV_8UC1, cv::Scalar(7)) : noise,
                                          e.params);
    // Formats that store their samples are refused with a third of the
    // file; the others (a bound from their densest coding) with little
    // more than their headers.
    const bool stored = e.format == std::string("PNM") || e.format == std::string("BMP");
    b.resize(stored ? b.size() / 3 : std::string(e.format) == "PNG" ? 33 : 400);
    SCOPED_TRACE(std::string(e.ext) + " cut to " + std::to_string(b.size()) + " bytes");
    const img::DeclaredSize s = size_of(b);
    EXPECT_EQ(s.pixels(), 1000u * 1000u);
    EXPECT_FALSE(s.holdable()) << "at most " << s.most_pixels;
  }
}

TEST(DeclaredSize, CodingsWithNoDensityFloorAreUnbounded) {
  // JPEG with arithmetic coding: the baseline frame marker C0 made C9.
  std::vector<unsigned char> jpg = encode(".jpg", cv::Mat(8, 8, CV_8UC1, cv::Scalar(9)));
  std::size_t sof = 2;
  while (!(jpg[sof] == 0xFF && jpg[sof + 1] == 0xC0)) sof += 2 + (std::size_t{jpg[sof + 2]} << 8 | jpg[sof + 3]);
  EXPECT_LT(size_of(jpg).most_pixels, img::kUnbounded);
  jpg[sof + 1] = 0xC9;
  EXPECT_EQ(size_of(jpg).most_pixels, img::kUnbounded);
  // BMP with run-length coding (compression 1).
  std::vector<unsigned char> bmp = encode(".bmp", cv::Mat(8, 8, CV_8UC1, cv::Scalar(9)));
  EXPECT_LT(size_of(bmp).most_pixels, img::kUnbounded);
  bmp[30] = 1;
  EXPECT_EQ(size_of(bmp).most_pixels, img::kUnbounded);
}

TEST(DeclaredSize, PixelsSaturateRatherThanWrap) {
  img::DeclaredSize s{"PNM", std::uint64_t{1} << 40, std::uint64_t{1} << 40, 100};
  EXPECT_EQ(s.pixels(), img::kUnbounded);
  EXPECT_FALSE(s.holdable());
  const std::string text = "P5\n999999999999999 999999999999999\n255\n";
  const auto big = img::declared_size(reinterpret_cast<const unsigned char*>(text.data()), text.size());
  ASSERT_TRUE(big.has_value());
  EXPECT_FALSE(big->holdable());
}

TEST(DeclaredSize, NoneForOtherFormatsOrHeadersCutShort) {
  for (const std::string& t : {std::string("GIF89a\x01\x00\x01\x00"), std::string("P5\n12"), std::string("\x89PNG\r\n\x1a\n"),
                              std::string("BM"), std::string()})
    EXPECT_FALSE(img::declared_size(reinterpret_cast<const unsigned char*>(t.data()), t.size()).has_value()) << t;
}

}  // namespace
