// The LBM's fields in SI units as ParaView ImageData (.vti).
#pragma once

#include <string>

#include "free_surface_lbm.h"
#include "io/vtk.h"
#include "units.h"

namespace cosim::fluid {

// Cell data: fill_fraction, cell_type, velocity (m/s) and pressure (Pa, gauge:
// c_s^2 (rho - rho_A) scaled). Point data: fill_fraction at the cell corners,
// so that a contour at 0.5 is the free surface. FieldData: the frame stamp and
// the units. False on I/O error.
bool write_lbm_fields_vtk(const LbmEngine& engine, const LatticeUnits& units,
                          const io::VtkFrameStamp& stamp, const std::string& path);

// The fill fraction at the (nx + 1)(ny + 1) cell corners, x fastest: the mean
// over the corner's cells that are not solid (obstacle or grain), so that a
// grain under water does not punch a hole in the surface contour; a corner
// with only solid cells around it reads 1.
std::vector<float> corner_fill_fraction(const std::vector<double>& fill,
                                        const std::vector<CellType>& types, int nx, int ny);

}  // namespace cosim::fluid
