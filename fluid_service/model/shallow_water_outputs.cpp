#include "shallow_water_outputs.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "io/png_axes.h"
#include "io/png_image.h"
#include "io/vtk.h"

namespace cosim::fluid {

bool write_shallow_water_fields_vtk(const ShallowWater1D& solver, const io::VtkFrameStamp& stamp,
                                    const std::string& path) {
  const double dx = solver.dx();
  io::VtkImageData image({solver.cells(), 1, 1}, {0.0, 0.0, 0.0}, {dx, dx, dx});
  const std::vector<double> u = solver.velocity();
  const std::vector<double> zero(u.size(), 0.0);
  image.cell_data().add_scalars("depth", solver.depth());
  image.cell_data().add_scalars("discharge", solver.discharge());
  image.cell_data().add_vectors("velocity", u, zero);
  io::add_frame_stamp(image.field_data(), stamp, {"depth=m", "discharge=m^2/s", "velocity=m/s"});
  return image.write(path);
}

bool write_shallow_water_snapshot_png(const ShallowWater1D& solver, double h0, double domain_height,
                                      double t_seconds, const std::string& path) {
  const int n = solver.cells();
  const int width = std::clamp(n, 400, 1600);
  const double max_depth = *std::max_element(solver.depth().begin(), solver.depth().end());
  const double top = std::max({domain_height, 1.2 * h0, 1.05 * max_depth});
  const int height =
      std::clamp(static_cast<int>(std::lround(width * top / solver.length())), 200, 800);
  const double pixels_per_metre = height / top;
  io::RgbImage image(width, height, {245, 245, 245});
  const std::vector<double> u = solver.velocity();
  const double wave_speed = std::sqrt(solver.gravity() * h0);
  for (int px = 0; px < width; ++px) {
    const int cell = std::min(n - 1, static_cast<int>((px + 0.5) * n / width));
    const double h = solver.depth()[cell];
    const int water_top = height - static_cast<int>(std::lround(h * pixels_per_metre));
    image.fill_rect(px, water_top, px + 1, height, io::viridis(std::abs(u[cell]), 0, wave_speed));
  }
  const double ruler = height - h0 * pixels_per_metre;
  image.draw_line(0, ruler, width, ruler, 1.0, {200, 60, 60});
  const double reference_time =
      h0 > 0 && solver.gravity() > 0 ? std::sqrt(h0 / solver.gravity()) : 0.0;
  // The vertical scale differs from the horizontal one, so the frame draws
  // no scale bar: the axes carry the scales.
  io::PictureAxes axes{
      solver.length(), height / pixels_per_metre, io::time_caption(t_seconds, reference_time), {}};
  if (wave_speed > 0) axes.colour_bar = io::ColourBar{"speed (m/s)", 0.0, wave_speed};
  return io::frame_picture(image, axes).write_png(path);
}

}  // namespace cosim::fluid
