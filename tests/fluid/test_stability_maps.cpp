// The fluid stability maps (issue 9), reduced: TRT's stable region strictly
// contains BGK's on the decaying shear wave (stability test 2), and the
// committed maps (docs/figures/stability_*.csv, scripts/stability_maps.py)
// are what the map code computes today at the points recomputed here.
//
// "Stable region" is where a run does not blow up (verdict stable or
// inaccurate); see bench/stability_map_fluid.h for the flows, references
// (exact viscous decay exp(-nu k^2 t); the dam-break front of the scene's
// own configuration) and the 10% accuracy line.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>

#include "../../bench/stability_map_fluid.h"

namespace cosim::stability_map {
namespace {

// verdict by (operator, tau - 1/2, Mach), from a committed map.
using Key = std::tuple<std::string, double, double>;
std::map<Key, std::string> committed(const std::string& name) {
  std::ifstream in(std::string(COSIM_SOURCE_DIR) + "/docs/figures/" + name);
  EXPECT_TRUE(in.good()) << name;
  std::map<Key, std::string> out;
  std::string line;
  std::getline(in, line);  // flow,operator,tau_margin,tau,mach,verdict,error,steps
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string flow, op, margin, tau, mach, verdict;
    std::getline(ls, flow, ',');
    std::getline(ls, op, ',');
    std::getline(ls, margin, ',');
    std::getline(ls, tau, ',');
    std::getline(ls, mach, ',');
    std::getline(ls, verdict, ',');
    out[{op, std::stod(margin), std::stod(mach)}] = verdict;
  }
  return out;
}

std::string committed_verdict(const std::map<Key, std::string>& map, const std::string& op,
                              double margin, double mach) {
  for (const auto& [key, verdict] : map) {
    if (std::get<0>(key) == op && std::fabs(std::get<1>(key) / margin - 1) < 1e-6 &&
        std::fabs(std::get<2>(key) - mach) < 1e-9)
      return verdict;
  }
  return "missing";
}

TEST(StabilityMaps, TrtStableRegionStrictlyContainsBgkOnTheShearWave) {
  const FluidOperator bgk{fluid::CollisionKind::kBgk, false};
  const FluidOperator trt{fluid::CollisionKind::kTrt, false};
  const auto map = committed("stability_shear_wave.csv");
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
      // The committed map says the same.
      EXPECT_EQ(committed_verdict(map, "BGK", margin, mach), verdict_name(b.verdict));
      EXPECT_EQ(committed_verdict(map, "TRT", margin, mach), verdict_name(t.verdict));
    }
  }
  // Strictly: at least one point where BGK blows up and TRT does not.
  EXPECT_GT(trt_only, 0);
}

TEST(StabilityMaps, ShearWaveDecaysAtTheLatticeViscosity) {
  // A well-resolved point: the measured decay rate matches nu = (tau - 1/2)/3
  // within 1% (exact Navier-Stokes decay exp(-nu k^2 t)); the map's 10%
  // line is far from it.
  const FluidPoint p = shear_wave_point({fluid::CollisionKind::kTrt, false}, 0.6, 0.1);
  EXPECT_EQ(p.verdict, Verdict::kStable);
  EXPECT_LT(p.error, 0.01);
}

TEST(StabilityMaps, DamBreakPointsMatchTheCommittedMap) {
  // Four points of the 32 cells per h0 map, on both sides of its edges.
  DamBreakOptions options;
  options.scene_path = std::string(COSIM_SOURCE_DIR) + "/scenes/dam_break.pbtxt";
  options.cells_per_h0 = 32;
  const std::vector<double> reference = dam_break_reference(options);
  // Against Ritter's ideal front Z = 1 + 2T: the reference is slower but on its way.
  for (size_t i = 0; i < reference.size(); ++i) {
    EXPECT_LT(reference[i], 1.0 + 2.0 * options.sample_T[i]);
    EXPECT_GT(reference[i], 1.0);
  }
  const auto map = committed("stability_dam_break_32.csv");
  struct Case {
    FluidOperator op;
    double margin, mach;
  };
  const Case cases[] = {{{fluid::CollisionKind::kTrt, false}, 1e-4, 0.1},
                        {{fluid::CollisionKind::kBgk, false}, 1e-4, 0.1},
                        {{fluid::CollisionKind::kTrt, true}, 1e-4, 0.3},
                        {{fluid::CollisionKind::kBgk, false}, 3e-4, 0.4}};
  for (const Case& c : cases) {
    const FluidPoint p = dam_break_point(options, reference, c.op, 0.5 + c.margin, c.mach);
    std::printf("dam break %s tau-1/2 %.0e Mach %.2f: %s (error %.3g, %lld steps)\n", p.op.c_str(),
                c.margin, c.mach, verdict_name(p.verdict), p.error,
                static_cast<long long>(p.steps));
    EXPECT_EQ(committed_verdict(map, p.op, c.margin, c.mach), verdict_name(p.verdict))
        << p.op << " " << c.margin << " " << c.mach;
  }
}

}  // namespace
}  // namespace cosim::stability_map
