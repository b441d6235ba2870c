// grain_repose_sweep: angle of repose of a heap poured from a point against
// the rolling-resistance coefficient mu_r, for the chart
// in docs/figures/ (scripts/repose_chart.py).
//
// usage: grain_repose_sweep [--engine dem|box2d] [--grains N] [--model constant|epsd]
//                           [--seeds K] [--mu-r a,b,c,...]
// Prints a CSV: engine,model,mu_r,seed,grains,angle_deg,fit_rms_m,fit_bins,
// peak_height_m,half_base_m,max_speed_m_s,lost.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "repose.h"

namespace {

[[noreturn]] void refuse(const std::string& option, const std::string& value,
                         const char* expected) {
  std::fprintf(stderr, "grain_repose_sweep: %s: '%s' is not %s\n", option.c_str(), value.c_str(),
               expected);
  std::exit(2);
}

// A whole number from 1 to `most`, all of the text.
int whole_number(const std::string& option, const std::string& text, long most) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || v < 1 || v > most) {
    refuse(option, text, ("a whole number from 1 to " + std::to_string(most)).c_str());
  }
  return static_cast<int>(v);
}

// A finite number >= 0, all of the text.
double coefficient(const std::string& option, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v) || v < 0) {
    refuse(option, text, "a finite number >= 0");
  }
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace cosim::grain;
  HeapSettings settings;
  settings.grains = 600;
  std::string model = "constant";
  int seeds = 1;
  std::vector<double> mu_r = {0.0, 0.02, 0.05, 0.1, 0.2, 0.3};
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "grain_repose_sweep: %s needs a value\n", arg.c_str());
        std::exit(2);
      }
      if (argv[i + 1][0] == '\0') refuse(arg, "", "a value (it is empty)");
      return argv[++i];
    };
    if (arg == "--help" || arg == "-h") {
      std::printf(
          "usage: grain_repose_sweep [--engine dem|box2d] [--grains N] [--model constant|epsd]\n"
          "                          [--seeds K] [--mu-r a,b,c,...]\n"
          "Pours a heap from a point onto a rough bed for each mu_r and prints its repose\n"
          "angle as CSV (grain_service/experiments/repose.h).\n");
      return 0;
    } else if (arg == "--engine") {
      settings.engine = value();
      if (settings.engine != "dem" && settings.engine != "box2d") {
        refuse(arg, settings.engine, "dem or box2d");
      }
    } else if (arg == "--grains") {
      settings.grains = whole_number(arg, value(), 1000000);
    } else if (arg == "--seeds") {
      seeds = whole_number(arg, value(), 10000);
    } else if (arg == "--model") {
      model = value();
      if (model != "constant" && model != "epsd") {
        std::fprintf(stderr, "grain_repose_sweep: --model is constant or epsd\n");
        return 2;
      }
    } else if (arg == "--mu-r") {
      mu_r.clear();
      std::stringstream list(value());
      std::string item;
      while (std::getline(list, item, ',')) mu_r.push_back(coefficient(arg, item));
      if (mu_r.empty()) refuse(arg, "", "a list of numbers");
    } else {
      std::fprintf(stderr, "grain_repose_sweep: unknown argument %s (see --help)\n", arg.c_str());
      return 2;
    }
  }
  settings.contact.rolling_model = model == "epsd" ? RollingModel::kEpsd : RollingModel::kConstant;
  std::printf(
      "engine,model,mu_r,seed,grains,angle_deg,fit_rms_m,fit_bins,peak_height_m,half_base_m,"
      "max_speed_m_s,lost\n");
  for (double m : mu_r) {
    for (int seed = 1; seed <= seeds; ++seed) {
      settings.contact.mu_r = m;
      settings.seed = static_cast<uint64_t>(seed);
      const HeapResult r = pour_heap(settings);
      std::printf("%s,%s,%g,%d,%d,%.3f,%.4g,%d,%.5g,%.5g,%.3g,%d\n", settings.engine.c_str(),
                  model.c_str(), m, seed, settings.grains, r.angle_deg, r.fit_rms, r.fit_bins,
                  r.peak_height, r.half_base, r.max_speed, r.lost);
      std::fflush(stdout);
    }
  }
  return 0;
}
