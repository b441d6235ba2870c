#include "sample_generation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>

#include "dem_engine.h"
#include "grain_file.h"
#include "io/atomic_file.h"
#include "io/number_format.h"

namespace cosim::grain {

namespace {

// Continued fraction of I_x(a, b) (the expansion converges fast for
// x < (a + 1)/(a + b + 2)), evaluated by the modified Lentz method.
double incomplete_beta_fraction(double x, double a, double b) {
  constexpr double tiny = 1e-300;
  constexpr double tolerance = 1e-15;
  auto guard = [](double value) { return std::abs(value) < tiny ? tiny : value; };
  double c = 1.0;
  double d = 1.0 / guard(1.0 - (a + b) * x / (a + 1.0));
  double fraction = d;
  for (int m = 1; m <= 10000; ++m) {
    const double md = m;
    // Even term d_2m = m(b - m)x / ((a + 2m - 1)(a + 2m)).
    double term = md * (b - md) * x / ((a + 2 * md - 1) * (a + 2 * md));
    d = 1.0 / guard(1.0 + term * d);
    c = guard(1.0 + term / c);
    fraction *= d * c;
    // Odd term d_2m+1 = -(a + m)(a + b + m)x / ((a + 2m)(a + 2m + 1)).
    term = -(a + md) * (a + b + md) * x / ((a + 2 * md) * (a + 2 * md + 1));
    d = 1.0 / guard(1.0 + term * d);
    c = guard(1.0 + term / c);
    const double change = d * c;
    fraction *= change;
    if (std::abs(change - 1.0) < tolerance) return fraction;
  }
  throw std::runtime_error("regularized_incomplete_beta: continued fraction did not converge");
}

std::string short_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

// Area of the part of a disc (centre height cy, radius r) below the line y.
double disc_area_below(double y, double cy, double r) {
  if (y <= cy - r) return 0.0;
  if (y >= cy + r) return std::numbers::pi * r * r;
  const double h = y - (cy - r);  // height of the segment below the line
  const double segment = r * r * std::acos((r - h) / r) - (r - h) * std::sqrt(2 * r * h - h * h);
  return segment;
}

}  // namespace

double regularized_incomplete_beta(double x, double a, double b) {
  if (!(a > 0) || !(b > 0)) throw std::invalid_argument("incomplete beta: a and b must be > 0");
  if (x <= 0) return 0.0;
  if (x >= 1) return 1.0;
  const double log_front =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  const double front = std::exp(log_front);
  if (x < (a + 1.0) / (a + b + 2.0)) return front * incomplete_beta_fraction(x, a, b) / a;
  // Symmetry I_x(a, b) = 1 - I_(1-x)(b, a) keeps the fraction in its fast range.
  return 1.0 - front * incomplete_beta_fraction(1.0 - x, b, a) / b;
}

double inverse_regularized_incomplete_beta(double p, double a, double b) {
  if (p <= 0) return 0.0;
  if (p >= 1) return 1.0;
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 200 && hi - lo > 4 * std::numeric_limits<double>::epsilon(); ++k) {
    const double mid = 0.5 * (lo + hi);
    if (regularized_incomplete_beta(mid, a, b) < p) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

double BetaDiameterDistribution::area_cdf(double d) const {
  return regularized_incomplete_beta((d - d_min) / (d_max - d_min), a, b);
}

std::vector<double> sample_diameters(const BetaDiameterDistribution& distribution, int count,
                                     uint64_t seed) {
  const auto& dist = distribution;
  if (!(dist.d_min > 0) || !(dist.d_max > dist.d_min)) {
    throw std::invalid_argument("sample_diameters: need 0 < d_min < d_max");
  }
  if (count <= 0) return {};
  // Number distribution: the area density over d^2, tabulated as a cumulative
  // on a fine grid of u = (d - d_min)/(d_max - d_min).
  constexpr int kNodes = 4096;
  std::vector<double> number_cdf(kNodes + 1, 0.0);
  double previous_area_cdf = 0;
  for (int m = 1; m <= kNodes; ++m) {
    const double u = static_cast<double>(m) / kNodes;
    const double area_cdf = regularized_incomplete_beta(u, dist.a, dist.b);
    const double d_mid = dist.d_min + (u - 0.5 / kNodes) * (dist.d_max - dist.d_min);
    number_cdf[m] = number_cdf[m - 1] + (area_cdf - previous_area_cdf) / (d_mid * d_mid);
    previous_area_cdf = area_cdf;
  }
  for (double& value : number_cdf) value /= number_cdf[kNodes];
  // Stratified draws: one uniform draw in each of `count` equal slices of the
  // number cumulative. A small sample (a few hundred grains) then follows the
  // distribution closely, so that its total area, and so its column height,
  // does not wander by the sampling noise of its largest grains.
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<double> diameters(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    const double p = (k + uniform(rng)) / count;
    const auto upper = std::upper_bound(number_cdf.begin(), number_cdf.end(), p);
    const auto m = std::clamp<std::ptrdiff_t>(upper - number_cdf.begin(), 1, kNodes);
    const double lo = number_cdf[static_cast<std::size_t>(m - 1)];
    const double hi = number_cdf[static_cast<std::size_t>(m)];
    const double fraction = hi > lo ? (p - lo) / (hi - lo) : 0.0;
    const double u = (static_cast<double>(m - 1) + fraction) / kNodes;
    diameters[static_cast<std::size_t>(k)] =
        std::clamp(dist.d_min + u * (dist.d_max - dist.d_min), dist.d_min, dist.d_max);
  }
  // Random order, so that the grid placement mixes sizes.
  for (std::size_t k = diameters.size() - 1; k > 0; --k) {
    std::uniform_int_distribution<std::size_t> pick(0, k);
    std::swap(diameters[k], diameters[pick(rng)]);
  }
  return diameters;
}

double band_packing_fraction(const std::vector<SampleGrain>& grains, double x0, double x1,
                             double y0, double y1) {
  if (!(x1 > x0) || !(y1 > y0)) return 0.0;
  double area = 0;
  for (const SampleGrain& g : grains) {
    // Discs lie inside the column horizontally, so only the band's height cuts.
    if (g.x < x0 || g.x > x1) continue;
    area += disc_area_below(y1, g.y, g.r) - disc_area_below(y0, g.y, g.r);
  }
  return area / ((x1 - x0) * (y1 - y0));
}

void measure_sample(GrainSample& sample, double width, double d_max) {
  sample.width = width;
  double top = 0, area = 0;
  for (const SampleGrain& g : sample.grains) {
    top = std::max(top, g.y + g.r);
    area += std::numbers::pi * g.r * g.r;
  }
  sample.top = top;
  sample.bulk_packing_fraction = top > 0 ? area / (width * top) : 0.0;
  sample.packing_fraction =
      band_packing_fraction(sample.grains, 0.0, width, d_max, top - 2 * d_max);
  sample.height = sample.packing_fraction > 0 ? area / (width * sample.packing_fraction) : top;
}

GrainSample generate_sample(const ColumnSpecification& column, const CompactionSettings& settings) {
  if (column.count < 1 || !(column.width > 0)) {
    throw std::invalid_argument("generate_sample: need a positive count and width");
  }
  const BetaDiameterDistribution& dist = column.distribution;
  const std::vector<double> diameters = sample_diameters(dist, column.count, column.seed);
  const double width = column.width;

  // Dilute regular grid: cells a little larger than the largest grain.
  const double spacing = 1.05 * dist.d_max;
  const int columns = std::max(1, static_cast<int>(width / spacing));
  const int rows = (column.count + columns - 1) / columns;
  const double pitch_x = width / columns;
  std::mt19937_64 rng(column.seed ^ 0x9e3779b97f4a7c15ull);
  std::uniform_real_distribution<double> jitter(-0.02 * dist.d_max, 0.02 * dist.d_max);

  GrainEngineConfig config;
  config.gravity = settings.gravity;
  config.contact = settings.contact;
  config.max_dt_fraction = std::max(0.1, settings.dt_fraction);
  // Without grain friction, a spin picked up at a wall would never decay;
  // rotation plays no part in a frictionless packing, so it is locked.
  config.lock_rotation = true;
  DemEngine engine(config);
  double mean_mass = 0, mean_diameter = 0, total_weight = 0;
  for (int k = 0; k < column.count; ++k) {
    const double d = diameters[static_cast<std::size_t>(k)];
    const int row = k / columns, col = k % columns;
    const Disc disc{.radius = 0.5 * d,
                    .density = settings.density,
                    .x = (col + 0.5) * pitch_x + jitter(rng),
                    .y = (row + 0.5) * spacing};
    engine.add_disc(disc);
    mean_mass += disc_mass(disc) / column.count;
    mean_diameter += d / column.count;
    total_weight += disc_mass(disc) * settings.gravity;
  }
  const double grid_top = rows * spacing + dist.d_max;
  const double wall_top = grid_top + 4 * dist.d_max;
  engine.add_wall({0, 0, width, 0});
  engine.add_wall({0, 0, 0, wall_top});
  engine.add_wall({width, 0, width, wall_top});

  const double h = settings.dt_fraction * engine.critical_time_step();
  const double energy_scale = column.count * mean_mass * settings.gravity * mean_diameter;
  const int check_every = std::max(1, static_cast<int>(1e-3 / h));  // every 1 ms
  const int max_steps = static_cast<int>(settings.max_time / h);
  const int min_stage_steps = 20 * check_every;
  auto energy_ratio = [&]() { return engine.kinetic_energy() / energy_scale; };
  int total_steps = 0;
  // Runs until `done` holds at a 1 ms check (after at least 20 ms), or throws.
  auto run_stage = [&](const char* stage, auto&& per_step, auto&& done) {
    for (int step = 1; step <= max_steps; ++step) {
      engine.advance(h, 1);
      per_step();
      if (step >= min_stage_steps && step % check_every == 0 && done()) {
        total_steps += step;
        return;
      }
    }
    throw std::runtime_error(std::string("generate_sample: the column did not come to rest ") +
                             stage + " within " + std::to_string(settings.max_time) +
                             " s (mean kinetic energy per grain " + short_number(energy_ratio()) +
                             " m g d, threshold " + short_number(settings.rest_energy_ratio) + ")");
  };

  // 1. The dilute column falls onto the floor. It need not be still: the
  // plate comes next.
  run_stage(
      "falling under gravity", [] {},
      [&] { return energy_ratio() < 1e3 * settings.rest_energy_ratio; });

  // 2. The plate goes in just above the top grain and pushes down.
  double piston_y = 0;
  {
    const BodyStates states = engine.states();
    for (std::size_t i = 0; i < states.size(); ++i) {
      piston_y = std::max(piston_y, states.y[i] + states.radius[i]);
    }
    piston_y += 0.25 * dist.d_min;
  }
  const double overhang = dist.d_max;
  const int piston = engine.add_wall({-overhang, piston_y, width + overhang, piston_y});
  const double target_force = settings.piston_pressure_factor * total_weight;
  // Massless viscous plate: speed = (contact force - target)/damper, the
  // damper chosen so that an unloaded plate moves at the capped speed. The
  // plate's speed is kept out of the contact damping (the wall is moved with
  // zero velocity): fed back through the dashpots it would make this explicit
  // update unstable, and the plate moves quasi-statically anyway.
  const double damper = target_force / settings.piston_max_speed;
  double force = 0;
  run_stage(
      "under the plate",
      [&] {
        force = engine.wall_force(piston)[1];
        const double speed = std::clamp((force - target_force) / damper, -settings.piston_max_speed,
                                        settings.piston_max_speed);
        piston_y += speed * h;
        engine.move_wall(piston, {-overhang, piston_y, width + overhang, piston_y}, 0.0, 0.0);
      },
      [&] {
        return energy_ratio() < settings.rest_energy_ratio &&
               std::abs(force - target_force) < 0.02 * target_force;
      });

  // 3. The plate is removed and the column settles under its own weight.
  engine.remove_wall(piston);
  run_stage(
      "after the plate was removed", [] {},
      [&] { return energy_ratio() < settings.rest_energy_ratio; });
  const int steps = total_steps;

  GrainSample sample;
  const BodyStates states = engine.states();
  sample.grains.reserve(states.size());
  for (std::size_t i = 0; i < states.size(); ++i) {
    sample.grains.push_back({static_cast<int>(i), states.x[i], states.y[i], states.radius[i]});
  }
  measure_sample(sample, width, dist.d_max);
  sample.kinetic_energy_ratio = energy_ratio();
  sample.settle_time = steps * h;
  return sample;
}

void save_sample_csv(const std::string& path, const GrainSample& sample,
                     const std::string& comment) {
  std::string text;
  if (!comment.empty()) {
    std::istringstream lines(comment);
    for (std::string line; std::getline(lines, line);) text += "# " + line + "\n";
  }
  text += "# packing_fraction=";
  io::append_number(text, sample.packing_fraction);
  text += " bulk_packing_fraction=";
  io::append_number(text, sample.bulk_packing_fraction);
  text += " width_m=";
  io::append_number(text, sample.width);
  text += " height_m=";
  io::append_number(text, sample.height);
  text += " top_m=";
  io::append_number(text, sample.top);
  text += " count=" + std::to_string(sample.grains.size()) + "\n";
  text += "id,x,y,r\n";
  for (const SampleGrain& g : sample.grains) {
    text += std::to_string(g.id);
    for (double value : {g.x, g.y, g.r}) {
      text += ',';
      io::append_number(text, value);
    }
    text += '\n';
  }
  std::string error;
  if (!io::write_file_atomic(path, text, &error)) throw std::runtime_error(error);
}

std::vector<SampleGrain> load_sample_csv(const std::string& path) {
  std::vector<SampleGrain> grains;
  for (const GrainRecord& record : read_grain_file(path)) {
    grains.push_back({record.id, record.x, record.y, record.r});
  }
  return grains;
}

std::vector<SampleGrain> rough_bed_grains(const std::vector<double>& diameters, double x0,
                                          double x1) {
  std::vector<SampleGrain> bed;
  if (diameters.empty()) return bed;
  double x = x0;
  for (std::size_t k = 0;; ++k) {
    const double d = diameters[k % diameters.size()];
    if (x + d > x1) break;
    bed.push_back({static_cast<int>(bed.size()), x + 0.5 * d, 0.5 * d, 0.5 * d});
    x += d;
  }
  return bed;
}

}  // namespace cosim::grain
