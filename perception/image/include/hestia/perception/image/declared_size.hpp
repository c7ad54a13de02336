// The size an image file declares, read from its header without decoding
// it, and the most pixels the file's bytes can hold. Readers of outside
// images (people's read_image, navigation's load_map_yaml) bound both before
// OpenCV decodes: OpenCV allocates what the header declares (up to 2^30
// pixels), so a PNG of 60 bytes can declare 30 000 x 30 000 pixels, 2.7 GB
// in colour, and a map cut short in a copy would cost as much as a whole
// one.
//
// Plain C++, no OpenCV. Every function is reentrant and throws nothing but
// std::bad_alloc.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

namespace hestia::perception::image {

// A bound that a format does not give: JPEG with arithmetic coding and BMP
// with run-length coding can describe any number of pixels in a few bytes.
inline constexpr std::uint64_t kUnbounded = std::numeric_limits<std::uint64_t>::max();

struct DeclaredSize {
  std::string format;  // "PNG", "JPEG", "PNM", "BMP"
  std::uint64_t width = 0, height = 0;
  // The most pixels a complete file of this format and byte size decodes
  // to, from the format's densest coding (PNG: deflate's 1032:1 of one bit
  // a pixel; Huffman JPEG: one bit per 8 x 8 block; PNM and plain BMP: the
  // samples themselves). A header that declares more describes a file that
  // is cut short or damaged. kUnbounded where no such bound exists.
  std::uint64_t most_pixels = kUnbounded;
  // PNM (P2, P3, P5, P6): the maximum sample value its header gives (white),
  // 0 when none is read; 0 for other formats. OpenCV 4.6 hands 16-bit
  // samples over as stored, not scaled to 65535.
  std::uint64_t maxval = 0;

  // width x height, saturating at kUnbounded.
  std::uint64_t pixels() const {
    if (width != 0 && height > kUnbounded / width) return kUnbounded;
    return width * height;
  }
  // Whether the bytes can hold what the header declares.
  bool holdable() const { return pixels() <= most_pixels; }
};

// The format, declared size and pixel bound of the image in `bytes`, or
// nullopt when the bytes are none of PNG, JPEG, PNM (P1-P6) and BMP, or their
// header is cut short or damaged (no size can be read).
std::optional<DeclaredSize> declared_size(const unsigned char* bytes, std::size_t size);

}  // namespace hestia::perception::image
