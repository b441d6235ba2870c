// The shallow-water solver's field outputs: ParaView ImageData and a PNG
// side view.
#pragma once

#include <string>

#include "io/vtk.h"
#include "shallow_water.h"

namespace cosim::fluid {

// depth, discharge and velocity per cell. False on I/O error.
bool write_shallow_water_fields_vtk(const ShallowWater1D& solver, const io::VtkFrameStamp& stamp,
                                    const std::string& path);

// Side view: x across, elevation up, water coloured by the Froude number
// |u|/sqrt(g h0) on viridis from 0 to 1 (saturating above), with a ruler
// line at h0, framed by axes in physical units and the time t_seconds (and
// T = t sqrt(g/h0)). False on I/O error.
bool write_shallow_water_snapshot_png(const ShallowWater1D& solver, double h0, double domain_height,
                                      double t_seconds, const std::string& path);

}  // namespace cosim::fluid
