// The fluid stability maps, reduced: TRT's stable region strictly contains
// BGK's on the decaying shear wave, and a well-resolved point decays at the
// lattice viscosity. The maps' verdicts are pinned by
// test_stability_maps_regression.cpp.
//
// "Stable region" is where a run does not blow up (verdict stable or
// inaccurate); see bench/stability_map_fluid.h for the flows, references
// (exact viscous decay exp(-nu k^2 t); the dam-break front of the scene's
// own configuration) and the 10% accuracy line.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "../../bench/stability_map_fluid.h"

namespace cosim::stability_map {
namespace {

TEST(StabilityMaps, TrtStableRegionStrictlyContainsBgkOnTheShearWave) {
  const FluidOperator bgk{fluid::CollisionKind::kBgk, false};
  const FluidOperator trt{fluid::CollisionKind::kTrt, false};
  int trt_only = 0;
  // Reduced map: tau - 1/2 a decade apart, Mach across the edge (0.6 to 0.8
  // is where the full map shows both operators failing).
  for (const double mach : {0.3, 0.6, 0.8}) {
    for (const double margin : {1e-4, 1e-3, 1e-2, 1e-1}) {
      const FluidPoint b = shear_wave_point(bgk, 0.5 + margin, mach);
      const FluidPoint t = shear_wave_point(trt, 0.5 + margin, mach);
      std::printf("Mach %.2f tau-1/2 %.0e: BGK %-10s (error %.3g) TRT %-10s (error %.3g)\n", mach,
                  margin, verdict_name(b.verdict), b.error, verdict_name(t.verdict), t.error);
      // Containment: wherever BGK survives, TRT survives.
      if (b.verdict != Verdict::kUnstable) {
        EXPECT_NE(t.verdict, Verdict::kUnstable) << "Mach " << mach << " margin " << margin;
      }
      if (b.verdict == Verdict::kUnstable && t.verdict != Verdict::kUnstable) ++trt_only;
    }
  }
  // Strictly: at least one point where BGK blows up and TRT does not.
  EXPECT_GT(trt_only, 0);
}

TEST(StabilityMaps, ShearWaveDecaysAtTheLatticeViscosity) {
  // A well-resolved point: the measured decay rate matches nu = (tau - 1/2)/3
  // (exact Navier-Stokes decay exp(-nu k^2 t)): measured 2.8e-3, within
  // 7e-3; the map's 10% line is far from it.
  const FluidPoint p = shear_wave_point({fluid::CollisionKind::kTrt, false}, 0.6, 0.1);
  std::printf("TRT tau 0.6 Mach 0.1: decay rate error %.3e\n", p.error);
  EXPECT_EQ(p.verdict, Verdict::kStable);
  EXPECT_LT(p.error, 7e-3);
}

}  // namespace
}  // namespace cosim::stability_map
