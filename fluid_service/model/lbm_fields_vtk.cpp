#include "lbm_fields_vtk.h"

#include <cstdint>
#include <vector>

#include "io/vtk.h"

namespace cosim::fluid {

bool write_lbm_fields_vtk(const LbmEngine& engine, const LatticeUnits& units,
                          const std::string& path) {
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
  return image.write(path);
}

}  // namespace cosim::fluid
