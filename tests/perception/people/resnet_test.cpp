// ResnetExtractor against the reference implementation (issue #18): the same
// 150 x 150 inputs through face-api.js's own FaceRecognitionNet (node, the
// package's bundled TF.js CPU backend and its own weight decoding:
// face_reference.mjs) and through Hestia's OpenCV DNN graph. Skips only when
// node or the npm package is absent outside CI (scripts/install-deps.sh
// installs both); in CI ($CI set) their absence fails.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "hestia/perception/people/detect.hpp"
#include "hestia/perception/people/features.hpp"
#include "orl.hpp"

namespace pp = hestia::perception::people;
namespace fs = std::filesystem;

namespace {

fs::path package_dir() {
  return fs::path(HESTIA_SOURCE_DIR) / "third_party" / "face-models" / "node_modules" / "@vladmandic" / "face-api";
}

std::string run(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return {};
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, pipe.get())) out.append(buf, n);
  return out;
}

bool have_node() { return std::system("node --version > /dev/null 2>&1") == 0; }

#define REQUIRE_REFERENCE()                                                                              \
  do {                                                                                                   \
    const bool ok = have_node() && fs::exists(package_dir() / "dist" / "face-api.esm.js");              \
    if (!ok && std::getenv("CI")) FAIL() << "node or " << package_dir() << " missing in CI: run scripts/install-deps.sh"; \
    if (!ok) GTEST_SKIP() << "node or " << package_dir() << " absent: run scripts/install-deps.sh";   \
  } while (0)

}  // namespace

TEST(ResnetReference, DescriptorsMatchFaceApiJs) {
  REQUIRE_REFERENCE();
  HESTIA_REQUIRE_ORL();
  const pp::ResnetExtractor ex(package_dir() / "model");
  // ORL crops (a development person, a cohort person, a test person) the way
  // extract() makes them, and one random colour image, which checks the
  // channel order and means (gray inputs have R = G = B).
  std::vector<cv::Mat> inputs;
  for (const auto& [s, i] : {std::pair{1, 1}, std::pair{7, 4}, std::pair{15, 9}, std::pair{18, 2}}) {
    const cv::Mat img = cv::imread(hestia::testing::orl_image(s, i).string(), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(img.empty());
    inputs.push_back(ex.input_image(pp::aligned_crop(img, pp::Target::Face)));
  }
  cv::Mat noise(pp::ResnetExtractor::kInput, pp::ResnetExtractor::kInput, CV_8UC3);
  cv::randu(noise, cv::Scalar::all(0), cv::Scalar::all(256));
  inputs.push_back(noise);

  const fs::path raw = fs::temp_directory_path() / ("hestia-resnet-ref-" + std::to_string(::getpid()) + ".raw");
  {
    std::ofstream out(raw, std::ios::binary);
    for (const cv::Mat& m : inputs)
      for (int y = 0; y < m.rows; ++y)
        for (int x = 0; x < m.cols; ++x)
          for (int c = 0; c < 3; ++c) {
            const unsigned char v = m.channels() == 1 ? m.at<unsigned char>(y, x) : m.at<cv::Vec3b>(y, x)[c];
            out.put(static_cast<char>(v));
          }
  }
  const fs::path script = fs::path(HESTIA_SOURCE_DIR) / "tests" / "perception" / "people" / "face_reference.mjs";
  const std::string out = run("node '" + script.string() + "' '" + package_dir().string() + "' '" + raw.string() +
                              "' " + std::to_string(inputs.size()) + " 2>/dev/null");
  fs::remove(raw);
  std::vector<std::vector<float>> ref;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);)
    if (!line.empty() && line[0] == '[') ref.push_back(nlohmann::json::parse(line).get<std::vector<float>>());
  ASSERT_EQ(ref.size(), inputs.size()) << "face_reference.mjs printed:\n" << out;

  for (std::size_t k = 0; k < inputs.size(); ++k) {
    const pp::Feature mine = ex.descriptor(inputs[k]);
    ASSERT_EQ(mine.size(), 128u);
    ASSERT_EQ(ref[k].size(), 128u);
    double dot = 0, na = 0, nb = 0, worst = 0;
    for (std::size_t i = 0; i < 128; ++i) {
      dot += static_cast<double>(mine[i]) * ref[k][i];
      na += static_cast<double>(mine[i]) * mine[i];
      nb += static_cast<double>(ref[k][i]) * ref[k][i];
      worst = std::max(worst, static_cast<double>(std::abs(mine[i] - ref[k][i])));
    }
    const double cosine = dot / std::sqrt(na * nb);
    std::printf("input %zu: cosine %.7f, largest difference %.2e, norm %.4f (reference %.4f)\n", k, cosine, worst,
                std::sqrt(na), std::sqrt(nb));
    EXPECT_GE(cosine, 0.9999) << "input " << k;
    EXPECT_LE(worst, 1e-3) << "input " << k;
  }
  // Different people must be far apart (a net that ignored its input would
  // pass the comparison above; descriptors' norms are 1.3-1.5).
  double d = 0;
  for (std::size_t i = 0; i < 128; ++i) d += std::pow(ref[0][i] - ref[2][i], 2);
  EXPECT_GT(std::sqrt(d), 0.4);
}

TEST(ResnetExtractor, RefusesMissingOrDamagedModelFiles) {
  const fs::path model = package_dir() / "model";
  if (!fs::exists(model / pp::ResnetExtractor::kWeights)) {
    if (std::getenv("CI")) FAIL() << model << " missing in CI: run scripts/install-deps.sh";
    GTEST_SKIP() << model << " absent: run scripts/install-deps.sh";
  }
  const fs::path dir = fs::temp_directory_path() / ("hestia-resnet-bad-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto message = [&] {
    try {
      pp::ResnetExtractor ex(dir);
    } catch (const pp::PeopleError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message().find("does not exist; run scripts/install-deps.sh"), std::string::npos) << message();
  fs::copy_file(model / pp::ResnetExtractor::kManifest, dir / pp::ResnetExtractor::kManifest);
  {
    std::ifstream in(model / pp::ResnetExtractor::kWeights, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    bytes.resize(bytes.size() - 100);
    std::ofstream(dir / pp::ResnetExtractor::kWeights, std::ios::binary) << bytes;
  }
  EXPECT_NE(message().find("truncated or another version"), std::string::npos) << message();
  EXPECT_NE(message().find(pp::ResnetExtractor::kWeights), std::string::npos) << message();
  {
    std::ifstream in(model / pp::ResnetExtractor::kManifest);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto at = text.find("[7, 7, 3, 32]") != std::string::npos ? text.find("[7, 7, 3, 32]") : text.find("[7,7,3,32]");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, text[at + 2] == ' ' ? 13 : 10, "[5, 5, 3, 32]");
    std::ofstream(dir / pp::ResnetExtractor::kManifest) << text;
  }
  EXPECT_NE(message().find("the shape [5, 5, 3, 32], expected [7, 7, 3, 32]"), std::string::npos) << message();
  fs::remove_all(dir);
}
