// The LBM's fields in SI units as ParaView ImageData (.vti).
#pragma once

#include <string>

#include "free_surface_lbm.h"
#include "units.h"

namespace cosim::fluid {

// fill_fraction, cell_type, velocity (m/s) and pressure (Pa, c_s^2 (rho -
// rho_A) scaled) per cell. False on I/O error.
bool write_lbm_fields_vtk(const LbmEngine& engine, const LatticeUnits& units,
                          const std::string& path);

}  // namespace cosim::fluid
