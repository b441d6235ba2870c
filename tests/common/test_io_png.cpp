// PNG raster: files read back through libpng with the PNG signature
// (ISO/IEC 15948 section 5.2), the right size and the exact pixels; filled
// shapes cover the area geometry says; the colour map hits its anchors.
#include <png.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/png_image.h"

namespace fs = std::filesystem;
using cosim::io::Rgb;
using cosim::io::RgbImage;
using cosim::io::viridis;

namespace {

fs::path fresh_folder(const std::string& name) {
  const fs::path folder =
      fs::temp_directory_path() / ("cosim_io_png_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

size_t count(const RgbImage& image, Rgb colour) {
  size_t n = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) n += image.pixel(x, y) == colour;
  return n;
}

double luminance(Rgb c) {
  return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
}

}  // namespace

TEST(PngImage, WritesAFileLibpngReadsBackExactly) {
  RgbImage image(37, 21, {10, 20, 30});
  image.fill_rect(2, 3, 12, 9, {255, 0, 0});
  image.fill_circle(25.0, 10.0, 6.0, {0, 255, 0});
  image.draw_line(0, 20, 36, 0, 2.0, {0, 0, 255});
  image.set_pixel(36, 20, {1, 2, 3});

  const fs::path folder = fresh_folder("write");
  const fs::path path = folder / "snapshot.png";
  std::string error;
  ASSERT_TRUE(image.write_png(path.string(), &error)) << error;
  size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(folder)) ++files;
  EXPECT_EQ(files, 1u);

  unsigned char signature[8];
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(signature), 8);
  const unsigned char expected[8] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  EXPECT_EQ(std::memcmp(signature, expected, 8), 0);

  png_image read{};
  read.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_file(&read, path.c_str())) << read.message;
  EXPECT_EQ(read.width, 37u);
  EXPECT_EQ(read.height, 21u);
  read.format = PNG_FORMAT_RGB;
  std::vector<unsigned char> pixels(PNG_IMAGE_SIZE(read));
  ASSERT_TRUE(png_image_finish_read(&read, nullptr, pixels.data(), 0, nullptr)) << read.message;
  EXPECT_EQ(pixels, image.data());
  fs::remove_all(folder);
}

TEST(PngImage, FilledShapesCoverTheirArea) {
  RgbImage image(200, 200, {0, 0, 0});
  const Rgb white{255, 255, 255};
  image.fill_circle(100.3, 99.7, 40.0, white);
  // Pixel-centre sampling of a disc: the count matches pi r^2 to within the
  // perimeter's share, well under 1% at r = 40 (Gauss circle problem).
  const double disc = std::numbers::pi * 40.0 * 40.0;
  EXPECT_NEAR(static_cast<double>(count(image, white)), disc, 0.01 * disc);

  image.fill({0, 0, 0});
  image.fill_rect(150, 20, 10, 5, white);  // corners in any order
  EXPECT_EQ(count(image, white), 140u * 15u);
  image.fill_rect(-50, -50, 10, 10, {1, 1, 1});  // clipped at the edges
  EXPECT_EQ(count(image, {1, 1, 1}), 100u);

  image.fill({0, 0, 0});
  // A horizontal capsule of width 6 and length 100: 6*100 + pi*3^2 pixels.
  image.draw_line(50, 100, 150, 100, 6.0, white);
  const double capsule = 6.0 * 100.0 + std::numbers::pi * 9.0;
  EXPECT_NEAR(static_cast<double>(count(image, white)), capsule, 0.05 * capsule);
  EXPECT_EQ(image.pixel(100, 100), white);
  EXPECT_EQ(image.pixel(100, 95), (Rgb{0, 0, 0}));
}

TEST(PngImage, OutOfRangeAndBadSizes) {
  RgbImage image(4, 4);
  image.set_pixel(-1, 0, {1, 1, 1});
  image.set_pixel(4, 4, {1, 1, 1});
  EXPECT_EQ(count(image, {255, 255, 255}), 16u);
  EXPECT_THROW(image.pixel(4, 0), std::out_of_range);
  EXPECT_THROW(RgbImage(0, 5), std::invalid_argument);
  std::string error;
  EXPECT_FALSE(image.write_png("/nonexistent_folder_for_test/x.png", &error));
  EXPECT_FALSE(error.empty());
}

TEST(Viridis, HitsPublishedEndpointsAndBrightensMonotonically) {
  // matplotlib viridis: #440154 at 0, #21918c at 0.5, #fde725 at 1.
  EXPECT_EQ(viridis(0.0), (Rgb{0x44, 0x01, 0x54}));
  EXPECT_EQ(viridis(0.5), (Rgb{0x21, 0x91, 0x8c}));
  EXPECT_EQ(viridis(1.0), (Rgb{0xfd, 0xe7, 0x25}));
  EXPECT_EQ(viridis(-3.0), viridis(0.0));
  EXPECT_EQ(viridis(7.0), viridis(1.0));
  EXPECT_EQ(viridis(std::nan("")), viridis(0.0));
  EXPECT_EQ(viridis(5.0, 0.0, 10.0), viridis(0.5));
  double previous = -1;
  for (int k = 0; k <= 100; ++k) {
    const double l = luminance(viridis(k / 100.0));
    EXPECT_GT(l, previous) << k;
    previous = l;
  }
}
