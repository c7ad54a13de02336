// Reads the width and height from the headers of the formats Hestia reads
// images in (declared_size.hpp), and bounds the pixels the file can hold.
// Only the fields the size and the coding are in are read; the decoder
// checks the rest.
#include "hestia/perception/image/declared_size.hpp"

#include <algorithm>
#include <cctype>

namespace hestia::perception::image {
namespace {

std::uint32_t be32(const unsigned char* p) {
  return std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 | std::uint32_t{p[2]} << 8 | p[3];
}
std::uint32_t be16(const unsigned char* p) { return std::uint32_t{p[0]} << 8 | p[1]; }
std::uint32_t le16(const unsigned char* p) { return std::uint32_t{p[1]} << 8 | p[0]; }
std::uint32_t le32(const unsigned char* p) {
  return std::uint32_t{p[3]} << 24 | std::uint32_t{p[2]} << 16 | std::uint32_t{p[1]} << 8 | p[0];
}

// n x per_byte, saturating.
std::uint64_t times(std::size_t n, std::uint64_t per_byte) {
  return n > kUnbounded / per_byte ? kUnbounded : std::uint64_t{n} * per_byte;
}

// PNG: the signature, then IHDR first, width and height big-endian. The
// image data is deflated rows of at least one bit a pixel, and deflate
// expands at most 1032 times (a 258-byte match in two bits), so a file of n
// bytes holds at most 8 x 1032 x n pixels.
std::optional<DeclaredSize> png(const unsigned char* b, std::size_t n) {
  if (n < 24 || b[12] != 'I' || b[13] != 'H' || b[14] != 'D' || b[15] != 'R') return std::nullopt;
  return DeclaredSize{"PNG", be32(b + 16), be32(b + 20), times(n, 8 * 1032)};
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
      // Huffman coding (SOF0-SOF7) spends at least one bit on each 8 x 8
      // block (its DC code): at most 512 pixels a byte. Arithmetic coding
      // (SOF9 on) has no such floor.
      return DeclaredSize{"JPEG", be16(b + i + 7), be16(b + i + 5), m <= 0xC7 ? times(n, 512) : kUnbounded};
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
  // Width, height and (but in P1 and P4) the maximum sample value.
  const bool has_maxval = b[1] != '1' && b[1] != '4';
  std::uint64_t v[3] = {0, 0, 0};
  for (int k = 0; k < (has_maxval ? 3 : 2); ++k) {
    std::uint64_t& x = v[k];
    for (;;) {
      while (i < n && std::isspace(b[i])) ++i;
      if (i < n && b[i] == '#') {
        while (i < n && b[i] != '\n' && b[i] != '\r') ++i;
        continue;
      }
      break;
    }
    if (i >= n || !std::isdigit(b[i])) {
      if (k == 2) break;  // no maximum: the size is still known
      return std::nullopt;
    }
    int digits = 0;
    for (; i < n && std::isdigit(b[i]); ++i)
      if (++digits <= 12) x = x * 10 + static_cast<std::uint64_t>(b[i] - '0');
    if (digits > 12) x = ~std::uint64_t{0};  // far beyond any limit
    if (i < n) ++i;                           // the byte that ended the number
  }
  // Samples are stored as they are: a bit (P4), a byte (P5) or three (P6)
  // a pixel; as text, a digit a pixel (P1, whose digits need no spaces
  // between them), or a digit and a separator a sample (P2, and three
  // samples a pixel in P3).
  const char kind = static_cast<char>(b[1]);
  const std::uint64_t most = kind == '4'   ? times(n, 8)
                             : kind == '6' ? n / 3
                             : kind == '2' ? (std::uint64_t{n} + 1) / 2
                             : kind == '3' ? (std::uint64_t{n} + 1) / 6
                                           : n;
  return DeclaredSize{"PNM", v[0], v[1], most, v[2]};
}

// BMP: the info header after the 14-byte file header; width and height
// are 16-bit in the old core header (size 12), 32-bit signed otherwise
// (a negative height is a top-down image). Uncompressed rows (the core
// header; compression 0, 3 or 6) hold the pixel's bits as they are (1 to
// 32 a pixel); run-length, JPEG or PNG compression has no such floor.
std::optional<DeclaredSize> bmp(const unsigned char* b, std::size_t n) {
  if (n < 26) return std::nullopt;
  const auto stored = [n](std::uint32_t bits) {
    return bits >= 1 && bits <= 32 ? times(n, 8) / bits : times(n, 8);
  };
  const std::uint32_t header = le32(b + 14);
  if (header == 12) return DeclaredSize{"BMP", le16(b + 18), le16(b + 20), stored(le16(b + 24))};
  if (header < 40) return std::nullopt;
  const auto magnitude = [](std::uint32_t bits) {
    const std::int64_t x = static_cast<std::int32_t>(bits);
    return static_cast<std::uint64_t>(x < 0 ? -x : x);
  };
  std::uint64_t most = kUnbounded;
  if (n >= 34) {
    const std::uint32_t compression = le32(b + 30);
    if (compression == 0 || compression == 3 || compression == 6) most = stored(le16(b + 28));
  }
  return DeclaredSize{"BMP", magnitude(le32(b + 18)), magnitude(le32(b + 22)), most};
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

}  // namespace hestia::perception::image
