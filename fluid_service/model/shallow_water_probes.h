// The scene's probes on the shallow-water solver, SI (see
// shallow_water_model.h for what each reports).
#pragma once

#include <utility>
#include <vector>

#include "fluid_model.h"
#include "scene.pb.h"
#include "shallow_water.h"

namespace cosim::fluid {

// Relative depth (of h0) at which FRONT_POSITION places the wet/dry front.
inline constexpr double kShallowWaterFrontThreshold = 1e-3;

double shallow_water_peak_velocity(const ShallowWater1D& solver);
// The largest x at which the depth reaches `threshold` (m), linear between
// cell centres.
double shallow_water_front_position(const ShallowWater1D& solver, double threshold);
// The depth at x, linear between cell centres.
double shallow_water_depth_at(const ShallowWater1D& solver, double x);

// density: kg/m^3, for TOTAL_MASS. Throws std::invalid_argument for a probe
// kind the model does not support.
void evaluate_shallow_water_probes(const ShallowWater1D& solver, double h0, double density,
                                   const google::protobuf::RepeatedPtrField<scene::Probe>& probes,
                                   std::vector<ProbeColumn>& out);

// (x, h) in metres at every cell centre.
std::vector<std::pair<double, double>> shallow_water_surface_profile(const ShallowWater1D& solver);

}  // namespace cosim::fluid
