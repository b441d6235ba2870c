#include "lbm_fields_vtk.h"

#include <cstdint>
#include <vector>

namespace cosim::fluid {

std::vector<float> corner_fill_fraction(const std::vector<double>& fill,
                                        const std::vector<CellType>& types, int nx, int ny) {
  std::vector<float> out(static_cast<size_t>(nx + 1) * static_cast<size_t>(ny + 1));
  for (int py = 0; py <= ny; ++py) {
    for (int px = 0; px <= nx; ++px) {
      double sum = 0;
      int count = 0;
      for (int y = py - 1; y <= py; ++y) {
        for (int x = px - 1; x <= px; ++x) {
          if (x < 0 || y < 0 || x >= nx || y >= ny) continue;
          const size_t k =
              static_cast<size_t>(y) * static_cast<size_t>(nx) + static_cast<size_t>(x);
          if (types[k] == CellType::kObstacle || types[k] == CellType::kGrain) continue;
          sum += fill[k];
          ++count;
        }
      }
      out[static_cast<size_t>(py) * static_cast<size_t>(nx + 1) + static_cast<size_t>(px)] =
          count ? static_cast<float>(sum / count) : 1.0f;
    }
  }
  return out;
}

bool write_lbm_fields_vtk(const LbmEngine& engine, const LatticeUnits& units,
                          const io::VtkFrameStamp& stamp, const std::string& path) {
  const int nx = units.nx, ny = units.ny;
  const size_t n = static_cast<size_t>(nx) * ny;
  std::vector<double> density, ux, uy;
  engine.macroscopic_fields(density, ux, uy);
  const std::vector<double> fill = engine.fill_field();
  const std::vector<CellType> types = engine.type_field();
  std::vector<uint8_t> type_codes(n);
  std::vector<double> pressure(n, 0.0);
  const double velocity_scale = units.dx / units.dt;
  // p = c_s^2 (rho - rho_A) in lattice units, times rho_ref (dx/dt)^2.
  const double pressure_scale = units.rho_reference * velocity_scale * velocity_scale / 3.0;
  const double rho_a = engine.config().atmospheric_density;
  for (size_t k = 0; k < n; ++k) {
    type_codes[k] = static_cast<uint8_t>(types[k]);
    ux[k] *= velocity_scale;
    uy[k] *= velocity_scale;
    if (density[k] > 0) pressure[k] = (density[k] - rho_a) * pressure_scale;
  }
  io::VtkImageData image({nx, ny, 1}, {0.0, 0.0, 0.0}, {units.dx, units.dx, units.dx});
  image.cell_data().add_scalars("fill_fraction", fill);
  image.cell_data().add_scalars("cell_type", type_codes);
  image.cell_data().add_vectors("velocity", ux, uy);
  image.cell_data().add_scalars("pressure", pressure);
  image.point_data().add_scalars("fill_fraction", corner_fill_fraction(fill, types, nx, ny));
  io::add_frame_stamp(
      image.field_data(), stamp,
      {"fill_fraction=1", "cell_type=code: 0 gas, 1 interface, 2 fluid, 3 obstacle, 4 grain",
       "velocity=m/s", "pressure=Pa (gauge, weakly compressible: acoustic noise)"});
  return image.write(path);
}

}  // namespace cosim::fluid
