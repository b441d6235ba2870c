// Angle of repose of a heap poured from a point.
//
// Discs with diameters from a Voivret beta distribution are poured one at a
// time from a source a few mean diameters above the heap's top at x = 0 (with
// a small seeded jitter in x), each launched down at 1.5 d_max per interval so
// that it clears the source before the next (the source waits while a grain
// is still in its way), onto a rough bed: a row of fixed
// grains of the same distribution, 2*bed_half_width wide, on a floor. The bed
// holds the base, so that the heap's flanks and not its base set the angle
// (on a flat floor, discs without rolling resistance roll away for ever).
// When all are poured the heap settles; then the surface is measured.
//
// The angle: the heap's top surface h(x) (the highest grain top above each
// bin of one mean diameter, above the bed) is fitted by least squares with
// one straight line per flank, left and right of the heap's centre (the mean
// x of its grains), over the bins whose height lies between `fit_low` and
// `fit_high` of the peak height (the rounded top and the scattered toe left
// out); the angle is atan of the mean of the two slopes' magnitudes.
#pragma once

#include <cstdint>
#include <string>

#include "grain_engine.h"
#include "sample_generation.h"

namespace cosim::grain {

struct HeapSettings {
  std::string engine = "dem";
  ContactParameters contact{.k_n = 2e4, .alpha = 0.3, .beta = 1.0, .mu = 0.5, .k_t = 5e3};
  BetaDiameterDistribution distribution{.a = 2, .b = 2, .d_min = 0.8e-3, .d_max = 1.2e-3};
  double density = 2500;         // kg/m^3
  double gravity = 9.81;         // m/s^2
  int grains = 300;              // poured
  double interval = 5e-3;        // s between two grains
  double source_height = 2.0;    // mean diameters above the heap's top
  double jitter = 0.05;          // mean diameters, uniform in [-jitter, jitter]
  double settle_time = 0.3;      // s after the last grain
  double bed_half_width = 60.0;  // mean diameters
  double max_dt_fraction = 0.1;  // DEM step
  double fit_low = 0.15, fit_high = 0.85;
  uint64_t seed = 1;
};

struct HeapResult {
  double angle_deg = 0;    // repose angle from the fit
  double fit_rms = 0;      // rms residual of the fit, m
  int fit_bins = 0;        // bins used by the fit (both flanks)
  double peak_height = 0;  // m above the bed
  double half_base = 0;    // m, half the width of the heap at the bed (bins above 0.5 d)
  double max_speed = 0;    // m/s, largest grain speed at the end
  int lost = 0;            // grains that left the bed (below its top)
};

HeapResult pour_heap(const HeapSettings& settings);

}  // namespace cosim::grain
