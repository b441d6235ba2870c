// Grain samples as in the paper (section 2.2): diameters from the cumulative
// beta distribution of Voivret et al. (2007), a dilute column on a regular
// grid, compaction until at rest, and the sample file id,x,y,r.
//
// Voivret's distribution is by area fraction: the fraction of the total grain
// AREA in grains of diameter below d is the regularised incomplete beta
// function I_u(a, b) with u = (d - d_min)/(d_max - d_min). By number, the
// density is that area density divided by d^2, which is how it is sampled.
// Its regularised incomplete beta function is our own continued fraction.
//
// Compaction is "gravity plus a piston": the column stands on a floor between
// two frictionless side walls, and a top plate pushes down with a pressure
// equal to the column's own weight over its width. The plate is massless and
// viscous (its speed is the force imbalance over a damper, capped), so it
// closes the column quasi-statically. Grain friction is off while compacting,
// which gives the densest packing and makes the packing fraction the same from
// one sample to the next (the walls keep a little friction, mu_wall = 0.1). Once the column is at
// rest under the plate, the plate is removed and the column settles again under gravity alone. "At
// rest" is a mean kinetic energy per grain below rest_energy_ratio * m_mean * g * d_mean.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "grain_engine.h"

namespace cosim::grain {

// I_x(a, b), by Lentz's evaluation of the continued fraction (x in [0, 1]).
double regularized_incomplete_beta(double x, double a, double b);
// The x with I_x(a, b) = p, by bisection (to double precision).
double inverse_regularized_incomplete_beta(double p, double a, double b);

struct BetaDiameterDistribution {
  double a = 2, b = 2;                    // shape parameters
  double d_min = 0.8e-3, d_max = 1.2e-3;  // m

  // Fraction of the total grain area in grains of diameter below d.
  double area_cdf(double d) const;
};

// `count` diameters, by number, whose area-weighted distribution is the beta
// distribution above; every value lies in [d_min, d_max]. Stratified in the
// number cumulative (one draw per 1/count slice), in random order.
// Deterministic for a seed.
std::vector<double> sample_diameters(const BetaDiameterDistribution& distribution, int count,
                                     uint64_t seed);

struct SampleGrain {
  int id = 0;
  double x = 0, y = 0, r = 0;  // m
};

struct GrainSample {
  std::vector<SampleGrain> grains;
  double width = 0;  // m, column width (between the side walls)
  // Equivalent column height: grain area / (width * packing_fraction), m. It
  // does not hang on the one grain that sticks out of the rough top.
  double height = 0;
  double top = 0;  // m, top of the highest grain above the floor
  // Grain area over the area of an interior band of the column (from d_max
  // above the floor to 2*d_max below the top), walls included: the band keeps
  // the rough top out, so samples of different heights compare.
  double packing_fraction = 0;
  double bulk_packing_fraction = 0;  // grain area over width*top
  double kinetic_energy_ratio = 0;   // mean KE per grain / (m_mean g d_mean) at the end
  double settle_time = 0;            // s of simulated compaction
};

struct CompactionSettings {
  double density = 2500;  // kg/m^3
  double gravity = 9.81;  // m/s^2
  // Contact for the compaction only: no grain-grain friction (see above); a
  // little wall friction so that a rattler left on the floor stops instead of
  // sliding on a frictionless floor for ever.
  ContactParameters contact{.k_n = 5e5, .alpha = 0.5, .beta = 0.1, .mu = 0, .mu_wall = 0.1};
  double piston_pressure_factor = 1.0;  // plate pressure / (column weight / width)
  double piston_max_speed = 0.05;       // m/s
  double rest_energy_ratio = 1e-8;      // see above
  double max_time = 1.0;                // s per stage; beyond it, throw
  double dt_fraction = 0.05;            // DEM step over the critical step
};

struct ColumnSpecification {
  int count = 0;
  double width = 0;  // m
  BetaDiameterDistribution distribution;
  uint64_t seed = 1;
};

// Generates, places and compacts a column with its left wall at x = 0 and its
// floor at y = 0. Throws std::runtime_error if it does not come to rest
// within max_time.
GrainSample generate_sample(const ColumnSpecification& column, const CompactionSettings& settings);

// Packing fraction of discs in the band x in [x0, x1], y in [y0, y1] (exact
// disc-band intersection areas).
double band_packing_fraction(const std::vector<SampleGrain>& grains, double x0, double x1,
                             double y0, double y1);
// Fills packing_fraction, bulk_packing_fraction, width, height and top from the grains.
void measure_sample(GrainSample& sample, double width, double d_max);

// CSV: '#' comment lines (the packing fraction among them), a header line
// id,x,y,r, then one grain per line, SI units.
void save_sample_csv(const std::string& path, const GrainSample& sample,
                     const std::string& comment = "");
// Reads such a file (comments skipped) with common/grain_file.h; throws
// BadInput naming the file and line of a malformed row.
std::vector<SampleGrain> load_sample_csv(const std::string& path);

// The rough bed's grains: side by side from x0 (touching), centres at y = r,
// as many as fit before x1, diameters from `diameters` in order (cycled).
std::vector<SampleGrain> rough_bed_grains(const std::vector<double>& diameters, double x0,
                                          double x1);

}  // namespace cosim::grain
