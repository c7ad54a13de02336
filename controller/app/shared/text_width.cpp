// Display width of UTF-8 text: see text_width.hpp.
//
// Why the C library's wcwidth(): glibc (>= 2.35, Debian 12 has 2.36) has a
// built-in C.UTF-8 locale, present on every system without any locale
// package, whose width table follows Unicode's East Asian Width and
// general categories (measured: U+0301 0, U+4E2D 2, U+FF21 2, U+1F600 2,
// U+200B 0, U+00F3 1). So no table of our own has to be kept up to date.
// The locale object is used only on the calling thread (uselocale), never
// set process-wide: the knowledge base and CLI11 keep the "C" locale.
// Should newlocale() fail anyway (a C library without C.UTF-8), each code
// point counts 1: right for every Latin, Greek and Cyrillic name without
// combining marks, which is what house facts hold.
#include "text_width.hpp"

#include <locale.h>
#include <wchar.h>

#include <cstdint>

namespace hestia::controller {

namespace {

locale_t utf8_locale() {
  static const locale_t loc = newlocale(LC_CTYPE_MASK, "C.UTF-8", static_cast<locale_t>(nullptr));
  return loc;
}

// The next code point of `s` from `i` (advanced past it); -1 for a byte
// that does not start a valid, shortest-form UTF-8 sequence (i advanced by 1).
long next_code_point(std::string_view s, std::size_t& i) {
  const auto byte = [&](std::size_t k) { return static_cast<std::uint8_t>(s[k]); };
  const std::uint8_t b = byte(i);
  std::size_t len = 0;
  long cp = 0, min = 0;
  if (b < 0x80) {
    ++i;
    return b;
  } else if ((b & 0xE0) == 0xC0) {
    len = 2, cp = b & 0x1F, min = 0x80;
  } else if ((b & 0xF0) == 0xE0) {
    len = 3, cp = b & 0x0F, min = 0x800;
  } else if ((b & 0xF8) == 0xF0) {
    len = 4, cp = b & 0x07, min = 0x10000;
  } else {
    ++i;
    return -1;
  }
  if (i + len > s.size()) {
    ++i;
    return -1;
  }
  for (std::size_t k = 1; k < len; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) {
      ++i;
      return -1;
    }
    cp = (cp << 6) | (byte(i + k) & 0x3F);
  }
  if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) {
    ++i;
    return -1;
  }
  i += len;
  return cp;
}

}  // namespace

std::size_t display_width(std::string_view text) {
  const locale_t loc = utf8_locale();
  const locale_t before = loc ? uselocale(loc) : static_cast<locale_t>(nullptr);
  std::size_t width = 0;
  for (std::size_t i = 0; i < text.size();) {
    const long cp = next_code_point(text, i);
    if (cp < 0) {
      ++width;
    } else if (loc) {
      const int w = wcwidth(static_cast<wchar_t>(cp));
      width += w < 0 ? 0 : static_cast<std::size_t>(w);
    } else {
      width += cp < 0x20 || cp == 0x7F ? 0 : 1;
    }
  }
  if (loc) uselocale(before);
  return width;
}

std::string pad(std::string_view text, std::size_t width) {
  std::string s(text);
  const std::size_t w = display_width(text);
  if (w < width) s.append(width - w, ' ');
  return s;
}

std::string pad_left(std::string_view text, std::size_t width) {
  const std::size_t w = display_width(text);
  std::string s(w < width ? width - w : 0, ' ');
  s += text;
  return s;
}

}  // namespace hestia::controller
