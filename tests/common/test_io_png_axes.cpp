// Labels on snapshots: the bitmap font's sizes and glyphs, and the axes
// frame around a picture (picture copied unchanged, ticks and numbers below
// and left of it, the caption above, a scale bar only at equal scales).
#include <gtest/gtest.h>

#include "io/png_axes.h"
#include "io/png_image.h"
#include "io/png_text.h"

namespace cosim::io {
namespace {

constexpr Rgb kWhite{255, 255, 255};

size_t ink_in(const RgbImage& image, int x0, int y0, int x1, int y1) {
  size_t n = 0;
  for (int y = std::max(0, y0); y < std::min(image.height(), y1); ++y)
    for (int x = std::max(0, x0); x < std::min(image.width(), x1); ++x)
      n += image.pixel(x, y) != kWhite;
  return n;
}

TEST(PngText, WidthsAndGlyphs) {
  EXPECT_EQ(text_width("", 2), 0);
  EXPECT_EQ(text_width("1", 1), kGlyphWidth);
  EXPECT_EQ(text_width("12", 2), 2 * (kGlyphAdvance + kGlyphWidth));
  RgbImage eight(20, 20, kWhite), zero(20, 20, kWhite), g(20, 20, kWhite);
  draw_text(eight, 2, 2, "8", 1, {0, 0, 0});
  draw_text(zero, 2, 2, "0", 1, {0, 0, 0});
  draw_text(g, 2, 2, "g", 1, {0, 0, 0});
  EXPECT_GT(ink_in(eight, 0, 0, 20, 20), 10u);
  EXPECT_NE(eight.data(), zero.data());
  // Inside the glyph's cell, and only there.
  EXPECT_EQ(ink_in(eight, 2, 2, 2 + kGlyphWidth, 2 + kGlyphCapHeight), ink_in(eight, 0, 0, 20, 20));
  // A descender goes below the baseline.
  EXPECT_GT(ink_in(g, 2, 2 + kGlyphCapHeight, 2 + kGlyphWidth, 2 + kGlyphHeight), 0u);
  // Scale 2 paints four times the pixels; upwards paints as many.
  RgbImage big(40, 40, kWhite), up(40, 40, kWhite);
  draw_text(big, 2, 2, "8", 2, {0, 0, 0});
  draw_text_upwards(up, 2, 30, "8", 2, {0, 0, 0});
  EXPECT_EQ(ink_in(big, 0, 0, 40, 40), 4 * ink_in(eight, 0, 0, 20, 20));
  EXPECT_EQ(ink_in(up, 0, 0, 40, 40), ink_in(big, 0, 0, 40, 40));
}

TEST(PngAxes, FramesThePictureUnchangedWithTicksCaptionAndScaleBar) {
  RgbImage picture(400, 100, {40, 100, 180});
  picture.fill_rect(0, 50, 400, 100, {200, 150, 90});
  const PictureAxes axes{0.4, 0.1, "t = 0.1000 s", {}};
  const RgbImage framed = frame_picture(picture, axes);
  const PictureOrigin at = framed_picture_origin(picture, axes);
  ASSERT_GT(at.x, 0);
  ASSERT_GT(at.y, 0);
  ASSERT_GE(framed.width(), at.x + picture.width());
  ASSERT_GE(framed.height(), at.y + picture.height());
  for (int y = 0; y < picture.height(); ++y)
    for (int x = 0; x < picture.width(); ++x)
      ASSERT_EQ(framed.pixel(at.x + x, at.y + y), picture.pixel(x, y)) << x << "," << y;
  const int bottom = at.y + picture.height();
  // Tick numbers below the picture and left of it, the caption above.
  EXPECT_GT(ink_in(framed, at.x, bottom + 2, at.x + picture.width(), framed.height()), 50u);
  EXPECT_GT(ink_in(framed, 0, at.y, at.x - 2, bottom), 50u);
  const size_t above = ink_in(framed, 0, 0, framed.width(), at.y - 2);
  EXPECT_GT(above, 50u);
  // The same picture stretched to twice the height in metres: no scale bar,
  // so less ink above it.
  const RgbImage stretched = frame_picture(picture, {0.4, 0.2, "t = 0.1000 s", {}});
  const PictureOrigin at2 = framed_picture_origin(picture, {0.4, 0.2, "t = 0.1000 s", {}});
  EXPECT_LT(ink_in(stretched, 0, 0, stretched.width(), at2.y - 2), above);
  EXPECT_THROW(frame_picture(picture, {0.0, 0.1, "", {}}), std::invalid_argument);
}

size_t pixels_of(const RgbImage& image, Rgb colour, int y1) {
  size_t n = 0;
  for (int y = 0; y < std::min(image.height(), y1); ++y)
    for (int x = 0; x < image.width(); ++x) n += image.pixel(x, y) == colour;
  return n;
}

TEST(PngAxes, AColourBarShowsTheRampAboveThePictureWithItsRange) {
  const RgbImage picture(400, 100, kWhite);
  PictureAxes axes{0.4, 0.2, "t = 0.1000 s", {}};
  const PictureOrigin at = framed_picture_origin(picture, axes);
  const RgbImage plain = frame_picture(picture, axes);
  axes.colour_bar = ColourBar{"speed (m/s)", 0.0, 0.64};
  const RgbImage with_bar = frame_picture(picture, axes);
  // Both ends of the ramp appear above the picture, and only with the bar.
  for (const Rgb end : {viridis(0.5 / 90), viridis(1 - 0.5 / 90)}) {
    EXPECT_EQ(pixels_of(plain, end, at.y - 2), 0u);
    EXPECT_GE(pixels_of(with_bar, end, at.y - 2), static_cast<size_t>(kGlyphCapHeight));
  }
  // The label and the range's numbers add ink beyond the ramp itself.
  EXPECT_GT(ink_in(with_bar, 0, 0, with_bar.width(), at.y - 2),
            ink_in(plain, 0, 0, plain.width(), at.y - 2) + 90 * kGlyphCapHeight);
  axes.colour_bar = ColourBar{"speed (m/s)", 1.0, 1.0};
  EXPECT_THROW(frame_picture(picture, axes), std::invalid_argument);
}

TEST(PngAxes, TimeCaption) {
  EXPECT_EQ(time_caption(0.25, 0.5), "t = 0.2500 s   T = 0.500");
  EXPECT_EQ(time_caption(12.5, 0), "t = 12.500 s");
}

}  // namespace
}  // namespace cosim::io
