// Regenerates the paper's five grain samples (spl05 ... spl09) as CSV files.
//
// Every sample is a column of the same width with a fixed number of grains;
// its height follows from the compaction. h0 (the paper's water depth) is one
// value for all five, stated below and in docs/grains.md; the tool prints the
// resulting hc/h0 against the paper's.
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "sample_generation.h"

namespace {

struct PaperSample {
  const char* name;
  double hc_over_h0;
  int count;
};

constexpr PaperSample kPaperSamples[] = {{"spl05", 0.508, 229},
                                         {"spl06", 0.610, 275},
                                         {"spl07", 0.711, 316},
                                         {"spl08", 0.813, 360},
                                         {"spl09", 0.915, 407}};

// The choices stated in docs/grains.md.
constexpr double kBetaA = 2.0, kBetaB = 2.0;
constexpr double kDMin = 0.8e-3, kDMax = 1.2e-3;  // m
constexpr double kColumnWidth = 10.0e-3;          // m, about ten grains
constexpr double kH0 = 41.2e-3;  // m, the water depth h0 (least squares, see --help)
constexpr uint64_t kBaseSeed = 20070101;
constexpr int kMaxTrials = 6;

void print_help() {
  std::printf(
      "usage: grain_make_samples [--out-dir DIR] [--only NAME]\n"
      "Regenerates scenes/samples/spl05.csv ... spl09.csv (the paper's five samples):\n"
      "beta(a=%g, b=%g) diameters by area in [%g, %g] mm, a %g mm wide column, compacted\n"
      "by gravity and a piston, then settled. h0 = %g mm.\n",
      kBetaA, kBetaB, kDMin * 1e3, kDMax * 1e3, kColumnWidth * 1e3, kH0 * 1e3);
  std::printf(
      "\n"
      "usage: grain_make_samples --name NAME --count N [--width W] [--beta-a A] [--beta-b B]\n"
      "                          [--d-min D] [--d-max D] [--seed S] [--aspect R | --height H]\n"
      "                          [--out-dir DIR]\n"
      "One further sample NAME.csv (e.g. for a parametric study of the collapse): N grains\n"
      "in a column W m wide (default %g), diameters from beta(A, B) by area in [D_min, D_max] m\n"
      "(defaults as above). --aspect R keeps N and adjusts the width until hc/W = R;\n"
      "--height H keeps W and adjusts N until hc is H m (N starts from --count). Both stop\n"
      "within 0.5 %% or after %d compactions (then keeping the closest, with a warning) and\n"
      "print each trial.\n",
      kColumnWidth, kMaxTrials);
}

// Generates one sample and, with a target aspect ratio or height, repeats the
// compaction with the width (or the count) rescaled until the column meets it:
// the packing fraction, and so hc, is only known after compacting.
int make_custom_sample(const std::string& out_dir, const std::string& name,
                       cosim::grain::ColumnSpecification column, double target_aspect,
                       double target_height) {
  cosim::grain::CompactionSettings settings;
  cosim::grain::GrainSample sample;
  cosim::grain::ColumnSpecification kept = column;  // the trial closest to the target
  double kept_miss = 0;
  std::printf("trial,count,width_m,hc_m,aspect_hc_over_width,packing_fraction\n");
  for (int trial = 1;; ++trial) {
    cosim::grain::GrainSample trial_sample;
    try {
      trial_sample = cosim::grain::generate_sample(column, settings);
    } catch (const std::exception& error) {
      std::fprintf(stderr, "grain_make_samples: %s: %s\n", name.c_str(), error.what());
      return 3;
    }
    const auto& t = trial_sample;
    std::printf("%d,%d,%.6f,%.6f,%.4f,%.4f\n", trial, column.count, column.width, t.height,
                t.height / column.width, t.packing_fraction);
    double miss = 0;
    if (target_aspect > 0) miss = t.height / column.width / target_aspect - 1.0;
    if (target_height > 0) miss = t.height / target_height - 1.0;
    if (trial == 1 || std::abs(miss) < std::abs(kept_miss)) {
      sample = trial_sample;
      kept = column;
      kept_miss = miss;
    }
    if (target_aspect > 0) {
      // At a fixed grain area and packing fraction hc*W is fixed, so hc/W ~ 1/W^2.
      column.width *= std::sqrt(1.0 + miss);
    } else if (target_height > 0) {
      const int count = static_cast<int>(std::lround(column.count / (1.0 + miss)));
      if (count == column.count) miss = 0;  // the nearest count: one grain is the resolution
      column.count = count;
    }
    if (std::abs(miss) < 0.005) break;
    if (trial == kMaxTrials) {
      std::fprintf(stderr,
                   "grain_make_samples: %s: warning: %d compactions did not come within 0.5 %% "
                   "of the target; keeping the closest (%+.2f %%)\n",
                   name.c_str(), kMaxTrials, 100 * kept_miss);
      break;
    }
  }
  column = kept;
  const auto& d = column.distribution;
  char comment[640];
  std::snprintf(comment, sizeof comment,
                "%s: a further sample (not one of the paper's), N = %d\n"
                "generated by grain_make_samples: beta a=%g b=%g by area, d in [%g, %g] m, "
                "column width %.6g m, seed %llu\n"
                "h0_m=%g hc_over_h0=%.4f aspect_hc_over_width=%.4f (hc = grain area / (width * "
                "packing_fraction)) kinetic_energy_ratio=%.3g (mean KE per grain / (m g d))",
                name.c_str(), static_cast<int>(sample.grains.size()), d.a, d.b, d.d_min, d.d_max,
                sample.width, static_cast<unsigned long long>(column.seed), kH0,
                sample.height / kH0, sample.height / sample.width, sample.kinetic_energy_ratio);
  cosim::grain::save_sample_csv(out_dir + "/" + name + ".csv", sample, comment);
  std::printf(
      "# %s: count=%d width_m=%.6f hc_m=%.6f hc_over_h0=%.4f aspect=%.4f packing_fraction=%.4f "
      "kinetic_energy_ratio=%.3g\n",
      name.c_str(), static_cast<int>(sample.grains.size()), sample.width, sample.height,
      sample.height / kH0, sample.height / sample.width, sample.packing_fraction,
      sample.kinetic_energy_ratio);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out_dir = "scenes/samples";
  std::string only;
  std::string custom_name;
  cosim::grain::ColumnSpecification custom;
  custom.width = kColumnWidth;
  custom.distribution = {.a = kBetaA, .b = kBetaB, .d_min = kDMin, .d_max = kDMax};
  custom.seed = kBaseSeed + 100;
  double target_aspect = 0, target_height = 0;
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    // Every refusal names the option and exits 2.
    auto refuse = [](const char* option, const char* expected) {
      std::fprintf(stderr, "grain_make_samples: %s needs %s\n", option, expected);
      std::exit(2);
    };
    auto text = [&](const char* option) -> std::string {
      if (k + 1 >= argc || argv[k + 1][0] == '\0') refuse(option, "a value");
      return argv[++k];
    };
    auto number = [&](const char* option) {
      const std::string value = text(option);
      char* end = nullptr;
      const double v = std::strtod(value.c_str(), &end);
      if (*end != '\0' || !std::isfinite(v) || !(v > 0)) {
        refuse(option, "a positive finite number");
      }
      return v;
    };
    // A whole number from 1 to `most`: a count or a seed, never rounded.
    auto whole = [&](const char* option, unsigned long long most) {
      const std::string value = text(option);
      char* end = nullptr;
      errno = 0;
      const unsigned long long v = std::strtoull(value.c_str(), &end, 10);
      if (value[0] == '-' || *end != '\0' || errno != 0 || v < 1 || v > most) {
        refuse(option, ("a whole number from 1 to " + std::to_string(most)).c_str());
      }
      return v;
    };
    if (arg == "--help" || arg == "-h") {
      print_help();
      return 0;
    } else if (arg == "--out-dir") {
      out_dir = text("--out-dir");
    } else if (arg == "--only") {
      only = text("--only");
    } else if (arg == "--name") {
      custom_name = text("--name");
      // It becomes a file name in the output folder.
      const bool plain =
          custom_name[0] != '.' && custom_name.find_first_not_of(
                                       "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                       "0123456789._+-") == std::string::npos;
      if (!plain) refuse("--name", "a plain name (letters, digits, . _ + -, not leading .)");
    } else if (arg == "--count") {
      custom.count = static_cast<int>(whole("--count", 10000000));
    } else if (arg == "--width") {
      custom.width = number("--width");
    } else if (arg == "--beta-a") {
      custom.distribution.a = number("--beta-a");
    } else if (arg == "--beta-b") {
      custom.distribution.b = number("--beta-b");
    } else if (arg == "--d-min") {
      custom.distribution.d_min = number("--d-min");
    } else if (arg == "--d-max") {
      custom.distribution.d_max = number("--d-max");
    } else if (arg == "--seed") {
      custom.seed = whole("--seed", std::numeric_limits<uint64_t>::max());
    } else if (arg == "--aspect") {
      target_aspect = number("--aspect");
    } else if (arg == "--height") {
      target_height = number("--height");
    } else {
      std::fprintf(stderr, "grain_make_samples: unknown argument %s (see --help)\n", arg.c_str());
      return 2;
    }
  }
  if (!custom_name.empty()) {
    if (custom.count < 2 || !(custom.distribution.d_max > custom.distribution.d_min) ||
        (target_aspect > 0 && target_height > 0)) {
      std::fprintf(stderr,
                   "grain_make_samples: --name needs --count >= 2, --d-max above --d-min, and "
                   "at most one of --aspect and --height\n");
      return 2;
    }
    return make_custom_sample(out_dir, custom_name, custom, target_aspect, target_height);
  }
  cosim::grain::CompactionSettings settings;
  struct Generated {
    const PaperSample* paper;
    uint64_t seed;
    cosim::grain::GrainSample sample;
    double wall_seconds;
  };
  std::vector<Generated> generated;
  for (std::size_t k = 0; k < std::size(kPaperSamples); ++k) {
    const PaperSample& paper = kPaperSamples[k];
    if (!only.empty() && only != paper.name) continue;
    cosim::grain::ColumnSpecification column;
    column.count = paper.count;
    column.width = kColumnWidth;
    column.distribution = {.a = kBetaA, .b = kBetaB, .d_min = kDMin, .d_max = kDMax};
    column.seed = kBaseSeed + k;
    const auto start = std::chrono::steady_clock::now();
    try {
      generated.push_back(
          {&paper, column.seed, cosim::grain::generate_sample(column, settings),
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
    } catch (const std::exception& error) {
      std::fprintf(stderr, "grain_make_samples: %s: %s\n", paper.name, error.what());
      return 3;
    }
  }
  if (generated.empty()) {
    std::fprintf(stderr, "grain_make_samples: no sample named %s\n", only.c_str());
    return 2;
  }
  // h0 by least squares of hc/h0 against the paper's ratios over the five
  // samples (one h0 for all), rounded to 0.1 mm; with --only, the value a
  // full run gave (kH0).
  double h0 = kH0;
  if (generated.size() == std::size(kPaperSamples)) {
    double num = 0, den = 0;
    for (const Generated& g : generated) {
      num += g.sample.height * g.sample.height;
      den += g.sample.height * g.paper->hc_over_h0;
    }
    h0 = std::round(num / den * 1e4) / 1e4;
  }
  std::printf("# h0_m=%g (%s)\n", h0,
              generated.size() == std::size(kPaperSamples) ? "least squares over the five"
                                                           : "the documented value");
  std::printf(
      "sample,count,hc_m,hc_over_h0,target_hc_over_h0,relative_error,packing_fraction,"
      "bulk_packing_fraction,top_m,kinetic_energy_ratio,settle_time_s,wall_s\n");
  for (const Generated& g : generated) {
    const auto& sample = g.sample;
    const double ratio = sample.height / h0;
    char comment[640];
    std::snprintf(comment, sizeof comment,
                  "%s: the paper's sample with hc/h0 = %.3f and N = %d\n"
                  "regenerated by grain_make_samples: beta a=%g b=%g by area, d in [%g, %g] m, "
                  "column width %g m, seed %llu\n"
                  "h0_m=%g hc_over_h0=%.4f (hc = grain area / (width * packing_fraction)) "
                  "kinetic_energy_ratio=%.3g (mean KE per grain / (m g d))",
                  g.paper->name, g.paper->hc_over_h0, g.paper->count, kBetaA, kBetaB, kDMin, kDMax,
                  kColumnWidth, static_cast<unsigned long long>(g.seed), h0, ratio,
                  sample.kinetic_energy_ratio);
    cosim::grain::save_sample_csv(out_dir + "/" + g.paper->name + ".csv", sample, comment);
    std::printf("%s,%d,%.6f,%.4f,%.3f,%+.4f,%.4f,%.4f,%.6f,%.3g,%.3f,%.1f\n", g.paper->name,
                g.paper->count, sample.height, ratio, g.paper->hc_over_h0,
                ratio / g.paper->hc_over_h0 - 1.0, sample.packing_fraction,
                sample.bulk_packing_fraction, sample.top, sample.kinetic_energy_ratio,
                sample.settle_time, g.wall_seconds);
  }
  return 0;
}
