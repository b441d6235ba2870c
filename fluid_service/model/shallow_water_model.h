// The 1D shallow-water reference model (shallow_water.h) as the FluidModel of
// a grain-free scene with fluid.model = SHALLOW_WATER.
//
// Set-up from the scene:
//  - fluid.shallow_water_cells cells over domain.length, flat bed at y = 0;
//  - initial depth per cell: the top (y1) of the highest water box whose
//    [x0, x1) holds the cell centre, at rest (y0 is not used: the water
//    stands on the bed);
//  - left/right walls NO_SLIP, FREE_SLIP or unspecified are reflective
//    (friction is not modelled in 1D), PERIODIC wraps around, PRESSURE_OUTLET
//    is transmissive; VELOCITY_INLET is refused.
//
// Time step: FIXED, because the run loop counts integer steps:
//   dt = 0.4 dx / peak_speed,  peak_speed = fluid.resolution.peak_velocity if
//   given, else 2 sqrt(g h0), the dry-bed front speed, which bounds the wave
//   speeds of a dam break from rest. step() throws std::runtime_error if the
//   CFL number of a step ever exceeds 1 (it is 0.4 when the bound holds).
//
// Probes (in scene order, derived columns right after their probe):
//  - FRONT_POSITION: the largest x at which the depth reaches the wet/dry
//    threshold 1e-3 h0, interpolated linearly between cell centres (the LBM
//    uses half a bottom cell; on Ritter's profile that depth lies 4.7% of 2 c0 t
//    behind the exact tip); <name>_Z = x/reference_length when that is > 0;
//  - WATER_DEPTH: h at x, linear between cell centres; <name>_H = h/h0;
//  - TOTAL_MASS: density * volume, kg/m;
//  - MAX_VELOCITY: max |u|, m/s; <name>_froude = max|u|/sqrt(g h0). There is
//    no lattice here, so no Mach number (diagnostics().peak_mach is 0).
#pragma once

#include <memory>

#include "fluid_model.h"
#include "shallow_water_probes.h"

namespace cosim::fluid {

// dt * peak_speed / dx of the fixed step.
inline constexpr double kShallowWaterNominalCfl = 0.4;

std::unique_ptr<FluidModel> make_shallow_water_model(const scene::Scene& scene,
                                                     const LatticeUnits& units);

}  // namespace cosim::fluid
