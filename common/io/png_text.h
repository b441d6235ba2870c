// A small bitmap font for labels on RgbImage pictures (snapshots): glyphs of
// 5 x 7 pixels with two rows of descenders below the baseline, drawn as
// blocks of scale x scale pixels. Digits, A-Z, a-z, space and . , : ; - + =
// ( ) / % _ < > ' are drawn; other characters are drawn as a hollow box.
#pragma once

#include <string>

#include "io/png_image.h"

namespace cosim::io {

inline constexpr int kGlyphWidth = 5;    // pixels at scale 1
inline constexpr int kGlyphAdvance = 6;  // one column of spacing
inline constexpr int kGlyphCapHeight = 7;
inline constexpr int kGlyphHeight = 9;  // with descenders

// Width in pixels of text at the given scale (no spacing after the last glyph).
int text_width(const std::string& text, int scale);

// Draws text with the top of its capitals at (x, y), left to right.
void draw_text(RgbImage& image, int x, int y, const std::string& text, int scale, Rgb colour);

// Draws text turned a quarter turn counter-clockwise (reading bottom to top),
// the top of its capitals at column x and its first glyph ending at row y.
void draw_text_upwards(RgbImage& image, int x, int y, const std::string& text, int scale,
                       Rgb colour);

}  // namespace cosim::io
