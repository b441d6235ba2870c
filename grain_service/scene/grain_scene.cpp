#include "grain_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <numeric>
#include <random>
#include <stdexcept>

#include "bad_input.h"
#include "box2d_time_step.h"
#include "dem_time_step.h"
#include "grain_file.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/number_format.h"
#include "io/vtk.h"
#include "sub_step_count.h"
#include "units.h"

namespace cosim::grain {

namespace {

// Packing fraction the compaction reaches (docs/grains.md: 0.823 to 0.830 for
// the five samples), used only to derive a grain count from a column size.
constexpr double kCompactedPackingFraction = 0.825;

std::string resolve(const std::string& scene_dir, const std::string& path) {
  if (path.empty() || path[0] == '/' || scene_dir.empty()) return path;
  return scene_dir + "/" + path;
}

GrainEngineConfig engine_config(const scene::Scene& scene) {
  const auto& grains = scene.grains();
  const auto& c = grains.contact();
  GrainEngineConfig config;
  config.gravity = scene_gravity(scene);
  config.contact.k_n = c.k_n();
  config.contact.alpha = c.alpha();
  config.contact.beta = c.beta();
  config.contact.mu = c.mu();
  config.contact.mu_wall = c.mu_wall() > 0 ? c.mu_wall() : -1.0;  // 0 means "same as mu"
  config.contact.k_t = c.k_t();
  config.contact.clamp_normal = c.clamp_normal();
  config.contact.mu_r = c.mu_r();
  config.contact.rolling_model =
      c.rolling_model() == scene::Contact::EPSD ? RollingModel::kEpsd : RollingModel::kConstant;
  if (c.has_rolling_damping()) config.contact.rolling_damping = c.rolling_damping();
  config.max_dt_fraction =
      grains.dem().has_max_dt_fraction() ? grains.dem().max_dt_fraction() : 0.1;
  return config;
}

// Union-find over grain indices.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) {
    std::iota(parent_.begin(), parent_.end(), std::size_t{0});
  }
  std::size_t find(std::size_t i) {
    while (parent_[i] != i) {
      parent_[i] = parent_[parent_[i]];
      i = parent_[i];
    }
    return i;
  }
  void join(std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<std::size_t> parent_;
};

}  // namespace

int GrainSetup::substeps_for(double coupling_dt) const {
  return substep_count(coupling_dt, step, fixed_substeps);
}

int derived_grain_count(const BetaDiameterDistribution& distribution, double width, double height) {
  // Mean disc area by number: (pi/4)/E_area[1/d^2], from the area cumulative.
  constexpr int kNodes = 2000;
  double inverse_square = 0, previous = 0;
  for (int m = 1; m <= kNodes; ++m) {
    const double u = static_cast<double>(m) / kNodes;
    const double cdf = regularized_incomplete_beta(u, distribution.a, distribution.b);
    const double d =
        distribution.d_min + (u - 0.5 / kNodes) * (distribution.d_max - distribution.d_min);
    inverse_square += (cdf - previous) / (d * d);
    previous = cdf;
  }
  const double mean_area = 0.25 * std::numbers::pi / inverse_square;
  return std::max(
      1, static_cast<int>(std::lround(kCompactedPackingFraction * width * height / mean_area)));
}

GrainSetup build_grain_setup(const scene::Scene& scene, const std::string& scene_dir) {
  if (!scene.has_grains())
    throw std::invalid_argument("build_grain_setup: the scene has no grains");
  const auto& grains = scene.grains();
  GrainSetup setup;
  setup.engine_name = grains.engine();
  setup.config = engine_config(scene);

  // The grains, in metres, before the engine (Box2D's scale needs their size).
  double x_offset = 0;
  BetaDiameterDistribution distribution;
  if (grains.has_sample()) {
    const auto& s = grains.sample();
    ColumnSpecification column;
    column.distribution = {
        .a = s.beta_a(), .b = s.beta_b(), .d_min = s.d_min(), .d_max = s.d_max()};
    column.width = s.column_width();
    column.count = s.count() > 0 ? s.count()
                                 : derived_grain_count(column.distribution, s.column_width(),
                                                       s.column_height());
    column.seed = s.seed();
    CompactionSettings compaction;
    compaction.density = grains.material().density();
    compaction.gravity = setup.config.gravity;
    compaction.contact.k_n = setup.config.contact.k_n;
    const GrainSample sample = generate_sample(column, compaction);
    distribution = column.distribution;
    setup.initial_grains = sample.grains;
    setup.packing_fraction = sample.packing_fraction;
    x_offset = s.x0();
  } else if (grains.has_grain_file()) {
    for (const GrainRecord& r : read_grain_file(resolve(scene_dir, grains.grain_file()))) {
      setup.initial_grains.push_back({r.id, r.x, r.y, r.r});
    }
    // Measured the way the sample generator measures its columns, so that a
    // generated sample saved to a file reports the same value.
    GrainSample measured;
    measured.grains = setup.initial_grains;
    double width = 0, d_max = 0;
    for (const SampleGrain& g : measured.grains) {
      width = std::max(width, g.x + g.r);
      d_max = std::max(d_max, 2 * g.r);
    }
    measure_sample(measured, width, d_max);
    setup.packing_fraction = measured.packing_fraction;
  } else {
    throw BadInput("grains: give either a sample to generate or a grain_file");
  }
  if (grains.has_rough_bed()) {
    const auto& bed = grains.rough_bed();
    const double x1 = bed.has_x1() ? bed.x1() : scene.domain().length();
    // Enough diameters to fill the bed with the smallest grains.
    std::vector<double> diameters;
    if (grains.has_sample()) {
      const int count = static_cast<int>(std::ceil((x1 - bed.x0()) / distribution.d_min)) + 1;
      diameters = sample_diameters(distribution, count, bed.seed());
    } else {
      // A grain file: its own diameters, in a seeded random order.
      for (const SampleGrain& g : setup.initial_grains) diameters.push_back(2 * g.r);
      std::mt19937_64 random(bed.seed());
      std::shuffle(diameters.begin(), diameters.end(), random);
    }
    setup.rough_bed = rough_bed_grains(diameters, bed.x0(), x1);
    for (const SampleGrain& g : setup.rough_bed) {
      setup.bed_height = std::max(setup.bed_height, g.y + g.r);
    }
  }
  double radius_sum = 0;
  for (SampleGrain& g : setup.initial_grains) {
    g.x += x_offset;
    radius_sum += g.r;
    setup.column_width = std::max(setup.column_width, g.x + g.r);
    setup.column_height = std::max(setup.column_height, g.y + g.r);
    g.y += setup.bed_height;
  }
  setup.mean_radius = radius_sum / static_cast<double>(setup.initial_grains.size());
  setup.config.box2d_reference_radius = setup.mean_radius;

  setup.engine = make_grain_engine(setup.engine_name, setup.config);
  GrainEngine& engine = *setup.engine;
  for (const SampleGrain& g : setup.initial_grains) {
    engine.add_disc({.radius = g.r, .density = grains.material().density(), .x = g.x, .y = g.y});
  }
  for (const SampleGrain& g : setup.rough_bed) engine.add_fixed_disc(g.x, g.y, g.r);
  const double length = scene.domain().length();
  const double height = scene.domain().height();
  setup.floor_wall = engine.add_wall({0, 0, length, 0});
  setup.left_wall = engine.add_wall({0, 0, 0, height});
  setup.right_wall = engine.add_wall({length, 0, length, height});
  setup.top_wall = engine.add_wall({0, height, length, height});
  if (grains.has_gate_x()) {
    setup.gate_x = grains.gate_x();
    setup.gate_wall = engine.add_wall({setup.gate_x, 0, setup.gate_x, height});
    setup.gate_release_time =
        (grains.has_gate_release_t() ? grains.gate_release_t() : 0.0) * reference_time(scene);
  }

  setup.critical_time_step = engine.critical_time_step();
  if (setup.engine_name == "box2d") {
    setup.step = box2d::run_step(setup.mean_radius, setup.config.gravity, setup.column_height);
  } else {
    setup.step = dem::run_step(setup.critical_time_step, setup.config.max_dt_fraction);
  }
  setup.fixed_substeps = scene.has_coupling() ? scene.coupling().substeps() : 0;
  return setup;
}

void release_gate(GrainSetup& setup) {
  if (setup.gate_wall < 0) return;
  setup.engine->remove_wall(setup.gate_wall);
  setup.gate_wall = -1;
}

DepositAnalysis analyse_deposit(const BodyStates& states, double initial_width, double tolerance) {
  const std::size_t n = states.size();
  DepositAnalysis result;
  result.in_pile.assign(n, 0);
  if (n == 0) return result;
  // Sweep in x: after sorting by left edge, a disc can only touch those whose
  // left edge lies within 2*r_max + tolerance of its own.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return states.x[a] - states.radius[a] < states.x[b] - states.radius[b];
  });
  DisjointSets sets(n + 1);  // index n stands for the left wall
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = order[k];
    if (states.x[i] - states.radius[i] < tolerance) sets.join(i, n);
    for (std::size_t l = k + 1; l < n; ++l) {
      const std::size_t j = order[l];
      if (states.x[j] - states.radius[j] > states.x[i] + states.radius[i] + tolerance) break;
      const double dx = states.x[j] - states.x[i];
      const double dy = states.y[j] - states.y[i];
      const double reach = states.radius[i] + states.radius[j] + tolerance;
      if (dx * dx + dy * dy < reach * reach) sets.join(i, j);
    }
  }
  const std::size_t wall_root = sets.find(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (sets.find(i) == wall_root) {
      result.in_pile[i] = 1;
      ++result.pile_count;
      result.front = std::max(result.front, states.x[i] + states.radius[i]);
      result.final_height = std::max(result.final_height, states.y[i] + states.radius[i]);
    }
  }
  result.outside_count = static_cast<int>(n) - result.pile_count;
  result.runout = result.front - initial_width;
  return result;
}

double front_position(const BodyStates& states, double tolerance) {
  return analyse_deposit(states, 0.0, tolerance).front;
}

double front_settling_time(const std::vector<double>& times, const std::vector<double>& fronts,
                           double runout) {
  if (times.empty() || times.size() != fronts.size()) {
    throw std::invalid_argument("front_settling_time: need one front per time, at least one");
  }
  const double limit = 0.01 * std::abs(runout);
  const double last = fronts.back();
  std::size_t k = fronts.size() - 1;
  while (k > 0 && std::abs(fronts[k - 1] - last) < limit) --k;
  return times[k];
}

bool write_deposit_profile_csv(const std::string& path, const BodyStates& states,
                               const DepositAnalysis& deposit, double bin, std::string* error) {
  io::CsvTable table({"x", "height"}, {"m", "m"});
  const int bins = std::max(1, static_cast<int>(std::ceil(deposit.front / bin)));
  std::vector<double> top(static_cast<std::size_t>(bins), 0.0);
  for (std::size_t i = 0; i < states.size(); ++i) {
    if (!deposit.in_pile[i]) continue;
    const double x = states.x[i], r = states.radius[i];
    const int first = std::max(0, static_cast<int>(std::floor((x - r) / bin - 0.5)));
    const int last = std::min(bins - 1, static_cast<int>(std::ceil((x + r) / bin - 0.5)));
    for (int b = first; b <= last; ++b) {
      const double xc = (b + 0.5) * bin;
      const double dx = xc - x;
      if (std::abs(dx) > r) continue;
      auto& t = top[static_cast<std::size_t>(b)];
      t = std::max(t, states.y[i] + std::sqrt(r * r - dx * dx));
    }
  }
  for (int b = 0; b < bins; ++b) table.add_row({(b + 0.5) * bin, top[static_cast<std::size_t>(b)]});
  return table.write(path, error);
}

bool write_grain_vtp(const std::string& path, const BodyStates& states,
                     const std::vector<double>& contact_force, const io::VtkFrameStamp& stamp,
                     std::string* error) {
  io::VtkPolyData data(states.x, states.y);
  auto& points = data.point_data();
  points.add_scalars("radius", states.radius);
  points.add_vectors("velocity", states.vx, states.vy);
  points.add_scalars("angular_velocity", states.omega);
  points.add_scalars("angle", states.angle);
  if (contact_force.size() == states.size()) {
    points.add_scalars("contact_force", contact_force);
  } else {
    const std::vector<double> zeros(states.size(), 0.0);
    points.add_scalars("contact_force", zeros);
  }
  points.add_scalars("id", states.id);
  io::add_frame_stamp(data.field_data(), stamp,
                      {"radius=m", "velocity=m/s", "angular_velocity=rad/s", "angle=rad",
                       "contact_force=N/m", "id=1"});
  return data.write(path, io::VtkEncoding::kZlibBinary, error);
}

namespace {
const std::vector<std::string> kFrameColumns = {"step",  "t",  "T",  "id",    "x",     "y",
                                                "angle", "vx", "vy", "omega", "radius"};
const std::vector<std::string> kFrameUnits = {"1",   "s",   "1",   "1",     "m", "m",
                                              "rad", "m/s", "m/s", "rad/s", "m"};
}  // namespace

bool append_grain_frame_csv(const std::string& path, const BodyStates& states,
                            const io::VtkFrameStamp& stamp, std::string* error) {
  std::error_code ec;
  const bool fresh =
      !std::filesystem::exists(path, ec) || std::filesystem::file_size(path, ec) == 0;
  std::string text;
  if (fresh) {
    text = io::csv_units_line(kFrameColumns, kFrameUnits);
    for (std::size_t c = 0; c < kFrameColumns.size(); ++c) {
      if (c) text += ',';
      text += kFrameColumns[c];
    }
    text += '\n';
  }
  for (std::size_t i = 0; i < states.size(); ++i) {
    io::append_number(text, stamp.step);
    for (const double v :
         {stamp.time_s, stamp.time_nondimensional, static_cast<double>(states.id[i]), states.x[i],
          states.y[i], states.angle[i], states.vx[i], states.vy[i], states.omega[i],
          states.radius[i]}) {
      text += ',';
      io::append_number(text, v);
    }
    text += '\n';
  }
  std::ofstream out(path, std::ios::app | std::ios::binary);
  out << text;
  out.flush();
  if (!out) {
    if (error) *error = path + ": cannot append the grain frame";
    return false;
  }
  return true;
}

bool cut_grain_frames_csv(const std::string& path, int64_t last_step, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return true;
  std::string kept, line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const bool row = line[0] >= '0' && line[0] <= '9';
    if (row && std::strtoll(line.c_str(), nullptr, 10) > last_step) continue;
    kept += line;
    kept += '\n';
  }
  in.close();
  return io::write_file_atomic(path, kept, error);
}

bool write_final_state_csv(const std::string& path, const BodyStates& states, std::string* error) {
  io::CsvTable table({"id", "x", "y", "r", "vx", "vy", "omega"},
                     {"1", "m", "m", "m", "m/s", "m/s", "rad/s"});
  for (std::size_t i = 0; i < states.size(); ++i) {
    table.add_row({static_cast<double>(states.id[i]), states.x[i], states.y[i], states.radius[i],
                   states.vx[i], states.vy[i], states.omega[i]});
  }
  return table.write(path, error);
}

}  // namespace cosim::grain
