// Unit tests of the display width the CLI's tables pad by
// (controller/app/shared/text_width.hpp).
#include "text_width.hpp"

#include <gtest/gtest.h>

#include <string>

namespace hestia::controller {
namespace {

TEST(DisplayWidth, CountsWhatATerminalShows) {
  EXPECT_EQ(display_width(""), 0u);
  EXPECT_EQ(display_width("kitchen"), 7u);
  EXPECT_EQ(display_width("salón"), 5u);                // precomposed ó: 2 bytes, 1 column
  EXPECT_EQ(display_width("salo\xCC\x81n"), 5u);        // o + U+0301 combining acute: 0 for the mark
  EXPECT_EQ(display_width("José Núñez"), 10u);
  EXPECT_EQ(display_width("\xE5\x8E\xA8\xE6\x88\xBF"), 4u);  // 厨房: East Asian wide, 2 each
  EXPECT_EQ(display_width("\xEF\xBC\xA1"), 2u);          // U+FF21 fullwidth A
  EXPECT_EQ(display_width("a\xE2\x80\x8B" "b"), 2u);     // U+200B zero width space
  EXPECT_EQ(display_width("\xF0\x9F\x98\x80"), 2u);      // U+1F600 emoji
}

TEST(DisplayWidth, InvalidBytesCountOneEachAndControlsNone) {
  EXPECT_EQ(display_width("a\xFF" "b"), 3u);      // not UTF-8
  EXPECT_EQ(display_width("\xC3"), 1u);           // a sequence cut short
  EXPECT_EQ(display_width("\xC0\xAF"), 2u);       // an overlong '/': two bad bytes
  EXPECT_EQ(display_width("\xED\xA0\x80"), 3u);   // a UTF-16 surrogate
  EXPECT_EQ(display_width("a\tb\x07"), 2u);
}

TEST(DisplayWidth, PadsByColumnsNeverCuts) {
  EXPECT_EQ(pad("salón", 8), "salón   ");
  EXPECT_EQ(pad("kitchen", 8), "kitchen ");
  EXPECT_EQ(pad("interior_corridor", 4), "interior_corridor");
  EXPECT_EQ(pad_left("baño", 6), "  baño");
  EXPECT_EQ(pad_left("12", 1), "12");
}

}  // namespace
}  // namespace hestia::controller
