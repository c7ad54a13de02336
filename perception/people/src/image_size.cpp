// Reads the width and height from the headers of the formats people images
// come in (image_size.hpp). Only the fields the size is in are read; the
// decoder checks the rest.
#include "image_size.hpp"

#include <algorithm>
#include <cctype>

namespace hestia::perception::people::detail {
namespace {

std::uint32_t be32(const unsigned char* p) {
  return std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 | std::uint32_t{p[2]} << 8 | p[3];
}
std::uint32_t be16(const unsigned char* p) { return std::uint32_t{p[0]} << 8 | p[1]; }
std::uint32_t le16(const unsigned char* p) { return std::uint32_t{p[1]} << 8 | p[0]; }
std::uint32_t le32(const unsigned char* p) {
  return std::uint32_t{p[3]} << 24 | std::uint32_t{p[2]} << 16 | std::uint32_t{p[1]} << 8 | p[0];
}

// PNG: the signature, then IHDR first, width and height big-endian.
std::optional<DeclaredSize> png(const unsigned char* b, std::size_t n) {
  if (n < 24 || b[12] != 'I' || b[13] != 'H' || b[14] != 'D' || b[15] != 'R') return std::nullopt;
  return DeclaredSize{"PNG", be32(b + 16), be32(b + 20)};
}

// JPEG: markers from SOI up to the first start of frame (SOF0-SOF15 but
// DHT C4, JPG C8 and DAC CC), which holds height and width.
std::optional<DeclaredSize> jpeg(const unsigned char* b, std::size_t n) {
  std::size_t i = 2;
  while (i + 4 <= n) {
    if (b[i] != 0xFF) return std::nullopt;
    const unsigned char m = b[i + 1];
    if (m == 0xFF) {  // fill byte
      ++i;
      continue;
    }
    if (m == 0xD8 || m == 0x01 || (m >= 0xD0 && m <= 0xD7)) {  // no length
      i += 2;
      continue;
    }
    const std::size_t len = be16(b + i + 2);
    if (len < 2) return std::nullopt;
    if (m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC) {
      if (i + 9 > n) return std::nullopt;
      return DeclaredSize{"JPEG", be16(b + i + 7), be16(b + i + 5)};
    }
    if (m == 0xD9 || m == 0xDA) return std::nullopt;  // end of image or scan before a frame
    i += 2 + len;
  }
  return std::nullopt;
}

// PNM (P1-P6): the magic, then width and height as decimal numbers,
// separated by white space and '#' comments that run to the end of a line.
// Read as OpenCV 4.6's PxM decoder reads it, which is what allocates: a
// number ends at the first byte that is not a digit and that byte is
// consumed, so in `1255#539111\n5` the '#' starts no comment and the height
// is 539111 (netpbm's reading, 1255 x 5, let a 676-megapixel image past this
// bound: fuzz finding 23).
std::optional<DeclaredSize> pnm(const unsigned char* b, std::size_t n) {
  std::size_t i = 2;
  std::uint64_t v[2] = {0, 0};
  for (std::uint64_t& x : v) {
    for (;;) {
      while (i < n && std::isspace(b[i])) ++i;
      if (i < n && b[i] == '#') {
        while (i < n && b[i] != '\n' && b[i] != '\r') ++i;
        continue;
      }
      break;
    }
    if (i >= n || !std::isdigit(b[i])) return std::nullopt;
    int digits = 0;
    for (; i < n && std::isdigit(b[i]); ++i)
      if (++digits <= 12) x = x * 10 + static_cast<std::uint64_t>(b[i] - '0');
    if (digits > 12) x = ~std::uint64_t{0};  // far beyond any limit
    if (i < n) ++i;                           // the byte that ended the number
  }
  return DeclaredSize{"PNM", v[0], v[1]};
}

// BMP: the info header after the 14-byte file header; width and height
// are 16-bit in the old core header (size 12), 32-bit signed otherwise
// (a negative height is a top-down image).
std::optional<DeclaredSize> bmp(const unsigned char* b, std::size_t n) {
  if (n < 26) return std::nullopt;
  const std::uint32_t header = le32(b + 14);
  if (header == 12) return DeclaredSize{"BMP", le16(b + 18), le16(b + 20)};
  if (header < 40) return std::nullopt;
  const auto magnitude = [](std::uint32_t bits) {
    const std::int64_t x = static_cast<std::int32_t>(bits);
    return static_cast<std::uint64_t>(x < 0 ? -x : x);
  };
  return DeclaredSize{"BMP", magnitude(le32(b + 18)), magnitude(le32(b + 22))};
}

}  // namespace

std::optional<DeclaredSize> declared_size(const unsigned char* b, std::size_t n) {
  static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (n >= 8 && std::equal(kPng, kPng + 8, b)) return png(b, n);
  if (n >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) return jpeg(b, n);
  if (n >= 3 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6' && std::isspace(b[2])) return pnm(b, n);
  if (n >= 2 && b[0] == 'B' && b[1] == 'M') return bmp(b, n);
  return std::nullopt;
}

}  // namespace hestia::perception::people::detail
