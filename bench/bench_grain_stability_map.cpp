// Stability map of the custom DEM over (dt / critical dt, restitution)
// (cases and classification in stability_map_dem.h). Writes one CSV
// row per point and prints key=value lines: for each restitution, the
// largest dt fraction that is not unstable and the largest that is stable.
//
// Usage: bench_grain_stability_map [--out FILE.csv]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "stability_map_dem.h"

using namespace cosim::stability_map;

int main(int argc, char** argv) {
  std::string out = "stability_dem.csv";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (arg == "--help" || arg == "-h") {
      std::printf("usage: %s [--out FILE.csv]\n", argv[0]);
      return 0;
    } else {
      std::fprintf(stderr, "unknown argument %s (try --help)\n", arg.c_str());
      return 2;
    }
  }
  std::FILE* csv = std::fopen(out.c_str(), "w");
  if (csv == nullptr) {
    std::perror(out.c_str());
    return 3;
  }
  std::fprintf(csv,
               "dt_fraction,restitution,alpha,verdict,measured_restitution,restitution_error,"
               "pile_energy_ratio,reason\n");
  const auto start = std::chrono::steady_clock::now();
  int points = 0;
  for (const double e : default_restitutions()) {
    double largest_finite = 0, largest_stable = 0;
    for (const double fraction : default_dt_fractions()) {
      const DemPoint p = dem_point(fraction, e);
      std::fprintf(csv, "%.4g,%.4g,%.6g,%s,%.6g,%.6g,%.6g,%s\n", p.dt_fraction, p.restitution,
                   p.alpha, p.verdict.c_str(), p.measured_restitution, p.restitution_error,
                   p.pile_energy_ratio, p.reason.c_str());
      ++points;
      if (p.verdict != "unstable") largest_finite = std::max(largest_finite, fraction);
      if (p.verdict == "stable") largest_stable = std::max(largest_stable, fraction);
    }
    std::printf("dem.e_%.3g.max_fraction_finite=%.3g dem.e_%.3g.max_fraction_stable=%.3g\n", e,
                largest_finite, e, largest_stable);
  }
  std::fclose(csv);
  std::printf("points=%d wall_seconds=%.2f csv=%s\n", points,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
              out.c_str());
  return 0;
}
