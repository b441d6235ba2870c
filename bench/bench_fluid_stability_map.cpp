// Stability map of the fluid operators over (tau, Mach): the
// decaying shear wave and the dry dam break, for BGK and TRT with and
// without Smagorinsky (see stability_map_fluid.h for the flows, references
// and classification). Writes one CSV row per point and prints key=value
// lines: for each flow, operator and Mach number, the smallest tau - 1/2
// that is not unstable and the smallest that is stable.
//
// Usage: bench_fluid_stability_map [--flow shear_wave|dam_break|all]
//                                  [--scene scenes/dam_break.pbtxt] [--cells N] [--machs M1,M2,...]
//                                  [--out FILE.csv]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "stability_map_fluid.h"

using namespace cosim::stability_map;

int main(int argc, char** argv) {
  std::string flow = "all";
  std::string scene = "scenes/dam_break.pbtxt";
  std::string out = "stability_fluid.csv";
  int cells = 16;
  std::vector<double> machs = default_machs();
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if ((arg == "--flow" || arg == "--scene" || arg == "--out") && i + 1 < argc) {
      (arg == "--flow" ? flow : arg == "--scene" ? scene : out) = argv[++i];
    } else if (arg == "--machs" && i + 1 < argc) {
      machs.clear();
      for (char* s = argv[++i]; *s != 0;) {
        char* end = nullptr;
        machs.push_back(std::strtod(s, &end));
        if (end == s) break;
        s = *end == ',' ? end + 1 : end;
      }
    } else if (arg == "--cells" && i + 1 < argc) {
      cells = std::atoi(argv[++i]);
    } else if (arg == "--help" || arg == "-h") {
      std::printf(
          "usage: %s [--flow shear_wave|dam_break|all] [--scene DAM_BREAK.pbtxt] [--cells N]\n"
          "       [--machs M1,M2,...] [--out FILE]  (N: dam-break cells per h0, default 16)\n",
          argv[0]);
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
  std::fprintf(csv, "flow,operator,tau_margin,tau,mach,verdict,error,steps\n");
  const auto start = std::chrono::steady_clock::now();
  std::vector<FluidPoint> points;
  auto record = [&](const FluidPoint& p) {
    std::fprintf(csv, "%s,%s,%.6g,%.8g,%.4g,%s,%.6g,%lld\n", p.flow.c_str(), p.op.c_str(),
                 p.tau - 0.5, p.tau, p.mach, verdict_name(p.verdict), p.error,
                 static_cast<long long>(p.steps));
    std::fflush(csv);
    points.push_back(p);
  };
  if (flow == "all" || flow == "shear_wave") {
    for (const auto& op : all_operators())
      for (const double mach : machs)
        for (const double margin : default_tau_margins())
          record(shear_wave_point(op, 0.5 + margin, mach));
  }
  if (flow == "all" || flow == "dam_break") {
    DamBreakOptions options;
    options.scene_path = scene;
    options.cells_per_h0 = cells;
    const std::vector<double> reference = dam_break_reference(options);
    std::printf("dam_break_reference_front_Z=");
    for (size_t i = 0; i < reference.size(); ++i) std::printf("%s%.4f", i ? "," : "", reference[i]);
    std::printf("\n");
    for (const auto& op : all_operators())
      for (const double mach : machs)
        for (const double margin : default_tau_margins())
          record(dam_break_point(options, reference, op, 0.5 + margin, mach));
  }
  std::fclose(csv);
  // Per flow, operator and Mach: the smallest margin not unstable, and stable.
  std::map<std::string, std::pair<double, double>> edges;
  for (const auto& p : points) {
    char key[128];
    std::snprintf(key, sizeof key, "%s.%s.mach_%.3g", p.flow.c_str(), p.op.c_str(), p.mach);
    auto [it, inserted] = edges.try_emplace(key, HUGE_VAL, HUGE_VAL);
    if (p.verdict != Verdict::kUnstable) it->second.first = std::min(it->second.first, p.tau - 0.5);
    if (p.verdict == Verdict::kStable) it->second.second = std::min(it->second.second, p.tau - 0.5);
  }
  for (const auto& [key, edge] : edges)
    std::printf("%s.min_margin_finite=%.3g %s.min_margin_stable=%.3g\n", key.c_str(), edge.first,
                key.c_str(), edge.second);
  std::printf("points=%zu wall_seconds=%.2f csv=%s\n", points.size(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
              out.c_str());
  return 0;
}
