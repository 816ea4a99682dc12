#pragma once
// A tiny 5x7 pixel font for plot labels rasterized without a font library. Digits, capitals
// (lower-case letters are drawn as capitals) and the punctuation numbers and labels need.
#include <cstdint>
#include <string_view>

#include "fathom/image/Image.h"

namespace fathom {

inline constexpr int kGlyphWidth = 5, kGlyphHeight = 7, kGlyphAdvance = 6;

// Rows of the glyph for `character`, top first, bit 4 = leftmost pixel; unknown characters are
// drawn as a hollow box.
const uint8_t* glyphRows(char character);

// Draws `text` with its top-left corner at (x, y), each font pixel `scale` image pixels;
// `vertical` rotates it 90° counter-clockwise (for a y-axis title), reading bottom to top from
// (x, y) as the bottom-left corner. Pixels outside the image are clipped.
void drawText(Image& image, int x, int y, std::string_view text, uint32_t rgba, int scale = 1, bool vertical = false);
int textWidth(std::string_view text, int scale = 1);

}  // namespace fathom
