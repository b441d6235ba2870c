#include "repose.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "sample_generation.h"

namespace cosim::grain {

HeapResult pour_heap(const HeapSettings& settings) {
  const BetaDiameterDistribution& dist = settings.distribution;
  const std::vector<double> diameters = sample_diameters(dist, settings.grains, settings.seed);
  double d_mean = 0;
  for (double d : diameters) d_mean += d;
  d_mean /= static_cast<double>(diameters.size());
  const double half_width = settings.bed_half_width * d_mean;

  GrainEngineConfig config;
  config.gravity = settings.gravity;
  config.contact = settings.contact;
  config.max_dt_fraction = settings.max_dt_fraction;
  config.box2d_reference_radius = 0.5 * d_mean;
  auto engine = make_grain_engine(settings.engine, config);
  const int bed_count = static_cast<int>(std::ceil(2 * half_width / dist.d_min)) + 1;
  const std::vector<SampleGrain> bed = rough_bed_grains(
      sample_diameters(dist, bed_count, settings.seed + 1000), -half_width, half_width);
  double bed_top = 0;
  for (const SampleGrain& g : bed) {
    engine->add_fixed_disc(g.x, g.y, g.r);
    bed_top = std::max(bed_top, g.y + g.r);
  }
  const double wall_length = 4 * half_width;
  engine->add_wall({-wall_length, 0, wall_length, 0});

  // Sub-steps: the DEM's largest accepted step, or for Box2D a tenth of the
  // smallest radius at the speed of a fall from the source.
  const double r_min = 0.5 * dist.d_min;
  double step = 0;
  {
    const double mass_min = settings.density * std::numbers::pi * r_min * r_min;
    GrainEngineConfig probe_config = config;
    auto probe = make_grain_engine(settings.engine, probe_config);
    probe->add_disc({.radius = r_min, .mass = mass_min});
    probe->add_disc({.radius = r_min, .mass = mass_min, .x = 1});
    const double critical = probe->critical_time_step();
    if (critical > 0) {
      step = (1 - 1e-9) * settings.max_dt_fraction * critical;
    } else {
      const double fall = 1.5 * dist.d_max / settings.interval +
                          std::sqrt(2 * settings.gravity * (settings.source_height + 1) * d_mean);
      step = 0.1 * r_min / fall;
    }
  }
  const int substeps =
      std::max(1, static_cast<int>(std::ceil(settings.interval / step * (1 - 1e-12))));

  std::mt19937_64 random(settings.seed);
  std::uniform_real_distribution<double> jitter(-settings.jitter * d_mean,
                                                settings.jitter * d_mean);
  BodyStates s;
  double top = bed_top;  // of the heap near x = 0
  const double source_speed = 1.5 * dist.d_max / settings.interval;
  int poured = 0;
  for (int k = 0; poured < settings.grains; ++k) {
    if (k > 10 * settings.grains) break;  // the source stays blocked: give up
    const double r = 0.5 * diameters[static_cast<std::size_t>(poured)];
    const double x = jitter(random);
    const double y = top + settings.source_height * d_mean + r;
    // The source waits while the last grain is still within reach of it.
    bool blocked = false;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double dx = s.x[i] - x, dy = s.y[i] - y;
      const double reach = s.radius[i] + r + 0.1 * d_mean;
      if (dx * dx + dy * dy < reach * reach) blocked = true;
    }
    if (!blocked) {
      engine->add_disc(
          {.radius = r, .density = settings.density, .x = x, .y = y, .vy = -source_speed});
      ++poured;
    }
    engine->advance(settings.interval, substeps);
    engine->read_states(s);
    top = bed_top;
    for (std::size_t i = 0; i < s.size(); ++i) {
      // Grains still falling from the source are above the heap: only those
      // slower than the fall speed over one diameter count.
      const double speed2 = s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i];
      if (std::abs(s.x[i]) < 2 * d_mean && speed2 < 0.01 * source_speed * source_speed) {
        top = std::max(top, s.y[i] + s.radius[i]);
      }
    }
  }
  const int settle_steps = static_cast<int>(std::ceil(settings.settle_time / settings.interval));
  for (int k = 0; k < settle_steps; ++k) engine->advance(settings.interval, substeps);
  engine->read_states(s);

  HeapResult result;
  // Surface h(x) above the bed, bins of one mean diameter centred on x = 0.
  const int half_bins = static_cast<int>(std::ceil(half_width / d_mean));
  const int bins = 2 * half_bins + 1;
  std::vector<double> surface(static_cast<std::size_t>(bins), 0.0);
  auto centre = [&](int b) { return (b - half_bins) * d_mean; };
  for (std::size_t i = 0; i < s.size(); ++i) {
    result.max_speed = std::max(result.max_speed, std::hypot(s.vx[i], s.vy[i]));
    if (std::abs(s.x[i]) > half_width || s.y[i] < bed_top - s.radius[i]) {
      ++result.lost;
      continue;
    }
    for (int b = 0; b < bins; ++b) {
      const double dx = centre(b) - s.x[i];
      if (std::abs(dx) > s.radius[i]) continue;
      double& h = surface[static_cast<std::size_t>(b)];
      h = std::max(h, s.y[i] + std::sqrt(s.radius[i] * s.radius[i] - dx * dx) - bed_top);
    }
  }
  // The heap's centre: the mean x of its grains.
  double x_centre = 0;
  int counted = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (std::abs(s.x[i]) > half_width) continue;
    x_centre += s.x[i];
    ++counted;
  }
  x_centre /= std::max(1, counted);
  for (int b = 0; b < bins; ++b) {
    result.peak_height = std::max(result.peak_height, surface[static_cast<std::size_t>(b)]);
  }
  int first = bins, last = -1;
  for (int b = 0; b < bins; ++b) {
    if (surface[static_cast<std::size_t>(b)] > 0.5 * d_mean) {
      first = std::min(first, b);
      last = std::max(last, b);
    }
  }
  result.half_base = last >= first ? 0.5 * (centre(last) - centre(first) + d_mean) : 0.0;
  // One least-squares line per flank (left and right of the centre), over the
  // bins between fit_low and fit_high of the peak height.
  double slope_sum = 0, residual = 0;
  int flanks = 0;
  for (int side = -1; side <= 1; side += 2) {
    double n = 0, sx = 0, sh = 0, sxx = 0, sxh = 0;
    std::vector<std::pair<double, double>> points;
    for (int b = 0; b < bins; ++b) {
      const double x = centre(b), h = surface[static_cast<std::size_t>(b)];
      if ((x - x_centre) * side <= 0) continue;
      if (h < settings.fit_low * result.peak_height || h > settings.fit_high * result.peak_height) {
        continue;
      }
      points.emplace_back(x, h);
      n += 1;
      sx += x;
      sh += h;
      sxx += x * x;
      sxh += x * h;
    }
    if (n < 3) continue;
    const double slope = (n * sxh - sx * sh) / (n * sxx - sx * sx);
    const double intercept = (sh - slope * sx) / n;
    for (const auto& [x, h] : points) {
      const double e = h - (intercept + slope * x);
      residual += e * e;
    }
    slope_sum += -side * slope;  // both flanks fall away from the centre
    result.fit_bins += static_cast<int>(n);
    ++flanks;
  }
  if (flanks == 2) {
    result.angle_deg = std::atan(0.5 * slope_sum) * 180.0 / std::numbers::pi;
    result.fit_rms = std::sqrt(residual / result.fit_bins);
  }
  return result;
}

}  // namespace cosim::grain
