// The LBM snapshot as a reader sees it: a grain under water drawn as a
// sand-coloured disc of the grain's own radius in water (no texture of grain
// cells), inside a frame with the time above the picture.
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "fluid_model.h"
#include "io/png_axes.h"
#include "io/png_image.h"
#include "test_lbm_support.h"

namespace cosim::fluid {
namespace {

struct Decoded {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;
  io::Rgb at(int x, int y) const {
    const size_t i =
        3 * (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x));
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

Decoded read_png(const std::string& path) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  Decoded out;
  if (!png_image_begin_read_from_file(&image, path.c_str())) return out;
  image.format = PNG_FORMAT_RGB;
  out.rgb.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, out.rgb.data(), 0, nullptr)) return {};
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  return out;
}

TEST(LbmSnapshotPng, AGrainUnderWaterIsADiscInWaterWithTheTimeAbove) {
  const scene::Scene scene = lbm_test::parse_scene(R"(
name: "held_grain"
domain { length: 0.02 height: 0.025 left { kind: FREE_SLIP } right { kind: FREE_SLIP }
         bottom { kind: FREE_SLIP } top { kind: FREE_SLIP } }
fluid { model: LBM density: 1000 kinematic_viscosity: 1e-5 h0: 0.02
        water { x0: 0 x1: 0.02 y0: 0 y1: 0.02 }
        resolution { cells_per_reference: 5 reference_length: 0.001 mach: 0.1
                     peak_velocity: 0.5 }
        collision { op: TRT } }
)");
  const LatticeUnits units = derive_lattice_units(scene);
  auto model = make_fluid_model(scene, units);
  GrainCoupling coupling;
  coupling.hydraulic_radius_factor = 0.7;
  model->set_grain_coupling(coupling);
  const double r = 0.002, gx = 0.01, gy = 0.008;
  model->set_bodies({SolidBody{gx, gy, 0, 0, 0, r}});
  model->step();

  const auto dir = std::filesystem::temp_directory_path() / "cosim_test_lbm_snapshot_png";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "snapshot.png").string();
  ASSERT_TRUE(model->write_snapshot_png(path));
  const Decoded png = read_png(path);
  ASSERT_GT(png.width, units.nx);

  // Where the picture sits: the frame depends only on its size and axes.
  const int scale = std::clamp(1600 / units.nx, 1, 8);
  const io::RgbImage picture(units.nx * scale, units.ny * scale);
  const io::PictureAxes axes{units.metres(units.nx), units.metres(units.ny), "", {}};
  const io::PictureOrigin at = io::framed_picture_origin(picture, axes);
  const double px_per_m = scale / units.dx;
  auto pixel_at = [&](double x_m, double y_m) {
    return png.at(at.x + static_cast<int>(x_m * px_per_m),
                  at.y + picture.height() - 1 - static_cast<int>(y_m * px_per_m));
  };
  const io::Rgb sand{214, 166, 92}, water{38, 104, 178};
  EXPECT_EQ(pixel_at(gx, gy), sand);
  // Inside the grain's own radius but outside the hydraulic one (0.7 r),
  // where the lattice has water: still the disc.
  EXPECT_EQ(pixel_at(gx + 0.85 * r, gy), sand);
  EXPECT_EQ(pixel_at(gx + 1.3 * r, gy), water);
  // No pixel in the colour grain cells used to be painted with.
  const io::Rgb old_grain_texture{150, 105, 60};
  int textured = 0;
  for (int y = 0; y < png.height; ++y)
    for (int x = 0; x < png.width; ++x) textured += png.at(x, y) == old_grain_texture;
  EXPECT_EQ(textured, 0);
  // Text above the picture (the time stamp).
  int ink = 0;
  for (int y = 0; y < at.y - 2; ++y)
    for (int x = 0; x < png.width; ++x) ink += png.at(x, y).r < 100;
  EXPECT_GT(ink, 50);
}

}  // namespace
}  // namespace cosim::fluid
