// The dimensions an image file declares, read from its header without
// decoding it (read_image bounds them before cv::imdecode: a small PNG can
// declare 30 000 x 30 000 pixels, 2.7 GB once decoded in colour).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace hestia::perception::people::detail {

struct DeclaredSize {
  std::string format;  // "PNG", "JPEG", "PNM", "BMP"
  std::uint64_t width = 0, height = 0;
};

// The format and declared size of the image in `bytes`, or nullopt when
// the bytes are none of PNG, JPEG, PNM (P1-P6) and BMP, or their header is
// cut short or damaged (no size can be read). Reentrant.
std::optional<DeclaredSize> declared_size(const unsigned char* bytes, std::size_t size);

}  // namespace hestia::perception::people::detail
