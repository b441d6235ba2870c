// The hydraulic radius: the fluid sees a grain of radius r as a disc of
// radius kappa*r. Touching discs seal the pore between them in 2D; the
// reduction leaves fluid nodes between touching grains, so that the pore
// water can flow. The stability guard, `cosim check` and the fluid service
// take kappa from this one rule.
//
// Pure arithmetic on values, header-only: the guard (in cosim_common) links
// it without the fluid models.
#pragma once

#include <algorithm>

namespace cosim::fluid {

// Fluid nodes (cell widths) between two touching grains after the reduction;
// 2D pores do not percolate below this.
inline constexpr double kMinFluidGapCells = 2.0;

// The largest kappa that leaves `gap_cells` fluid cells between two touching
// grains of radius `radius` (m) on a lattice of spacing dx (m).
inline double hydraulic_radius_factor_for_gap(double radius, double dx, double gap_cells) {
  return 1.0 - gap_cells * dx / (2.0 * radius);
}

// kappa when the scene sets none: the largest that keeps kMinFluidGapCells
// between the smallest touching grains, at most 1; a single grain has no
// neighbour to close a pore with, so it keeps its true radius.
inline double default_hydraulic_radius_factor(double smallest_radius, double dx,
                                              bool several_grains) {
  if (!several_grains) return 1.0;
  return std::min(1.0, hydraulic_radius_factor_for_gap(smallest_radius, dx, kMinFluidGapCells));
}

// Fluid cells between two touching grains of radius `radius` seen at kappa*r.
inline double fluid_gap_cells(double radius, double kappa, double dx) {
  return 2.0 * radius * (1.0 - kappa) / dx;
}

}  // namespace cosim::fluid
