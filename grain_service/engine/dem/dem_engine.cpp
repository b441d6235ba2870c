#include "dem_engine.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "dem_time_step.h"
#include "io/state_bytes.h"

namespace cosim::grain {

namespace {

constexpr uint32_t kCheckpointMagic = 0x324d4544;  // "DEM2"

// A candidate contact's geometry: the unit normal (pointing to the body that
// takes +force), the gap (negative in contact) and the reach (the sum of the
// radii, or the disc's radius against a wall).
struct ContactGeometry {
  double nx, ny, gap, reach;
};

// The body arrays the force loop reads and adds to; velocities are the
// predicted end-of-step ones.
struct BodyArrays {
  const double* __restrict x;
  const double* __restrict y;
  const double* __restrict vx;
  const double* __restrict vy;
  const double* __restrict omega;
  const double* __restrict radius;
  const double* __restrict inverse_inertia;
  double* __restrict fx;
  double* __restrict fy;
  double* __restrict torque;
};

// Disc-disc contacts: first i < second j, the normal from i to j; j takes
// +force, i the opposite.
struct DiscDiscContacts {
  const BodyArrays& b;

  bool geometry(std::size_t i, std::size_t j, ContactGeometry& g) const {
    const double dx = b.x[j] - b.x[i];
    const double dy = b.y[j] - b.y[i];
    g.reach = b.radius[i] + b.radius[j];
    const double d2 = dx * dx + dy * dy;
    if (d2 >= g.reach * g.reach) return false;
    const double d = std::sqrt(d2);
    g.nx = dx / d;
    g.ny = dy / d;
    g.gap = d - g.reach;
    return true;
  }
  // Contact-point velocity of j relative to i; tangent t = (-ny, nx).
  void relative_velocity(std::size_t i, std::size_t j, const ContactGeometry& g, double& rvx,
                         double& rvy) const {
    const double spin = b.omega[j] * b.radius[j] + b.omega[i] * b.radius[i];
    rvx = b.vx[j] - b.vx[i] + g.ny * spin;
    rvy = b.vy[j] - b.vy[i] - g.nx * spin;
  }
  void apply(std::size_t i, std::size_t j, const ContactGeometry& g, double normal,
             double tangential) const {
    const double fx = normal * g.nx - tangential * g.ny;
    const double fy = normal * g.ny + tangential * g.nx;
    b.fx[j] += fx;
    b.fy[j] += fy;
    b.fx[i] -= fx;
    b.fy[i] -= fy;
    b.torque[i] -= b.radius[i] * tangential;
    b.torque[j] -= b.radius[j] * tangential;
  }
  void roll(std::size_t i, std::size_t j, const ContactGeometry& g, const dem::ContactLaw& law,
            double normal, double h, double& spring_torque) const {
    const double m =
        law.rolling_torque(normal, b.radius[i] * b.radius[j] / g.reach, b.omega[i] - b.omega[j],
                           b.inverse_inertia[i] + b.inverse_inertia[j], h, spring_torque);
    b.torque[i] += m;
    b.torque[j] -= m;
  }
};

// The geometry of a disc whose centre lies at (dx, dy) from an obstacle's
// nearest point; a centre on that point has no normal, hence no contact.
inline bool obstacle_geometry(double dx, double dy, double reach, ContactGeometry& g) {
  g.reach = reach;
  const double d2 = dx * dx + dy * dy;
  if (d2 >= reach * reach || d2 == 0.0) return false;
  const double d = std::sqrt(d2);
  g.nx = dx / d;
  g.ny = dy / d;
  g.gap = d - reach;
  return true;
}

// A wall segment as an obstacle: the normal from its closest point to the
// disc; the wall takes the opposite of the disc's force.
struct WallShape {
  dem::Wall* walls;

  bool geometry(const BodyArrays& b, std::size_t i, std::size_t k, ContactGeometry& g) const {
    const WallSegment& s = walls[k].segment;
    const double ex = s.bx - s.ax, ey = s.by - s.ay;
    double t = ((b.x[i] - s.ax) * ex + (b.y[i] - s.ay) * ey) / (ex * ex + ey * ey);
    t = std::clamp(t, 0.0, 1.0);
    const double dx = b.x[i] - (s.ax + t * ex);
    const double dy = b.y[i] - (s.ay + t * ey);
    return obstacle_geometry(dx, dy, b.radius[i], g);
  }
  double vx(std::size_t k) const { return walls[k].vx; }
  double vy(std::size_t k) const { return walls[k].vy; }
  double rolling_radius(const BodyArrays& b, std::size_t i, std::size_t,
                        const ContactGeometry&) const {
    return b.radius[i];
  }
  void take_force(std::size_t k, double fx, double fy) const {
    walls[k].force_x -= fx;
    walls[k].force_y -= fy;
  }
};

// A fixed disc as an obstacle: at rest, the normal from its centre to the disc.
struct FixedDiscShape {
  const double* x;
  const double* y;
  const double* r;

  bool geometry(const BodyArrays& b, std::size_t i, std::size_t k, ContactGeometry& g) const {
    const double dx = b.x[i] - x[k];
    const double dy = b.y[i] - y[k];
    return obstacle_geometry(dx, dy, b.radius[i] + r[k], g);
  }
  double vx(std::size_t) const { return 0.0; }
  double vy(std::size_t) const { return 0.0; }
  double rolling_radius(const BodyArrays& b, std::size_t i, std::size_t k,
                        const ContactGeometry& g) const {
    return b.radius[i] * r[k] / g.reach;
  }
  void take_force(std::size_t, double, double) const {}
};

// Disc-obstacle contacts: first a disc, second a wall or a fixed disc (a
// partner of infinite mass and prescribed velocity); the disc takes +force.
template <class Shape>
struct DiscObstacleContacts {
  const BodyArrays& b;
  Shape shape;

  bool geometry(std::size_t i, std::size_t k, ContactGeometry& g) const {
    return shape.geometry(b, i, k, g);
  }
  // Velocity of the disc's contact point (at -r*n) relative to the obstacle.
  void relative_velocity(std::size_t i, std::size_t k, const ContactGeometry& g, double& rvx,
                         double& rvy) const {
    rvx = b.vx[i] - shape.vx(k) + g.ny * b.omega[i] * b.radius[i];
    rvy = b.vy[i] - shape.vy(k) - g.nx * b.omega[i] * b.radius[i];
  }
  void apply(std::size_t i, std::size_t k, const ContactGeometry& g, double normal,
             double tangential) const {
    const double fx = normal * g.nx - tangential * g.ny;
    const double fy = normal * g.ny + tangential * g.nx;
    b.fx[i] += fx;
    b.fy[i] += fy;
    b.torque[i] -= b.radius[i] * tangential;
    shape.take_force(k, fx, fy);
  }
  void roll(std::size_t i, std::size_t k, const ContactGeometry& g, const dem::ContactLaw& law,
            double normal, double h, double& spring_torque) const {
    b.torque[i] += law.rolling_torque(normal, shape.rolling_radius(b, i, k, g), b.omega[i],
                                      b.inverse_inertia[i], h, spring_torque);
  }
};

// One force loop for every contact kind: the geometry, the relative velocity,
// the contact law, then the forces added to the bodies in list order. Returns
// the number of touching contacts.
template <class Contacts>
std::size_t add_contact_forces(const Contacts& contacts, dem::ContactList& list,
                               const dem::ContactLaw& law, double mu, double h,
                               double& max_overlap) {
  const std::size_t count = list.size();
  const int32_t* first = list.first.data();
  const int32_t* second = list.second.data();
  double* __restrict xi = list.xi.data();
  double* __restrict roll = list.roll.data();
  const double* __restrict dashpot = list.dashpot.data();
  double* __restrict normal_out = list.normal.data();
  double* __restrict tangential_out = list.tangential.data();
  const bool rolling = law.has_rolling_resistance();
  std::size_t touching = 0;
  for (std::size_t p = 0; p < count; ++p) {
    const auto i = static_cast<std::size_t>(first[p]);
    const auto k = static_cast<std::size_t>(second[p]);
    ContactGeometry g;
    if (!contacts.geometry(i, k, g)) {
      xi[p] = 0.0;
      roll[p] = 0.0;
      normal_out[p] = 0.0;
      tangential_out[p] = 0.0;
      continue;
    }
    double rvx, rvy;
    contacts.relative_velocity(i, k, g, rvx, rvy);
    const double gap_rate = rvx * g.nx + rvy * g.ny;
    const double v_t = -rvx * g.ny + rvy * g.nx;
    double normal, tangential;
    law.forces(g.gap, gap_rate, v_t, dashpot[p], mu, h, xi[p], normal, tangential);
    normal_out[p] = normal;
    tangential_out[p] = tangential;
    contacts.apply(i, k, g, normal, tangential);
    if (rolling) contacts.roll(i, k, g, law, normal, h, roll[p]);
    max_overlap = std::max(max_overlap, -g.gap);
    ++touching;
  }
  return touching;
}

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
  law_ = dem::ContactLaw(c, config_.lock_rotation);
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
  walls_.push_back(dem::Wall{wall});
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
  dem::Wall& w = walls_[wall_id];
  const double moved = std::max(std::hypot(wall.ax - w.segment.ax, wall.ay - w.segment.ay),
                                std::hypot(wall.bx - w.segment.bx, wall.by - w.segment.by));
  w.moved_since_build += moved;
  w.segment = wall;
  w.vx = vx;
  w.vy = vy;
}

std::array<double, 2> DemEngine::wall_force(int wall_id) const {
  const dem::Wall& w = walls_.at(static_cast<std::size_t>(wall_id));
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
  const ContactParameters& c = config_.contact;
  return dem::critical_time_step({.k_n = c.k_n,
                                  .k_t = c.k_t,
                                  .alpha = c.alpha,
                                  .mu_r = c.mu_r,
                                  .epsd_rolling = c.rolling_model == RollingModel::kEpsd,
                                  .lock_rotation = config_.lock_rotation,
                                  .lightest_mass = min_mass_,
                                  .discs = x_.size()});
}

void DemEngine::check_step(double h) const {
  const double critical = critical_time_step();
  if (!dem::step_allowed(h, critical, config_.max_dt_fraction)) {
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
  for (const dem::Wall& w : walls_) {
    if (w.active && w.moved_since_build > 0.5 * skin_) return true;
  }
  return false;
}

void DemEngine::rebuild_neighbours() {
  skin_ = 0.3 * max_radius_;
  const dem::ViscousNormalDamping& damping = law_.damping();
  std::vector<uint64_t> keys;
  keys.reserve(pairs_.size() + x_.size());
  dem::find_disc_pairs(x_, y_, radius_, max_radius_, skin_, cells_, keys);
  pairs_.adopt(std::move(keys), [&](std::size_t i, std::size_t j) {
    const double mi = mass_[i];
    const double mj = mass_[j];
    return damping.coefficient(mi * mj / (mi + mj));
  });
  keys = {};
  dem::find_wall_candidates(x_, y_, radius_, walls_, skin_, keys);
  wall_contacts_.adopt(std::move(keys),
                       [&](std::size_t i, std::size_t) { return damping.coefficient(mass_[i]); });
  keys = {};
  dem::find_fixed_disc_candidates(x_, y_, radius_, fixed_x_, fixed_y_, fixed_r_, fixed_order_,
                                  fixed_max_radius_, skin_, keys);
  fixed_contacts_.adopt(std::move(keys),
                        [&](std::size_t i, std::size_t) { return damping.coefficient(mass_[i]); });

  x_at_build_ = x_;
  y_at_build_ = y_;
  max_displacement2_ = 0;
  for (dem::Wall& w : walls_) w.moved_since_build = 0;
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
  // Damping and friction see the velocities predicted at the end of the step
  // (v(n+1/2) + h/2*a(n)): the half-step velocities alone lag by h/2 and bias
  // the restitution by a few per cent at 100 steps per contact.
  const bool predicted = h > 0;
  const BodyArrays bodies{x_.data(),
                          y_.data(),
                          predicted ? vx_pred_.data() : vx_.data(),
                          predicted ? vy_pred_.data() : vy_.data(),
                          predicted ? omega_pred_.data() : omega_.data(),
                          radius_.data(),
                          inv_inertia_.data(),
                          fx_.data(),
                          fy_.data(),
                          torque_.data()};
  const double mu = config_.contact.mu;
  double max_overlap = 0;
  active_contacts_ = add_contact_forces(DiscDiscContacts{bodies}, pairs_, law_, mu, h, max_overlap);
  for (dem::Wall& w : walls_) w.force_x = w.force_y = 0;
  add_contact_forces(DiscObstacleContacts<WallShape>{bodies, {walls_.data()}}, wall_contacts_, law_,
                     mu_wall_, h, max_overlap);
  add_contact_forces(
      DiscObstacleContacts<FixedDiscShape>{bodies,
                                           {fixed_x_.data(), fixed_y_.data(), fixed_r_.data()}},
      fixed_contacts_, law_, mu, h, max_overlap);
  max_overlap_ = max_overlap;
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
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    const double f = std::hypot(pairs_.normal[p], pairs_.tangential[p]);
    magnitude[static_cast<std::size_t>(pairs_.first[p])] += f;
    magnitude[static_cast<std::size_t>(pairs_.second[p])] += f;
  }
  for (const dem::ContactList* obstacles : {&wall_contacts_, &fixed_contacts_}) {
    for (std::size_t p = 0; p < obstacles->size(); ++p) {
      magnitude[static_cast<std::size_t>(obstacles->first[p])] +=
          std::hypot(obstacles->normal[p], obstacles->tangential[p]);
    }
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

// Every field a checkpoint holds after the magic number, in file order: one
// walk for save and restore, so that they cannot drift apart.
template <class Self, class Archive>
void DemEngine::checkpoint_fields(Self& self, Archive& archive) {
  archive.value(self.step_count_);
  for (auto* v : checkpointed_vectors(self)) archive.value(*v);
  std::size_t wall_count = self.walls_.size();
  archive.count(wall_count);
  if constexpr (Archive::kRestoring) self.walls_.resize(wall_count);
  // Field by field: the struct's padding bytes would make equal states
  // serialise differently.
  for (auto& w : self.walls_) {
    for (auto* value : {&w.segment.ax, &w.segment.ay, &w.segment.bx, &w.segment.by, &w.vx, &w.vy,
                        &w.force_x, &w.force_y, &w.moved_since_build}) {
      archive.value(*value);
    }
    archive.flag(w.active);
  }
  for (auto* list : {&self.pairs_, &self.wall_contacts_}) {
    archive.value(list->key);
    archive.value(list->first);
    archive.value(list->second);
    archive.value(list->xi);
  }
  archive.value(self.fixed_order_);
  archive.value(self.fixed_contacts_.key);
  archive.value(self.fixed_contacts_.first);
  archive.value(self.fixed_contacts_.second);
  for (auto* value : {&self.fixed_max_radius_, &self.skin_, &self.max_radius_, &self.min_mass_}) {
    archive.value(*value);
  }
  archive.flag(self.neighbours_valid_);
  archive.flag(self.forces_valid_);
  archive.value(self.max_overlap_);
  archive.value(self.max_displacement2_);
  archive.count(self.active_contacts_);
}

namespace {

struct CheckpointSaver {
  static constexpr bool kRestoring = false;
  io::StateWriter& out;
  template <class T>
  void value(const T& v) {
    out.put(v);
  }
  void flag(bool b) { out.put(static_cast<uint8_t>(b)); }
  void count(std::size_t n) { out.put<uint64_t>(n); }
};

struct CheckpointLoader {
  static constexpr bool kRestoring = true;
  io::StateReader& in;
  template <class T>
  void value(T& v) {
    in.get(v);
  }
  void flag(bool& b) { b = in.get<uint8_t>() != 0; }
  void count(std::size_t& n) { n = static_cast<std::size_t>(in.get<uint64_t>()); }
};

}  // namespace

std::string DemEngine::save_state() const {
  io::StateWriter out;
  out.put(kCheckpointMagic);
  CheckpointSaver saver{out};
  checkpoint_fields(*this, saver);
  return out.take();
}

void DemEngine::restore_state(const std::string& bytes) {
  io::StateReader in(bytes, "DEM restore_state");
  if (in.get<uint32_t>() != kCheckpointMagic) in.fail("not a DEM");
  CheckpointLoader loader{in};
  checkpoint_fields(*this, loader);
  if (!in.done()) in.fail("trailing bytes in");
}

}  // namespace cosim::grain
