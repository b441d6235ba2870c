#include "dem_engine.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "dem_time_step.h"

namespace cosim::grain {

namespace {

constexpr uint64_t pair_key(int32_t a, int32_t b) {
  return (static_cast<uint64_t>(static_cast<uint32_t>(a)) << 32) | static_cast<uint32_t>(b);
}

// Raw little-endian byte stream for checkpoints: doubles are copied bit for
// bit, which is what makes the restore bit-identical.
class ByteWriter {
 public:
  template <typename T>
  void put(const T& value) {
    const auto* p = reinterpret_cast<const char*>(&value);
    bytes_.append(p, sizeof(T));
  }
  template <typename T>
  void put_vector(const std::vector<T>& values) {
    put<uint64_t>(values.size());
    if (!values.empty()) {
      bytes_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
    }
  }
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

class ByteReader {
 public:
  explicit ByteReader(const std::string& bytes) : bytes_(bytes) {}
  template <typename T>
  T get() {
    T value;
    require(sizeof(T));
    std::memcpy(&value, bytes_.data() + offset_, sizeof(T));
    offset_ += sizeof(T);
    return value;
  }
  template <typename T>
  void get_vector(std::vector<T>& values) {
    const auto n = get<uint64_t>();
    require(n * sizeof(T));
    values.resize(n);
    if (n > 0) std::memcpy(values.data(), bytes_.data() + offset_, n * sizeof(T));
    offset_ += n * sizeof(T);
  }
  bool done() const { return offset_ == bytes_.size(); }

 private:
  void require(std::size_t n) const {
    if (offset_ + n > bytes_.size()) {
      throw std::invalid_argument("DEM restore_state: truncated checkpoint");
    }
  }
  const std::string& bytes_;
  std::size_t offset_ = 0;
};

constexpr uint32_t kCheckpointMagic = 0x324d4544;  // "DEM2"

// Constant rolling model: the torque is capped at what stops the pair's
// relative rotation in this many sub-steps (dem_engine.h).
constexpr double kRollingStopSteps = 8.0;

}  // namespace

DemEngine::DemEngine(const GrainEngineConfig& config) : config_(config) {
  const auto& c = config_.contact;
  if (!(c.k_n > 0)) throw std::invalid_argument("DEM: contact k_n must be positive");
  if (c.alpha < 0 || c.alpha >= 1) throw std::invalid_argument("DEM: alpha must be in [0, 1)");
  if (c.beta < 0 || c.mu < 0 || c.k_t < 0 || c.mu_r < 0 || c.rolling_damping < 0) {
    throw std::invalid_argument(
        "DEM: beta, mu, k_t, mu_r and rolling_damping must be non-negative");
  }
  if (!(config_.max_dt_fraction > 0)) {
    throw std::invalid_argument("DEM: max_dt_fraction must be positive");
  }
  mu_wall_ = c.wall_friction();
}

int DemEngine::add_disc(const Disc& disc) {
  if (!(disc.radius > 0)) throw std::invalid_argument("DEM add_disc: radius must be positive");
  const double mass = disc_mass(disc);
  if (!(mass > 0)) throw std::invalid_argument("DEM add_disc: mass or density must be positive");
  const double inertia = 0.5 * mass * disc.radius * disc.radius;
  x_.push_back(disc.x);
  y_.push_back(disc.y);
  angle_.push_back(0.0);
  vx_.push_back(disc.vx);
  vy_.push_back(disc.vy);
  omega_.push_back(config_.lock_rotation ? 0.0 : disc.omega);
  radius_.push_back(disc.radius);
  mass_.push_back(mass);
  inv_mass_.push_back(1.0 / mass);
  inv_inertia_.push_back(config_.lock_rotation ? 0.0 : 1.0 / inertia);
  for (auto* v : {&fx_, &fy_, &torque_, &ext_fx_, &ext_fy_, &ext_torque_}) {
    v->push_back(0.0);
  }
  x_at_build_.push_back(disc.x);
  y_at_build_.push_back(disc.y);
  max_radius_ = std::max(max_radius_, disc.radius);
  min_mass_ = min_mass_ == 0 ? mass : std::min(min_mass_, mass);
  neighbours_valid_ = false;
  forces_valid_ = false;
  return static_cast<int>(x_.size() - 1);
}

int DemEngine::add_wall(const WallSegment& wall) {
  const double length = std::hypot(wall.bx - wall.ax, wall.by - wall.ay);
  if (!(length > 0)) throw std::invalid_argument("DEM add_wall: segment has zero length");
  walls_.push_back(Wall{wall});
  neighbours_valid_ = false;
  forces_valid_ = false;
  return static_cast<int>(walls_.size() - 1);
}

int DemEngine::add_fixed_disc(double x, double y, double radius) {
  if (!(radius > 0)) throw std::invalid_argument("DEM add_fixed_disc: radius must be positive");
  fixed_x_.push_back(x);
  fixed_y_.push_back(y);
  fixed_r_.push_back(radius);
  fixed_max_radius_ = std::max(fixed_max_radius_, radius);
  fixed_order_.resize(fixed_x_.size());
  for (std::size_t k = 0; k < fixed_order_.size(); ++k) fixed_order_[k] = static_cast<int32_t>(k);
  std::stable_sort(fixed_order_.begin(), fixed_order_.end(), [&](int32_t a, int32_t b) {
    return fixed_x_[static_cast<std::size_t>(a)] < fixed_x_[static_cast<std::size_t>(b)];
  });
  neighbours_valid_ = false;
  forces_valid_ = false;
  return static_cast<int>(fixed_x_.size() - 1);
}

void DemEngine::remove_wall(int wall_id) {
  if (wall_id < 0 || wall_id >= static_cast<int>(walls_.size()) || !walls_[wall_id].active) {
    throw std::invalid_argument("DEM remove_wall: no such wall " + std::to_string(wall_id));
  }
  walls_[wall_id].active = false;
  neighbours_valid_ = false;
  forces_valid_ = false;
}

void DemEngine::move_wall(int wall_id, const WallSegment& wall, double vx, double vy) {
  if (wall_id < 0 || wall_id >= static_cast<int>(walls_.size()) || !walls_[wall_id].active) {
    throw std::invalid_argument("DEM move_wall: no such wall " + std::to_string(wall_id));
  }
  Wall& w = walls_[wall_id];
  const double moved = std::max(std::hypot(wall.ax - w.segment.ax, wall.ay - w.segment.ay),
                                std::hypot(wall.bx - w.segment.bx, wall.by - w.segment.by));
  w.moved_since_build += moved;
  w.segment = wall;
  w.vx = vx;
  w.vy = vy;
}

std::array<double, 2> DemEngine::wall_force(int wall_id) const {
  const Wall& w = walls_.at(static_cast<std::size_t>(wall_id));
  return {w.force_x, w.force_y};
}

void DemEngine::set_external_load(int body_id, double fx, double fy, double torque) {
  const auto i = static_cast<std::size_t>(body_id);
  ext_fx_.at(i) = fx;
  ext_fy_[i] = fy;
  ext_torque_[i] = torque;
}

void DemEngine::set_external_loads(const std::vector<double>& fx, const std::vector<double>& fy,
                                   const std::vector<double>& torque) {
  if (fx.size() != x_.size() || fy.size() != x_.size() || torque.size() != x_.size()) {
    throw std::invalid_argument("DEM set_external_loads: expected one entry per body");
  }
  ext_fx_ = fx;
  ext_fy_ = fy;
  ext_torque_ = torque;
}

double DemEngine::critical_time_step() const {
  if (x_.empty()) return 0.0;
  // The lightest pair of discs has the smallest reduced mass (m_min/2); a lone
  // disc against a wall has m_min.
  const double reduced = x_.size() >= 2 ? 0.5 * min_mass_ : min_mass_;
  // A tangential spring acts on a smaller effective mass when the discs can
  // roll (1/m_t = 1/m + r^2/I = 3/m for a disc), so it is as stiff as 3*k_t.
  const double tangential = config_.contact.k_t * (config_.lock_rotation ? 1.0 : 3.0);
  double stiffness = std::max(config_.contact.k_n, tangential);
  // EPSD rolling spring: k_r/I_r <= 4.5*mu_r^2*k_n*(1/m_i + 1/m_j) <= 9*mu_r^2*k_n/m_min
  // (R <= min(r_i, r_j), I = m r^2/2), which is a stiffness 4.5*mu_r^2*k_n on
  // the reduced mass m_min/2 used here.
  if (config_.contact.rolling_model == RollingModel::kEpsd && !config_.lock_rotation) {
    const double mu_r = config_.contact.mu_r;
    stiffness = std::max(stiffness, 4.5 * mu_r * mu_r * config_.contact.k_n);
  }
  return dem::spring_dashpot_critical_step(stiffness, reduced, config_.contact.alpha);
}

void DemEngine::check_step(double h) const {
  const double critical = critical_time_step();
  if (critical > 0 && h > config_.max_dt_fraction * critical) {
    std::ostringstream message;
    message << "DEM time step " << h << " s is above max_dt_fraction = " << config_.max_dt_fraction
            << " of the critical step " << critical << " s (it is " << h / critical
            << " of it); use more sub-steps or a softer contact (k_n)";
    throw std::invalid_argument(message.str());
  }
}

void DemEngine::advance(double dt, int substeps) {
  if (substeps < 1) throw std::invalid_argument("DEM advance: substeps must be >= 1");
  if (!(dt > 0)) throw std::invalid_argument("DEM advance: dt must be positive");
  const double h = dt / substeps;
  check_step(h);
  for (int s = 0; s < substeps; ++s) step(h);
}

bool DemEngine::needs_rebuild() const {
  if (!neighbours_valid_) return true;
  // max_displacement2_ is tracked by the drift in step().
  if (max_displacement2_ > 0.25 * skin_ * skin_) return true;
  for (const Wall& w : walls_) {
    if (w.active && w.moved_since_build > 0.5 * skin_) return true;
  }
  return false;
}

void DemEngine::rebuild_neighbours() {
  const std::size_t n = x_.size();
  skin_ = 0.3 * max_radius_;
  // Keep the old lists to carry the tangential history over.
  std::vector<uint64_t> old_key;
  std::vector<double> old_xi, old_roll;
  old_key.swap(pair_key_);
  old_xi.swap(pair_xi_);
  old_roll.swap(pair_roll_);

  pair_i_.clear();
  pair_j_.clear();
  if (n >= 2) {
    double xmin = x_[0], xmax = x_[0], ymin = y_[0], ymax = y_[0];
    for (std::size_t i = 1; i < n; ++i) {
      xmin = std::min(xmin, x_[i]);
      xmax = std::max(xmax, x_[i]);
      ymin = std::min(ymin, y_[i]);
      ymax = std::max(ymax, y_[i]);
    }
    double cell = 2.0 * max_radius_ + skin_;
    // A few far-flung discs must not blow the grid up: cap the cell count.
    const double max_cells = 4.0 * static_cast<double>(n) + 64.0;
    while (((xmax - xmin) / cell + 1.0) * ((ymax - ymin) / cell + 1.0) > max_cells) cell *= 1.5;
    const int nx = static_cast<int>((xmax - xmin) / cell) + 1;
    const int ny = static_cast<int>((ymax - ymin) / cell) + 1;
    const std::size_t cells = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
    cell_start_.assign(cells + 1, 0);
    cell_of_.resize(n);
    cell_order_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const int cx = std::min(nx - 1, static_cast<int>((x_[i] - xmin) / cell));
      const int cy = std::min(ny - 1, static_cast<int>((y_[i] - ymin) / cell));
      cell_of_[i] = cy * nx + cx;
      ++cell_start_[static_cast<std::size_t>(cell_of_[i]) + 1];
    }
    for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
    {
      std::vector<int32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
      for (std::size_t i = 0; i < n; ++i) {
        cell_order_[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of_[i])]++)] =
            static_cast<int32_t>(i);
      }
    }
    pair_key_.reserve(old_key.size() + n);
    for (std::size_t i = 0; i < n; ++i) {
      const int cx = cell_of_[i] % nx;
      const int cy = cell_of_[i] / nx;
      for (int oy = std::max(0, cy - 1); oy <= std::min(ny - 1, cy + 1); ++oy) {
        for (int ox = std::max(0, cx - 1); ox <= std::min(nx - 1, cx + 1); ++ox) {
          const std::size_t c = static_cast<std::size_t>(oy * nx + ox);
          for (int32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
            const auto j = static_cast<std::size_t>(cell_order_[static_cast<std::size_t>(k)]);
            if (j <= i) continue;
            const double dx = x_[j] - x_[i];
            const double dy = y_[j] - y_[i];
            const double reach = radius_[i] + radius_[j] + skin_;
            if (dx * dx + dy * dy < reach * reach) {
              pair_key_.push_back(pair_key(static_cast<int32_t>(i), static_cast<int32_t>(j)));
            }
          }
        }
      }
    }
    std::sort(pair_key_.begin(), pair_key_.end());
  }
  pair_xi_.assign(pair_key_.size(), 0.0);
  pair_roll_.assign(pair_key_.size(), 0.0);
  pair_i_.resize(pair_key_.size());
  pair_j_.resize(pair_key_.size());
  pair_dashpot_.resize(pair_key_.size());
  pair_normal_.assign(pair_key_.size(), 0.0);
  pair_tangential_.assign(pair_key_.size(), 0.0);
  const double damping = 2.0 * config_.contact.alpha * std::sqrt(config_.contact.k_n);
  for (std::size_t p = 0, q = 0; p < pair_key_.size(); ++p) {
    pair_i_[p] = static_cast<int32_t>(pair_key_[p] >> 32);
    pair_j_[p] = static_cast<int32_t>(pair_key_[p] & 0xffffffffu);
    const double mi = mass_[static_cast<std::size_t>(pair_i_[p])];
    const double mj = mass_[static_cast<std::size_t>(pair_j_[p])];
    pair_dashpot_[p] = damping * std::sqrt(mi * mj / (mi + mj));
    while (q < old_key.size() && old_key[q] < pair_key_[p]) ++q;
    if (q < old_key.size() && old_key[q] == pair_key_[p]) {
      pair_xi_[p] = old_xi[q];
      pair_roll_[p] = old_roll[q];
    }
  }

  // Disc-wall candidates.
  std::vector<uint64_t> old_wall_key;
  std::vector<double> old_wall_xi, old_wall_roll;
  old_wall_key.swap(wall_key_);
  old_wall_xi.swap(wall_xi_);
  old_wall_roll.swap(wall_roll_);
  wall_disc_.clear();
  wall_index_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      const Wall& wall = walls_[w];
      if (!wall.active) continue;
      const WallSegment& s = wall.segment;
      const double ex = s.bx - s.ax, ey = s.by - s.ay;
      double t = ((x_[i] - s.ax) * ex + (y_[i] - s.ay) * ey) / (ex * ex + ey * ey);
      t = std::clamp(t, 0.0, 1.0);
      const double dx = x_[i] - (s.ax + t * ex);
      const double dy = y_[i] - (s.ay + t * ey);
      const double reach = radius_[i] + skin_;
      if (dx * dx + dy * dy < reach * reach) {
        wall_key_.push_back(pair_key(static_cast<int32_t>(i), static_cast<int32_t>(w)));
      }
    }
  }
  wall_xi_.assign(wall_key_.size(), 0.0);
  wall_roll_.assign(wall_key_.size(), 0.0);
  wall_disc_.resize(wall_key_.size());
  wall_index_.resize(wall_key_.size());
  wall_dashpot_.resize(wall_key_.size());
  wall_normal_.assign(wall_key_.size(), 0.0);
  wall_tangential_.assign(wall_key_.size(), 0.0);
  for (std::size_t p = 0, q = 0; p < wall_key_.size(); ++p) {
    wall_disc_[p] = static_cast<int32_t>(wall_key_[p] >> 32);
    wall_index_[p] = static_cast<int32_t>(wall_key_[p] & 0xffffffffu);
    wall_dashpot_[p] = damping * std::sqrt(mass_[static_cast<std::size_t>(wall_disc_[p])]);
    while (q < old_wall_key.size() && old_wall_key[q] < wall_key_[p]) ++q;
    if (q < old_wall_key.size() && old_wall_key[q] == wall_key_[p]) {
      wall_xi_[p] = old_wall_xi[q];
      wall_roll_[p] = old_wall_roll[q];
    }
  }

  // Disc-fixed-disc candidates: the fixed discs sorted by x, a window in x
  // per disc, then the distance.
  std::vector<uint64_t> old_fixed_key;
  std::vector<double> old_fixed_xi, old_fixed_roll;
  old_fixed_key.swap(fixed_key_);
  old_fixed_xi.swap(fixed_xi_);
  old_fixed_roll.swap(fixed_roll_);
  if (!fixed_x_.empty()) {
    for (std::size_t i = 0; i < n; ++i) {
      const double reach_x = radius_[i] + fixed_max_radius_ + skin_;
      auto first = std::lower_bound(
          fixed_order_.begin(), fixed_order_.end(), x_[i] - reach_x,
          [&](int32_t k, double value) { return fixed_x_[static_cast<std::size_t>(k)] < value; });
      for (auto it = first; it != fixed_order_.end(); ++it) {
        const auto k = static_cast<std::size_t>(*it);
        if (fixed_x_[k] > x_[i] + reach_x) break;
        const double dx = x_[i] - fixed_x_[k];
        const double dy = y_[i] - fixed_y_[k];
        const double reach = radius_[i] + fixed_r_[k] + skin_;
        if (dx * dx + dy * dy < reach * reach) {
          fixed_key_.push_back(pair_key(static_cast<int32_t>(i), static_cast<int32_t>(k)));
        }
      }
    }
    std::sort(fixed_key_.begin(), fixed_key_.end());
  }
  fixed_xi_.assign(fixed_key_.size(), 0.0);
  fixed_roll_.assign(fixed_key_.size(), 0.0);
  fixed_disc_.resize(fixed_key_.size());
  fixed_index_.resize(fixed_key_.size());
  fixed_dashpot_.resize(fixed_key_.size());
  fixed_normal_.assign(fixed_key_.size(), 0.0);
  fixed_tangential_.assign(fixed_key_.size(), 0.0);
  for (std::size_t p = 0, q = 0; p < fixed_key_.size(); ++p) {
    fixed_disc_[p] = static_cast<int32_t>(fixed_key_[p] >> 32);
    fixed_index_[p] = static_cast<int32_t>(fixed_key_[p] & 0xffffffffu);
    fixed_dashpot_[p] = damping * std::sqrt(mass_[static_cast<std::size_t>(fixed_disc_[p])]);
    while (q < old_fixed_key.size() && old_fixed_key[q] < fixed_key_[p]) ++q;
    if (q < old_fixed_key.size() && old_fixed_key[q] == fixed_key_[p]) {
      fixed_xi_[p] = old_fixed_xi[q];
      fixed_roll_[p] = old_fixed_roll[q];
    }
  }

  x_at_build_ = x_;
  y_at_build_ = y_;
  max_displacement2_ = 0;
  for (Wall& w : walls_) w.moved_since_build = 0;
  neighbours_valid_ = true;
}

void DemEngine::reset_forces() {
  const std::size_t n = x_.size();
  const double g = config_.gravity;
  for (std::size_t i = 0; i < n; ++i) {
    fx_[i] = ext_fx_[i];
    fy_[i] = ext_fy_[i] - mass_[i] * g;
    torque_[i] = ext_torque_[i];
  }
}

void DemEngine::compute_forces(double h) {
  if (needs_rebuild()) rebuild_neighbours();
  const ContactParameters& c = config_.contact;
  const double k_n = c.k_n;
  const double k_t = c.k_t;
  const double beta = c.beta;
  const bool clamp = c.clamp_normal;
  const bool spring = k_t > 0;
  double max_overlap = 0;
  std::size_t contacts = 0;

  const double* __restrict px = x_.data();
  const double* __restrict py = y_.data();
  // Damping and friction see the velocities predicted at the end of the step
  // (v(n+1/2) + h/2*a(n)): the half-step velocities alone lag by h/2 and bias
  // the restitution by a few per cent at 100 steps per contact.
  const bool predicted = h > 0;
  const double* __restrict pvx = predicted ? vx_pred_.data() : vx_.data();
  const double* __restrict pvy = predicted ? vy_pred_.data() : vy_.data();
  const double* __restrict pw = predicted ? omega_pred_.data() : omega_.data();
  const double* __restrict pr = radius_.data();
  double* __restrict pfx = fx_.data();
  double* __restrict pfy = fy_.data();
  double* __restrict ptq = torque_.data();
  const double* __restrict pdash = pair_dashpot_.data();
  double* __restrict pnormal = pair_normal_.data();
  double* __restrict ptangential = pair_tangential_.data();

  // Shared by disc-disc and disc-wall contacts: normal and tangential force
  // from the gap, its rate, the tangential velocity and the spring history.
  // The dashpot constant is 2*alpha*sqrt(m*k_n), precomputed per pair.
  auto contact_forces = [&](double gap, double gap_rate, double v_t, double dashpot, double mu,
                            double& xi, double& normal, double& tangential) {
    normal = -k_n * gap - dashpot * gap_rate;
    if (clamp && normal < 0) normal = 0;
    const double cap = mu * std::max(normal, 0.0);
    if (spring) {
      xi += v_t * h;
      tangential = -k_t * xi - beta * v_t;
      if (std::abs(tangential) > cap) {
        tangential = std::copysign(cap, tangential);
        // Slip: the spring keeps only what the Coulomb cap allows.
        xi = -tangential / k_t;
      }
    } else {
      tangential = -std::copysign(std::min(beta * std::abs(v_t), cap), v_t);
    }
  };

  // Rolling-resistance torque on the first body of a contact (the second, if
  // any, gets the opposite), from the normal force, the rolling radius, the
  // relative rolling velocity, 1/I_r and the EPSD spring (dem_engine.h).
  const double mu_r = c.mu_r;
  const bool rolling = mu_r > 0 && !config_.lock_rotation;
  const bool epsd = c.rolling_model == RollingModel::kEpsd;
  const double rolling_spring = 2.25 * k_n * mu_r * mu_r;  // k_r / R^2
  auto rolling_torque = [&](double normal, double radius, double omega_rel, double inverse_inertia,
                            double& roll_spring) {
    const double limit = mu_r * radius * std::max(normal, 0.0);
    if (epsd) {
      const double k_r = rolling_spring * radius * radius;
      roll_spring -= k_r * omega_rel * h;
      if (std::abs(roll_spring) >= limit) {
        roll_spring = std::copysign(limit, roll_spring);
        return roll_spring;
      }
      const double damping =
          inverse_inertia > 0 ? 2.0 * c.rolling_damping * std::sqrt(k_r / inverse_inertia) : 0.0;
      return roll_spring - damping * omega_rel;
    }
    if (omega_rel == 0.0) return 0.0;
    double magnitude = limit;
    if (h > 0 && inverse_inertia > 0) {
      magnitude = std::min(limit, std::abs(omega_rel) / (kRollingStopSteps * h * inverse_inertia));
    }
    return -std::copysign(magnitude, omega_rel);
  };
  const double* __restrict pinv_inertia = inv_inertia_.data();

  const std::size_t pairs = pair_i_.size();
  for (std::size_t p = 0; p < pairs; ++p) {
    const auto i = static_cast<std::size_t>(pair_i_[p]);
    const auto j = static_cast<std::size_t>(pair_j_[p]);
    const double dx = px[j] - px[i];
    const double dy = py[j] - py[i];
    const double reach = pr[i] + pr[j];
    const double d2 = dx * dx + dy * dy;
    if (d2 >= reach * reach) {
      pair_xi_[p] = 0.0;
      pair_roll_[p] = 0.0;
      pnormal[p] = 0.0;
      ptangential[p] = 0.0;
      continue;
    }
    const double d = std::sqrt(d2);
    const double nx = dx / d, ny = dy / d;  // from i to j
    const double gap = d - reach;
    // Contact-point velocity of j relative to i; tangent t = (-ny, nx).
    const double rvx = pvx[j] - pvx[i] + ny * (pw[j] * pr[j] + pw[i] * pr[i]);
    const double rvy = pvy[j] - pvy[i] - nx * (pw[j] * pr[j] + pw[i] * pr[i]);
    const double gap_rate = rvx * nx + rvy * ny;
    const double v_t = -rvx * ny + rvy * nx;
    double normal, tangential;
    contact_forces(gap, gap_rate, v_t, pdash[p], c.mu, pair_xi_[p], normal, tangential);
    pnormal[p] = normal;
    ptangential[p] = tangential;
    // Force on j: normal*n + tangential*t; i gets the opposite.
    const double fx = normal * nx - tangential * ny;
    const double fy = normal * ny + tangential * nx;
    pfx[j] += fx;
    pfy[j] += fy;
    pfx[i] -= fx;
    pfy[i] -= fy;
    ptq[i] -= pr[i] * tangential;
    ptq[j] -= pr[j] * tangential;
    if (rolling) {
      const double m = rolling_torque(normal, pr[i] * pr[j] / reach, pw[i] - pw[j],
                                      pinv_inertia[i] + pinv_inertia[j], pair_roll_[p]);
      ptq[i] += m;
      ptq[j] -= m;
    }
    max_overlap = std::max(max_overlap, -gap);
    ++contacts;
  }

  for (Wall& w : walls_) w.force_x = w.force_y = 0;
  const std::size_t wall_pairs = wall_disc_.size();
  for (std::size_t p = 0; p < wall_pairs; ++p) {
    const auto i = static_cast<std::size_t>(wall_disc_[p]);
    Wall& wall = walls_[static_cast<std::size_t>(wall_index_[p])];
    const WallSegment& s = wall.segment;
    const double ex = s.bx - s.ax, ey = s.by - s.ay;
    double t = ((px[i] - s.ax) * ex + (py[i] - s.ay) * ey) / (ex * ex + ey * ey);
    t = std::clamp(t, 0.0, 1.0);
    const double dx = px[i] - (s.ax + t * ex);
    const double dy = py[i] - (s.ay + t * ey);
    const double d2 = dx * dx + dy * dy;
    if (d2 >= pr[i] * pr[i] || d2 == 0.0) {
      wall_xi_[p] = 0.0;
      wall_roll_[p] = 0.0;
      wall_normal_[p] = 0.0;
      wall_tangential_[p] = 0.0;
      continue;
    }
    const double d = std::sqrt(d2);
    const double nx = dx / d, ny = dy / d;  // from the wall to the disc
    const double gap = d - pr[i];
    // Velocity of the disc's contact point (at -r*n) relative to the wall.
    const double rvx = pvx[i] - wall.vx + ny * pw[i] * pr[i];
    const double rvy = pvy[i] - wall.vy - nx * pw[i] * pr[i];
    const double gap_rate = rvx * nx + rvy * ny;
    const double v_t = -rvx * ny + rvy * nx;
    double normal, tangential;
    contact_forces(gap, gap_rate, v_t, wall_dashpot_[p], mu_wall_, wall_xi_[p], normal, tangential);
    wall_normal_[p] = normal;
    wall_tangential_[p] = tangential;
    const double fx = normal * nx - tangential * ny;
    const double fy = normal * ny + tangential * nx;
    pfx[i] += fx;
    pfy[i] += fy;
    ptq[i] -= pr[i] * tangential;
    if (rolling) {
      ptq[i] += rolling_torque(normal, pr[i], pw[i], pinv_inertia[i], wall_roll_[p]);
    }
    wall.force_x -= fx;
    wall.force_y -= fy;
    max_overlap = std::max(max_overlap, -gap);
  }

  const std::size_t fixed_pairs = fixed_disc_.size();
  for (std::size_t p = 0; p < fixed_pairs; ++p) {
    const auto i = static_cast<std::size_t>(fixed_disc_[p]);
    const auto k = static_cast<std::size_t>(fixed_index_[p]);
    const double dx = px[i] - fixed_x_[k];
    const double dy = py[i] - fixed_y_[k];
    const double reach = pr[i] + fixed_r_[k];
    const double d2 = dx * dx + dy * dy;
    if (d2 >= reach * reach || d2 == 0.0) {
      fixed_xi_[p] = 0.0;
      fixed_roll_[p] = 0.0;
      fixed_normal_[p] = 0.0;
      fixed_tangential_[p] = 0.0;
      continue;
    }
    const double d = std::sqrt(d2);
    const double nx = dx / d, ny = dy / d;  // from the fixed disc to the disc
    const double gap = d - reach;
    // Velocity of the disc's contact point (at -r*n); the fixed disc is still.
    const double rvx = pvx[i] + ny * pw[i] * pr[i];
    const double rvy = pvy[i] - nx * pw[i] * pr[i];
    const double gap_rate = rvx * nx + rvy * ny;
    const double v_t = -rvx * ny + rvy * nx;
    double normal, tangential;
    contact_forces(gap, gap_rate, v_t, fixed_dashpot_[p], c.mu, fixed_xi_[p], normal, tangential);
    fixed_normal_[p] = normal;
    fixed_tangential_[p] = tangential;
    pfx[i] += normal * nx - tangential * ny;
    pfy[i] += normal * ny + tangential * nx;
    ptq[i] -= pr[i] * tangential;
    if (rolling) {
      ptq[i] += rolling_torque(normal, pr[i] * fixed_r_[k] / reach, pw[i], pinv_inertia[i],
                               fixed_roll_[p]);
    }
    max_overlap = std::max(max_overlap, -gap);
  }
  max_overlap_ = max_overlap;
  active_contacts_ = contacts;
  forces_valid_ = true;
}

void DemEngine::step(double h) {
  const std::size_t n = x_.size();
  // The first step (or one after a wall change) needs the forces at the
  // start; h = 0 so that the tangential springs are not stretched twice.
  if (!forces_valid_) {
    reset_forces();
    compute_forces(0.0);
  }
  const double half = 0.5 * h;
  const double g = config_.gravity;
  vx_pred_.resize(n);
  vy_pred_.resize(n);
  omega_pred_.resize(n);
  double max_displacement2 = max_displacement2_;
  // Kick, drift, predict the end-of-step velocity, and start the next force
  // sum from the external load and weight, in one pass over the bodies.
  for (std::size_t i = 0; i < n; ++i) {
    const double ax = fx_[i] * inv_mass_[i];
    const double ay = fy_[i] * inv_mass_[i];
    const double aw = torque_[i] * inv_inertia_[i];
    vx_[i] += half * ax;
    vy_[i] += half * ay;
    omega_[i] += half * aw;
    x_[i] += h * vx_[i];
    y_[i] += h * vy_[i];
    angle_[i] += h * omega_[i];
    vx_pred_[i] = vx_[i] + half * ax;
    vy_pred_[i] = vy_[i] + half * ay;
    omega_pred_[i] = omega_[i] + half * aw;
    const double dx = x_[i] - x_at_build_[i];
    const double dy = y_[i] - y_at_build_[i];
    max_displacement2 = std::max(max_displacement2, dx * dx + dy * dy);
    fx_[i] = ext_fx_[i];
    fy_[i] = ext_fy_[i] - mass_[i] * g;
    torque_[i] = ext_torque_[i];
  }
  max_displacement2_ = max_displacement2;
  compute_forces(h);
  for (std::size_t i = 0; i < n; ++i) {
    vx_[i] += half * fx_[i] * inv_mass_[i];
    vy_[i] += half * fy_[i] * inv_mass_[i];
    omega_[i] += half * torque_[i] * inv_inertia_[i];
  }
  ++step_count_;
}

void DemEngine::read_states(BodyStates& states) const {
  const std::size_t n = x_.size();
  states.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    states.id[i] = static_cast<int32_t>(i);
    states.x[i] = x_[i];
    states.y[i] = y_[i];
    states.angle[i] = angle_[i];
    states.vx[i] = vx_[i];
    states.vy[i] = vy_[i];
    states.omega[i] = omega_[i];
    states.radius[i] = radius_[i];
  }
}

std::vector<double> DemEngine::contact_force_magnitudes() const {
  std::vector<double> magnitude(x_.size(), 0.0);
  for (std::size_t p = 0; p < pair_i_.size(); ++p) {
    const double f = std::hypot(pair_normal_[p], pair_tangential_[p]);
    magnitude[static_cast<std::size_t>(pair_i_[p])] += f;
    magnitude[static_cast<std::size_t>(pair_j_[p])] += f;
  }
  for (std::size_t p = 0; p < wall_disc_.size(); ++p) {
    magnitude[static_cast<std::size_t>(wall_disc_[p])] +=
        std::hypot(wall_normal_[p], wall_tangential_[p]);
  }
  for (std::size_t p = 0; p < fixed_disc_.size(); ++p) {
    magnitude[static_cast<std::size_t>(fixed_disc_[p])] +=
        std::hypot(fixed_normal_[p], fixed_tangential_[p]);
  }
  return magnitude;
}

double DemEngine::kinetic_energy() const {
  double energy = 0;
  for (std::size_t i = 0; i < x_.size(); ++i) {
    const double inertia = 0.5 * mass_[i] * radius_[i] * radius_[i];
    energy += 0.5 * mass_[i] * (vx_[i] * vx_[i] + vy_[i] * vy_[i]) +
              0.5 * inertia * omega_[i] * omega_[i];
  }
  return energy;
}

std::string DemEngine::save_state() const {
  ByteWriter out;
  out.put(kCheckpointMagic);
  out.put(step_count_);
  for (const auto* v : checkpointed_vectors(*this)) {
    out.put_vector(*v);
  }
  out.put<uint64_t>(walls_.size());
  // Field by field: the struct's padding bytes would make equal states
  // serialise differently.
  for (const Wall& w : walls_) {
    for (double value : {w.segment.ax, w.segment.ay, w.segment.bx, w.segment.by, w.vx, w.vy,
                         w.force_x, w.force_y, w.moved_since_build}) {
      out.put(value);
    }
    out.put(static_cast<uint8_t>(w.active));
  }
  out.put_vector(pair_key_);
  out.put_vector(pair_i_);
  out.put_vector(pair_j_);
  out.put_vector(pair_xi_);
  out.put_vector(wall_key_);
  out.put_vector(wall_disc_);
  out.put_vector(wall_index_);
  out.put_vector(wall_xi_);
  out.put_vector(fixed_order_);
  out.put_vector(fixed_key_);
  out.put_vector(fixed_disc_);
  out.put_vector(fixed_index_);
  out.put(fixed_max_radius_);
  out.put(skin_);
  out.put(max_radius_);
  out.put(min_mass_);
  out.put(static_cast<uint8_t>(neighbours_valid_));
  out.put(static_cast<uint8_t>(forces_valid_));
  out.put(max_overlap_);
  out.put(max_displacement2_);
  out.put<uint64_t>(active_contacts_);
  return out.take();
}

void DemEngine::restore_state(const std::string& bytes) {
  ByteReader in(bytes);
  if (in.get<uint32_t>() != kCheckpointMagic) {
    throw std::invalid_argument("DEM restore_state: not a DEM checkpoint");
  }
  step_count_ = in.get<int64_t>();
  for (auto* v : checkpointed_vectors(*this)) {
    in.get_vector(*v);
  }
  walls_.resize(in.get<uint64_t>());
  for (Wall& w : walls_) {
    for (double* value : {&w.segment.ax, &w.segment.ay, &w.segment.bx, &w.segment.by, &w.vx, &w.vy,
                          &w.force_x, &w.force_y, &w.moved_since_build}) {
      *value = in.get<double>();
    }
    w.active = in.get<uint8_t>() != 0;
  }
  in.get_vector(pair_key_);
  in.get_vector(pair_i_);
  in.get_vector(pair_j_);
  in.get_vector(pair_xi_);
  in.get_vector(wall_key_);
  in.get_vector(wall_disc_);
  in.get_vector(wall_index_);
  in.get_vector(wall_xi_);
  in.get_vector(fixed_order_);
  in.get_vector(fixed_key_);
  in.get_vector(fixed_disc_);
  in.get_vector(fixed_index_);
  fixed_max_radius_ = in.get<double>();
  skin_ = in.get<double>();
  max_radius_ = in.get<double>();
  min_mass_ = in.get<double>();
  neighbours_valid_ = in.get<uint8_t>() != 0;
  forces_valid_ = in.get<uint8_t>() != 0;
  max_overlap_ = in.get<double>();
  max_displacement2_ = in.get<double>();
  active_contacts_ = static_cast<std::size_t>(in.get<uint64_t>());
  if (!in.done()) throw std::invalid_argument("DEM restore_state: trailing bytes in checkpoint");
}

}  // namespace cosim::grain
