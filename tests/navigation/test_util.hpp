// Helpers for the navigation tests: temp folders and synthetic maps.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

namespace hestia::navigation::test {

namespace fs = std::filesystem;

// The real AWS small house map, or empty when ../shared/data is absent.
inline fs::path aws_map_yaml() {
  const fs::path p = fs::path(HESTIA_SOURCE_DIR) / ".." / "shared" / "data" / "aws_small_house" / "map.yaml";
  return fs::exists(p) ? p : fs::path();
}

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("hestia_nav_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
  // Writes image + YAML (origin x y, resolution res) and returns the YAML path.
  fs::path write_map(const cv::Mat& img, const std::string& extra = "", double res = 0.1,
                     const std::string& origin = "[0.0, 0.0, 0.0]", const std::string& image = "map.pgm") {
    cv::imwrite((dir_ / image).string(), img);
    return write("map.yaml", "image: " + image + "\nresolution: " + std::to_string(res) + "\norigin: " + origin +
                                 "\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n" + extra);
  }

  fs::path dir_;
};

// How many pixels of `box` (clipped to the image) are within `tolerance` of
// `colour` in every channel (BGR): the render and plan-picture tests use it
// to tell that a mark was drawn.
inline int pixels_near(const cv::Mat& img, const cv::Rect& box, const cv::Vec3b& colour, int tolerance = 12) {
  int n = 0;
  const cv::Rect in = box & cv::Rect(0, 0, img.cols, img.rows);
  for (int r = in.y; r < in.y + in.height; ++r)
    for (int c = in.x; c < in.x + in.width; ++c) {
      const cv::Vec3b p = img.at<cv::Vec3b>(r, c);
      if (std::abs(p[0] - colour[0]) <= tolerance && std::abs(p[1] - colour[1]) <= tolerance &&
          std::abs(p[2] - colour[2]) <= tolerance)
        ++n;
    }
  return n;
}

}  // namespace hestia::navigation::test
