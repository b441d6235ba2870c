#include "lammps_engine.h"

#include <lammps/library.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "dem_time_step.h"
#include "io/state_bytes.h"
#include "lammps_contact_mapping.h"

namespace cosim::grain {
namespace {

constexpr std::array<char, 4> kCheckpointMagic = {'L', 'M', 'P', '1'};

std::string number(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

void finalize_mpi_at_exit() {
  // On several ranks lammps_ranks.cpp finalizes, after releasing the others.
  if (lammps::world_size() > 1) return;
  static const bool registered = [] {
    std::atexit([] { lammps_mpi_finalize(); });
    return true;
  }();
  (void)registered;
}

// fix external's callback: forward to the engine.
void external_callback(void* self, int64_t /*step*/, int nlocal, int* ids, double** /*x*/,
                       double** f_external) {
  static_cast<LammpsEngine*>(self)->apply_loads(nlocal, ids, f_external);
}

bool finite(std::initializer_list<double> values) {
  return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

}  // namespace

LammpsEngine::LammpsEngine(const GrainEngineConfig& config) : config_(config) {
  const ContactParameters& c = config_.contact;
  if (!(c.k_n > 0) || !finite({c.k_n, c.alpha, c.beta, c.mu, c.k_t, c.mu_r})) {
    throw std::invalid_argument("lammps: contact.k_n must be positive and every parameter finite");
  }
  if (c.alpha != 0.0) (void)lammps::tsuji_damp_for_alpha(c.alpha);
  if (c.beta < 0 || c.mu < 0 || c.k_t < 0 || c.mu_r < 0) {
    throw std::invalid_argument("lammps: beta, mu, k_t and mu_r must be >= 0");
  }
  if (c.beta > 0 && c.alpha == 0.0) (void)lammps::tangential_damping_ratio(c, 1.0);
  if (lammps::broadcasting()) {
    io::StateWriter out;
    out.put(config_);
    lammps::broadcast(lammps::Operation::kCreate, out.take());
  }
}

LammpsEngine::~LammpsEngine() {
  lammps::broadcast(lammps::Operation::kDestroy, {});
  if (lmp_ != nullptr) lammps_close(lmp_);
}

void LammpsEngine::follow(lammps::Operation operation, const std::string& payload) {
  using lammps::Operation;
  io::StateReader in(payload, "lammps follower");
  switch (operation) {
    case Operation::kAddDisc:
      add_disc(in.get<Disc>());
      break;
    case Operation::kAddFixedDisc: {
      const auto x = in.get<double>(), y = in.get<double>(), r = in.get<double>();
      add_fixed_disc(x, y, r);
      break;
    }
    case Operation::kAddWall:
      add_wall(in.get<WallSegment>());
      break;
    case Operation::kRemoveWall:
      remove_wall(in.get<int>());
      break;
    case Operation::kAdvance: {
      const auto dt = in.get<double>();
      const auto substeps = in.get<int>();
      in.get(ext_fx_);
      in.get(ext_fy_);
      in.get(ext_torque_);
      advance(dt, substeps);
      break;
    }
    case Operation::kBuild:
      if (lmp_ == nullptr) build();
      break;
    case Operation::kRestore:
      restore_state(payload);
      break;
    default:
      break;
  }
}

int LammpsEngine::add_disc(const Disc& disc) {
  if (lmp_ != nullptr) throw std::logic_error("lammps: discs must be added before the first step");
  if (!(disc.radius > 0) || !(disc_mass(disc) > 0) ||
      !finite({disc.x, disc.y, disc.vx, disc.vy, disc.omega})) {
    throw std::invalid_argument("lammps: a disc needs a positive radius and mass, finite state");
  }
  if (lammps::broadcasting()) {
    io::StateWriter out;
    out.put(disc);
    lammps::broadcast(lammps::Operation::kAddDisc, out.take());
  }
  discs_.push_back(disc);
  ext_fx_.push_back(0);
  ext_fy_.push_back(0);
  ext_torque_.push_back(0);
  angle_.push_back(0);
  return static_cast<int>(discs_.size()) - 1;
}

int LammpsEngine::add_fixed_disc(double x, double y, double radius) {
  if (lmp_ != nullptr) {
    throw std::logic_error("lammps: fixed discs must be added before the first step");
  }
  if (!(radius > 0) || !finite({x, y})) {
    throw std::invalid_argument("lammps: a fixed disc needs a positive radius, finite position");
  }
  if (lammps::broadcasting()) {
    io::StateWriter out;
    out.put(x);
    out.put(y);
    out.put(radius);
    lammps::broadcast(lammps::Operation::kAddFixedDisc, out.take());
  }
  fixed_.push_back({x, y, radius});
  return static_cast<int>(fixed_.size()) - 1;
}

int LammpsEngine::add_wall(const WallSegment& wall) {
  if (!finite({wall.ax, wall.ay, wall.bx, wall.by}) ||
      std::hypot(wall.bx - wall.ax, wall.by - wall.ay) == 0.0) {
    throw std::invalid_argument("lammps: a wall needs two distinct finite end points");
  }
  if (lammps::broadcasting()) {
    io::StateWriter out;
    out.put(wall);
    lammps::broadcast(lammps::Operation::kAddWall, out.take());
  }
  walls_.push_back(wall);
  wall_active_.push_back(true);
  const std::size_t id = walls_.size() - 1;
  if (lmp_ != nullptr) {
    command(wall_fix(id));
    needs_setup_ = true;
  }
  return static_cast<int>(id);
}

void LammpsEngine::remove_wall(int wall_id) {
  if (wall_id < 0 || static_cast<std::size_t>(wall_id) >= walls_.size()) {
    throw std::out_of_range("lammps remove_wall: no wall " + std::to_string(wall_id));
  }
  const auto w = static_cast<std::size_t>(wall_id);
  if (!wall_active_[w]) return;
  if (lammps::broadcasting()) {
    io::StateWriter out;
    out.put(wall_id);
    lammps::broadcast(lammps::Operation::kRemoveWall, out.take());
  }
  wall_active_[w] = false;
  if (lmp_ != nullptr) {
    command("unfix wall" + std::to_string(w));
    needs_setup_ = true;
  }
}

void LammpsEngine::set_external_load(int body_id, double fx, double fy, double torque) {
  if (body_id < 0 || static_cast<std::size_t>(body_id) >= discs_.size()) {
    throw std::out_of_range("lammps set_external_load: no body " + std::to_string(body_id));
  }
  const auto i = static_cast<std::size_t>(body_id);
  ext_fx_[i] = fx;
  ext_fy_[i] = fy;
  ext_torque_[i] = torque;
}

void LammpsEngine::set_external_loads(const std::vector<double>& fx, const std::vector<double>& fy,
                                      const std::vector<double>& torque) {
  const std::size_t n = discs_.size();
  if (fx.size() != n || fy.size() != n || torque.size() != n) {
    throw std::invalid_argument("lammps set_external_loads: expected one entry per body");
  }
  ext_fx_ = fx;
  ext_fy_ = fy;
  ext_torque_ = torque;
}

void LammpsEngine::apply_loads(int nlocal, const int* ids, double** f_external) {
  auto** torque = static_cast<double**>(lammps_extract_atom(lmp_, "torque"));
  const auto n = static_cast<int>(discs_.size());
  for (int i = 0; i < nlocal; ++i) {
    const int id = ids[i] - 1;
    if (id < 0 || id >= n) {  // a fixed disc (not in the fix's group)
      f_external[i][0] = f_external[i][1] = f_external[i][2] = 0;
      continue;
    }
    const auto k = static_cast<std::size_t>(id);
    f_external[i][0] = ext_fx_[k];
    f_external[i][1] = ext_fy_[k];
    f_external[i][2] = 0;
    torque[i][2] += ext_torque_[k];
  }
}

void LammpsEngine::command(const std::string& line) const {
  commands_.push_back(line);
  lammps_command(lmp_, line.c_str());
}

double LammpsEngine::mean_disc_mass() const {
  if (discs_.empty()) return 0;
  double sum = 0;
  for (const Disc& d : discs_) sum += disc_mass(d);
  return sum / static_cast<double>(discs_.size());
}

std::string LammpsEngine::wall_fix(std::size_t w) const {
  // A plane through the segment, facing the discs' centroid (the side the
  // grains are on); the region is the half-space the normal points into.
  const WallSegment& s = walls_[w];
  const double tx = s.bx - s.ax, ty = s.by - s.ay;
  const double length = std::hypot(tx, ty);
  double nx = -ty / length, ny = tx / length;
  double cx = 0, cy = 0;
  for (const Disc& d : discs_) {
    cx += d.x;
    cy += d.y;
  }
  if (!discs_.empty()) {
    cx /= static_cast<double>(discs_.size());
    cy /= static_cast<double>(discs_.size());
  }
  if ((cx - s.ax) * nx + (cy - s.ay) * ny < 0) {
    nx = -nx;
    ny = -ny;
  }
  const ContactParameters& c = config_.contact;
  const std::string id = std::to_string(w);
  command("region plane" + id + " plane " + number(s.ax) + " " + number(s.ay) + " 0 " + number(nx) +
          " " + number(ny) + " 0");
  const double m = mean_disc_mass();
  std::string law = "hooke " + number(c.k_n) + " " +
                    number(c.alpha == 0.0 ? 0.0 : lammps::tsuji_damp_for_alpha(c.alpha));
  const double xgammat = lammps::tangential_damping_ratio(c, m);
  if (c.k_t > 0) {
    law += " tangential linear_history " + number(c.k_t) + " " + number(xgammat) + " " +
           number(c.wall_friction());
  } else {
    law += " tangential linear_nohistory " + number(xgammat) + " " + number(c.wall_friction());
  }
  law += c.alpha == 0.0 ? " damping velocity" : " damping tsuji";
  if (c.mu_r > 0 && !config_.lock_rotation) {
    double mean_radius = 0;
    for (const Disc& d : discs_) mean_radius += d.radius;
    if (!discs_.empty()) mean_radius /= static_cast<double>(discs_.size());
    // Against a wall R = r, I_r = I: the EPSD dashpot of the mean disc.
    double gamma = 0;
    if (c.rolling_model == RollingModel::kEpsd && mean_radius > 0) {
      const double k_r = lammps::rolling_stiffness(c) * mean_radius * mean_radius;
      const double inertia = 0.5 * m * mean_radius * mean_radius;
      gamma = 2.0 * c.rolling_damping * std::sqrt(inertia * k_r) / (mean_radius * mean_radius);
    }
    law += " rolling sds " + number(lammps::rolling_stiffness(c)) + " " + number(gamma) + " " +
           number(c.mu_r);
  }
  return "fix wall" + id + " mobile wall/gran/region granular " + law + " region plane" + id;
}

void LammpsEngine::build() const {
  finalize_mpi_at_exit();
  const char* args[] = {"cosim_lammps", "-log", "none", "-screen", "none", "-nocite"};
  lmp_ = lammps_open_no_mpi(6, const_cast<char**>(args), nullptr);
  if (lmp_ == nullptr) throw std::runtime_error("lammps: could not create an instance");

  // The box: every disc and fixed disc, with a margin; "m" lets it grow with
  // the grains (no atom is lost to a fixed box). Walls are planes, not atoms:
  // a long wall must not widen the box, whose bins cost in its area.
  double lo_x = std::numeric_limits<double>::max(), lo_y = lo_x;
  double hi_x = -lo_x, hi_y = -lo_x, r_max = 0;
  auto include = [&](double x, double y, double r) {
    lo_x = std::min(lo_x, x - r);
    lo_y = std::min(lo_y, y - r);
    hi_x = std::max(hi_x, x + r);
    hi_y = std::max(hi_y, y + r);
    r_max = std::max(r_max, r);
  };
  for (const Disc& d : discs_) include(d.x, d.y, d.radius);
  for (const FixedDisc& f : fixed_) include(f.x, f.y, f.r);
  const double margin = 4 * r_max;
  const ContactParameters& c = config_.contact;
  command("units si");
  command("dimension 2");
  command("boundary m m p");
  command("atom_style sphere");
  command("atom_modify map array");
  command("comm_modify vel yes");
  command("region box block " + number(lo_x - margin) + " " + number(hi_x + margin) + " " +
          number(lo_y - margin) + " " + number(hi_y + margin) + " " + number(-r_max) + " " +
          number(r_max));
  command("create_box 2 box");
  command("neighbor " + number(0.3 * r_max) + " bin");
  command("neigh_modify delay 0 every 1 check yes");
  command("thermo_modify lost ignore");
  command("thermo 0");

  const std::size_t n = discs_.size(), total = n + fixed_.size();
  std::vector<int> ids(total), types(total);
  std::vector<double> x(3 * total, 0.0), v(3 * total, 0.0), omega(3 * total, 0.0);
  std::vector<double> radius(total), mass(total);
  for (std::size_t i = 0; i < total; ++i) {
    ids[i] = static_cast<int>(i) + 1;
    if (i < n) {
      const Disc& d = discs_[i];
      types[i] = 1;
      x[3 * i] = d.x;
      x[3 * i + 1] = d.y;
      v[3 * i] = d.vx;
      v[3 * i + 1] = d.vy;
      omega[3 * i + 2] = config_.lock_rotation ? 0.0 : d.omega;
      radius[i] = d.radius;
      mass[i] = disc_mass(d);
    } else {
      const FixedDisc& f = fixed_[i - n];
      types[i] = 2;
      x[3 * i] = f.x;
      x[3 * i + 1] = f.y;
      radius[i] = f.r;
      mass[i] = disc_mass({.radius = f.r, .density = 1.0});  // frozen: never used
    }
  }
  const int created = lammps_create_atoms(lmp_, static_cast<int>(total), ids.data(), types.data(),
                                          x.data(), v.data(), nullptr, 1);
  if (created != static_cast<int>(total)) {
    throw std::runtime_error("lammps: created " + std::to_string(created) + " of " +
                             std::to_string(total) + " atoms");
  }
  lammps_scatter_atoms(lmp_, const_cast<char*>("radius"), 1, 1, radius.data());
  lammps_scatter_atoms(lmp_, const_cast<char*>("rmass"), 1, 1, mass.data());
  lammps_scatter_atoms(lmp_, const_cast<char*>("omega"), 1, 3, omega.data());

  command("group mobile type 1");
  command("group fixed type 2");
  // Pairs: the mean pair's tangential dashpot (m_eff = m/2).
  const double m = mean_disc_mass();
  std::string law = "hooke " + number(c.k_n) + " " +
                    number(c.alpha == 0.0 ? 0.0 : lammps::tsuji_damp_for_alpha(c.alpha));
  const double xgammat = lammps::tangential_damping_ratio(c, 0.5 * m);
  if (c.k_t > 0) {
    law +=
        " tangential linear_history " + number(c.k_t) + " " + number(xgammat) + " " + number(c.mu);
  } else {
    law += " tangential linear_nohistory " + number(xgammat) + " " + number(c.mu);
  }
  law += c.alpha == 0.0 ? " damping velocity" : " damping tsuji";
  if (c.mu_r > 0 && !config_.lock_rotation) {
    double mean_radius = 0;
    for (const Disc& d : discs_) mean_radius += d.radius;
    mean_radius /= static_cast<double>(n);
    law += " rolling sds " + number(lammps::rolling_stiffness(c)) + " " +
           number(lammps::rolling_damping(c, m, mean_radius)) + " " + number(c.mu_r);
  }
  command("pair_style granular");
  command("pair_coeff * * " + law);
  command("fix freeze fixed freeze");
  command(config_.lock_rotation ? "fix integrate mobile nve"
                                : "fix integrate mobile nve/sphere disc");
  if (config_.gravity != 0.0) {
    command("fix gravity mobile gravity " + number(config_.gravity) + " vector 0 -1 0");
  }
  command("fix loads mobile external pf/callback 1 1");
  lammps_set_fix_external_callback(lmp_, "loads", &external_callback,
                                   const_cast<LammpsEngine*>(this));
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    if (wall_active_[w]) command(wall_fix(w));
  }
  command("fix plane all enforce2d");
  needs_setup_ = true;
  gather();
}

void LammpsEngine::gather() const {
  const std::size_t total = discs_.size() + fixed_.size();
  x3_.resize(3 * total);
  v3_.resize(3 * total);
  omega3_.resize(3 * total);
  f3_.resize(3 * total);
  lammps_gather_atoms(lmp_, const_cast<char*>("x"), 1, 3, x3_.data());
  lammps_gather_atoms(lmp_, const_cast<char*>("v"), 1, 3, v3_.data());
  lammps_gather_atoms(lmp_, const_cast<char*>("omega"), 1, 3, omega3_.data());
  lammps_gather_atoms(lmp_, const_cast<char*>("f"), 1, 3, f3_.data());
}

void LammpsEngine::advance(double dt, int substeps) {
  if (substeps < 1) throw std::invalid_argument("lammps advance: substeps must be >= 1");
  if (!(dt > 0)) throw std::invalid_argument("lammps advance: dt must be positive");
  const double h = dt / substeps;
  const double critical = critical_time_step();
  if (!dem::step_allowed(h, critical, config_.max_dt_fraction)) {
    throw std::invalid_argument("lammps advance: sub-step " + number(h) + " s is above " +
                                number(config_.max_dt_fraction) + " of the critical step " +
                                number(critical) + " s");
  }
  if (discs_.empty()) throw std::logic_error("lammps: no discs to step");
  if (lammps::broadcasting()) {
    io::StateWriter out;
    out.put(dt);
    out.put(substeps);
    out.put(ext_fx_);
    out.put(ext_fy_);
    out.put(ext_torque_);
    lammps::broadcast(lammps::Operation::kAdvance, out.take());
  }
  if (lmp_ == nullptr) build();
  if (h != last_h_) {
    command("timestep " + number(h));
    last_h_ = h;
  }
  const std::size_t n = discs_.size();
  std::vector<double> omega_before(n);
  for (std::size_t i = 0; i < n; ++i) omega_before[i] = omega3_[3 * i + 2];
  command("run " + std::to_string(substeps) + (needs_setup_ ? " pre yes" : " pre no") + " post no");
  needs_setup_ = false;
  const double natoms = lammps_get_natoms(lmp_);
  if (natoms != static_cast<double>(n + fixed_.size())) {
    throw std::runtime_error("lammps: " + number(static_cast<double>(n + fixed_.size()) - natoms) +
                             " grains left the domain");
  }
  gather();
  for (std::size_t i = 0; i < n; ++i) {
    const double omega_after = omega3_[3 * i + 2];
    if (!std::isfinite(x3_[3 * i]) || !std::isfinite(x3_[3 * i + 1]) ||
        !std::isfinite(omega_after)) {
      throw std::runtime_error("lammps: grain " + std::to_string(i) + " has a non-finite state");
    }
    angle_[i] += 0.5 * (omega_before[i] + omega_after) * dt;
  }
}

void LammpsEngine::ensure_built() const {
  if (lmp_ != nullptr) return;
  if (discs_.empty()) throw std::logic_error("lammps: no discs to step");
  lammps::broadcast(lammps::Operation::kBuild, {});
  build();
}

void LammpsEngine::read_states(BodyStates& states) const {
  ensure_built();
  const std::size_t n = discs_.size();
  states.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    states.id[i] = static_cast<int32_t>(i);
    states.x[i] = x3_[3 * i];
    states.y[i] = x3_[3 * i + 1];
    states.angle[i] = angle_[i];
    states.vx[i] = v3_[3 * i];
    states.vy[i] = v3_[3 * i + 1];
    states.omega[i] = omega3_[3 * i + 2];
    states.radius[i] = discs_[i].radius;
  }
}

std::vector<double> LammpsEngine::contact_force_magnitudes() const {
  // The net contact force per disc (total force less weight and load): LAMMPS
  // keeps no per-contact sum of magnitudes for an atom.
  const std::size_t n = discs_.size();
  std::vector<double> result(n, 0.0);
  if (lmp_ == nullptr) return result;
  for (std::size_t i = 0; i < n; ++i) {
    const double m = disc_mass(discs_[i]);
    const double fx = f3_[3 * i] - ext_fx_[i];
    const double fy = f3_[3 * i + 1] - ext_fy_[i] + m * config_.gravity;
    result[i] = std::hypot(fx, fy);
  }
  return result;
}

std::string LammpsEngine::save_state() const {
  ensure_built();
  io::StateWriter out;
  out.put(kCheckpointMagic);
  out.put(static_cast<double>(discs_.size()));
  out.put(static_cast<double>(walls_.size()));
  const std::size_t n = discs_.size();
  std::vector<double> bodies(3 * n * 3);
  out.put(std::vector<double>(x3_.begin(), x3_.begin() + static_cast<std::ptrdiff_t>(3 * n)));
  out.put(std::vector<double>(v3_.begin(), v3_.begin() + static_cast<std::ptrdiff_t>(3 * n)));
  out.put(
      std::vector<double>(omega3_.begin(), omega3_.begin() + static_cast<std::ptrdiff_t>(3 * n)));
  out.put(angle_);
  out.put(ext_fx_);
  out.put(ext_fy_);
  out.put(ext_torque_);
  for (const bool active : wall_active_) out.put(active ? 1.0 : 0.0);
  return out.take();
}

void LammpsEngine::restore_state(const std::string& bytes) {
  lammps::broadcast(lammps::Operation::kRestore, bytes);
  io::StateReader in(bytes, "lammps restore_state");
  if (in.get<std::array<char, 4>>() != kCheckpointMagic) in.fail("not a LAMMPS");
  if (static_cast<std::size_t>(in.get<double>()) != discs_.size() ||
      static_cast<std::size_t>(in.get<double>()) != walls_.size()) {
    throw std::invalid_argument(
        "lammps restore_state: the checkpoint was saved from a world with other bodies");
  }
  const std::size_t n = discs_.size();
  std::vector<double> x, v, omega, angle, fx, fy, torque;
  in.get(x);
  in.get(v);
  in.get(omega);
  in.get(angle);
  in.get(fx);
  in.get(fy);
  in.get(torque);
  for (const std::vector<double>* values : {&x, &v, &omega}) {
    if (values->size() != 3 * n) in.fail("inconsistent");
  }
  for (const std::vector<double>* values : {&angle, &fx, &fy, &torque}) {
    if (values->size() != n) in.fail("inconsistent");
  }
  std::vector<double> active(walls_.size());
  for (double& a : active) in.get(a);
  if (lmp_ == nullptr) build();  // rank 0 has broadcast the restore, which builds there too
  // Fixed discs keep their place: scatter the whole arrays with them.
  std::copy(x.begin(), x.end(), x3_.begin());
  std::copy(v.begin(), v.end(), v3_.begin());
  std::copy(omega.begin(), omega.end(), omega3_.begin());
  lammps_scatter_atoms(lmp_, const_cast<char*>("x"), 1, 3, x3_.data());
  lammps_scatter_atoms(lmp_, const_cast<char*>("v"), 1, 3, v3_.data());
  lammps_scatter_atoms(lmp_, const_cast<char*>("omega"), 1, 3, omega3_.data());
  angle_ = angle;
  ext_fx_ = fx;
  ext_fy_ = fy;
  ext_torque_ = torque;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    if (active[w] == 0.0 && wall_active_[w]) remove_wall(static_cast<int>(w));
  }
  needs_setup_ = true;
}

double LammpsEngine::critical_time_step() const {
  const ContactParameters& c = config_.contact;
  double lightest = 0;
  for (const Disc& d : discs_) {
    const double m = disc_mass(d);
    lightest = lightest == 0 ? m : std::min(lightest, m);
  }
  return dem::critical_time_step({.k_n = c.k_n,
                                  .k_t = c.k_t,
                                  .alpha = c.alpha,
                                  .mu_r = c.mu_r,
                                  .epsd_rolling = c.rolling_model == RollingModel::kEpsd,
                                  .lock_rotation = config_.lock_rotation,
                                  .lightest_mass = lightest,
                                  .discs = discs_.size()});
}

}  // namespace cosim::grain
