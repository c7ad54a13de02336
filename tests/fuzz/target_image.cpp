// Fuzz target: an image given to `people enroll` or `identify`: read, face
// detection, the aligned crop and its LBP features. OpenCV's decoders are
// not instrumented: the target checks that Hestia's reading stops what would
// crash them or exhaust memory.
#include "fuzz_support.hpp"

#include "hestia/perception/people/detect.hpp"
#include "hestia/perception/people/features.hpp"

int hestia_fuzz_one(const std::uint8_t* data, std::size_t size) {
  namespace pp = hestia::perception::people;
  static const hestia::fuzz::ScratchFile file("face.img");
  static const pp::FaceDetector faces;
  static const pp::LbpExtractor lbp;
  file.write(data, size);
  try {
    const cv::Mat image = pp::read_image(file.path());
    for (const pp::Box& b : faces.detect(image)) (void)lbp.extract(pp::align_crop(image, b, pp::Target::Face));
    (void)lbp.extract(pp::aligned_crop(image, pp::Target::Face));
  } catch (const pp::PeopleError&) {
  }
  return 0;
}
