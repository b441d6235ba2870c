#include "shallow_water.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cosim::fluid {

namespace {

struct FaceFlux {
  double mass = 0;
  double momentum = 0;
  double speed = 0;  // largest |wave speed| of the estimate
};

// HLL flux between (hl, ul) and (hr, ur) with the wave-speed estimates of
// Toro, "Shock-Capturing Methods for Free-Surface Shallow Flows" (2001),
// section 10.5: two-rarefaction estimates when both sides are wet, the exact
// dry-front speeds u -+ 2c when one side is dry.
FaceFlux hll_flux(double hl, double ul, double hr, double ur, double g, double dry) {
  const bool left_wet = hl > dry;
  const bool right_wet = hr > dry;
  if (!left_wet && !right_wet) return {};
  if (!left_wet) {
    hl = 0;
    ul = 0;
  }
  if (!right_wet) {
    hr = 0;
    ur = 0;
  }
  const double cl = std::sqrt(g * hl);
  const double cr = std::sqrt(g * hr);
  double sl, sr;
  if (!left_wet) {
    sl = ur - 2 * cr;
    sr = ur + cr;
  } else if (!right_wet) {
    sl = ul - cl;
    sr = ul + 2 * cl;
  } else {
    const double u_star = 0.5 * (ul + ur) + cl - cr;
    const double c_star = 0.5 * (cl + cr) + 0.25 * (ul - ur);
    if (c_star > 0) {
      sl = std::min(ul - cl, u_star - c_star);
      sr = std::max(ur + cr, u_star + c_star);
    } else {
      // The two rarefactions open a dry gap: the outer edges bound the fan.
      sl = ul - cl;
      sr = ur + cr;
    }
  }
  const double ql = hl * ul, qr = hr * ur;
  const double fl_mass = ql, fl_momentum = ql * ul + 0.5 * g * hl * hl;
  const double fr_mass = qr, fr_momentum = qr * ur + 0.5 * g * hr * hr;
  FaceFlux flux;
  flux.speed = std::max(std::abs(sl), std::abs(sr));
  if (sl >= 0) {
    flux.mass = fl_mass;
    flux.momentum = fl_momentum;
  } else if (sr <= 0) {
    flux.mass = fr_mass;
    flux.momentum = fr_momentum;
  } else {
    const double inverse = 1.0 / (sr - sl);
    flux.mass = (sr * fl_mass - sl * fr_mass + sl * sr * (hr - hl)) * inverse;
    flux.momentum = (sr * fl_momentum - sl * fr_momentum + sl * sr * (qr - ql)) * inverse;
  }
  return flux;
}

double minmod(double a, double b) {
  if (a * b <= 0) return 0;
  return std::abs(a) < std::abs(b) ? a : b;
}

// Monotonised central limiter (van Leer 1977): the centred slope, bounded by
// twice either one-sided slope. Sharper than minmod at the thin dry-front
// tip, still TVD, and it keeps face depths between 0 and twice the cell's.
double monotonised_central(double a, double b) {
  if (a * b <= 0) return 0;
  return minmod(minmod(2 * a, 2 * b), 0.5 * (a + b));
}

}  // namespace

ShallowWater1D::ShallowWater1D(int cells, double length, double gravity)
    : cells_(cells), length_(length), gravity_(gravity) {
  if (cells < 2) throw std::invalid_argument("ShallowWater1D: needs at least 2 cells");
  if (!(length > 0)) throw std::invalid_argument("ShallowWater1D: length must be positive");
  if (!(gravity > 0)) throw std::invalid_argument("ShallowWater1D: gravity must be positive");
  dx_ = length / cells;
  const auto n = static_cast<size_t>(cells);
  h_.assign(n, 0.0);
  hu_.assign(n, 0.0);
  z_.assign(n, 0.0);
  for (auto* v : {&work_.h_left, &work_.h_right, &work_.u_left, &work_.u_right, &work_.z_left,
                  &work_.z_right, &work_.dh, &work_.dhu})
    v->assign(n, 0.0);
  for (auto* v : {&work_.mass_flux, &work_.momentum_flux_left, &work_.momentum_flux_right})
    v->assign(n + 1, 0.0);
  stage_h_.assign(n, 0.0);
  stage_hu_.assign(n, 0.0);
}

void ShallowWater1D::set_state(std::span<const double> depth, std::span<const double> velocity) {
  if (depth.size() != h_.size() || velocity.size() != h_.size())
    throw std::invalid_argument("ShallowWater1D::set_state: sizes differ from the cell count");
  for (size_t i = 0; i < h_.size(); ++i) {
    if (!(depth[i] >= 0) || !std::isfinite(depth[i]) || !std::isfinite(velocity[i]))
      throw std::invalid_argument("ShallowWater1D::set_state: depth must be finite and >= 0");
    h_[i] = depth[i];
    hu_[i] = depth[i] > dry_depth_ ? depth[i] * velocity[i] : 0.0;
  }
}

void ShallowWater1D::set_conserved_state(std::span<const double> depth,
                                         std::span<const double> discharge) {
  if (depth.size() != h_.size() || discharge.size() != h_.size())
    throw std::invalid_argument(
        "ShallowWater1D::set_conserved_state: sizes differ from the cell count");
  std::copy(depth.begin(), depth.end(), h_.begin());
  std::copy(discharge.begin(), discharge.end(), hu_.begin());
}

void ShallowWater1D::set_bed(std::span<const double> bed) {
  if (bed.size() != z_.size())
    throw std::invalid_argument("ShallowWater1D::set_bed: size differs from the cell count");
  std::copy(bed.begin(), bed.end(), z_.begin());
}

void ShallowWater1D::set_boundaries(Boundary left, Boundary right) {
  if ((left == Boundary::kPeriodic) != (right == Boundary::kPeriodic))
    throw std::invalid_argument("ShallowWater1D: periodic must be set on both ends");
  left_ = left;
  right_ = right;
}

void ShallowWater1D::set_dry_depth(double depth) {
  if (!(depth > 0)) throw std::invalid_argument("ShallowWater1D: dry depth must be positive");
  dry_depth_ = depth;
}

std::vector<double> ShallowWater1D::velocity() const {
  std::vector<double> u(h_.size(), 0.0);
  for (size_t i = 0; i < h_.size(); ++i)
    if (h_[i] > dry_depth_) u[i] = hu_[i] / h_[i];
  return u;
}

double ShallowWater1D::total_volume() const {
  // A plain sum in cell order: deterministic, and its rounding (about 1e-16
  // relative per cell) is far below anything the tests resolve.
  double sum = 0;
  for (const double h : h_) sum += h;
  return sum * dx_;
}

bool ShallowWater1D::finite() const {
  for (size_t i = 0; i < h_.size(); ++i)
    if (!std::isfinite(h_[i]) || !std::isfinite(hu_[i])) return false;
  return true;
}

std::string ShallowWater1D::scheme_name() const {
  return scheme_ == Scheme::kMusclSspRk2
             ? "finite volume, HLL + hydrostatic reconstruction (Audusse 2004), MUSCL MC limiter, "
               "SSP-RK2"
             : "finite volume, HLL + hydrostatic reconstruction (Audusse 2004), first order, "
               "forward Euler";
}

void ShallowWater1D::reconstruct(const std::vector<double>& h, const std::vector<double>& hu,
                                 Workspace& w) const {
  const int n = cells_;
  const double dry = dry_depth_;
  auto velocity_of = [&](int i) { return h[i] > dry ? hu[i] / h[i] : 0.0; };
  if (scheme_ == Scheme::kFirstOrder) {
    for (int i = 0; i < n; ++i) {
      w.h_left[i] = w.h_right[i] = h[i];
      w.u_left[i] = w.u_right[i] = velocity_of(i);
      w.z_left[i] = w.z_right[i] = z_[i];
    }
    return;
  }
  // Neighbour states across the ends, from the boundary kind.
  struct Cell {
    double h, u, z;
  };
  auto neighbour = [&](int i) -> Cell {
    if (i >= 0 && i < n) return {h[i], velocity_of(i), z_[i]};
    const bool at_left = i < 0;
    const Boundary kind = at_left ? left_ : right_;
    const int inside = at_left ? 0 : n - 1;
    if (kind == Boundary::kPeriodic) {
      const int wrapped = at_left ? n - 1 : 0;
      return {h[wrapped], velocity_of(wrapped), z_[wrapped]};
    }
    const double u = velocity_of(inside);
    return {h[inside], kind == Boundary::kWall ? -u : u, z_[inside]};
  };
  for (int i = 0; i < n; ++i) {
    const Cell c = neighbour(i), l = neighbour(i - 1), r = neighbour(i + 1);
    double slope_h = 0, slope_eta = 0, slope_u = 0;
    // Next to a dry cell the surface h + z is not the free surface (it is the
    // bed), so slopes there would pull water over a dry bank: first order.
    if (c.h > dry && l.h > dry && r.h > dry) {
      slope_h = monotonised_central(c.h - l.h, r.h - c.h);
      slope_eta = monotonised_central((c.h + c.z) - (l.h + l.z), (r.h + r.z) - (c.h + c.z));
      slope_u = monotonised_central(c.u - l.u, r.u - c.u);
    } else if (c.h > dry && (l.h > dry || r.h > dry) && l.z == c.z && r.z == c.z) {
      // A wet cell at a front over a flat bed: the depth slope towards the
      // dry side (the limiter keeps the face >= 0); the velocity of a dry cell
      // is undefined, so its slope comes from the wet side alone.
      slope_h = monotonised_central(c.h - l.h, r.h - c.h);
      slope_eta = slope_h;
      slope_u = l.h > dry ? c.u - l.u : r.u - c.u;
    }
    // The limiter bounds each slope by twice the one-sided differences, so
    // face depths stay >= 0.
    w.h_left[i] = c.h - 0.5 * slope_h;
    w.h_right[i] = c.h + 0.5 * slope_h;
    // z = eta - h at the faces, written so that zero slopes give z exactly.
    const double slope_z = slope_eta - slope_h;
    w.z_left[i] = c.z - 0.5 * slope_z;
    w.z_right[i] = c.z + 0.5 * slope_z;
    w.u_left[i] = c.u - 0.5 * slope_u;
    w.u_right[i] = c.u + 0.5 * slope_u;
  }
}

double ShallowWater1D::rates(const std::vector<double>& h, const std::vector<double>& hu,
                             Workspace& w) const {
  reconstruct(h, hu, w);
  const int n = cells_;
  const double g = gravity_;
  double max_speed = 0;
  for (int f = 0; f <= n; ++f) {
    // Left state: right face of cell f-1; right state: left face of cell f.
    double hl, ul, zl, hr, ur, zr;
    bool wall = false;
    if (f == 0) {
      hr = w.h_left[0];
      ur = w.u_left[0];
      zr = w.z_left[0];
      if (left_ == Boundary::kPeriodic) {
        hl = w.h_right[n - 1];
        ul = w.u_right[n - 1];
        zl = w.z_right[n - 1];
      } else {
        hl = hr;
        zl = zr;
        wall = left_ == Boundary::kWall;
        ul = wall ? -ur : ur;
      }
    } else if (f == n) {
      hl = w.h_right[n - 1];
      ul = w.u_right[n - 1];
      zl = w.z_right[n - 1];
      if (right_ == Boundary::kPeriodic) {
        hr = w.h_left[0];
        ur = w.u_left[0];
        zr = w.z_left[0];
      } else {
        hr = hl;
        zr = zl;
        wall = right_ == Boundary::kWall;
        ur = wall ? -ul : ul;
      }
    } else {
      hl = w.h_right[f - 1];
      ul = w.u_right[f - 1];
      zl = w.z_right[f - 1];
      hr = w.h_left[f];
      ur = w.u_left[f];
      zr = w.z_left[f];
    }
    // Hydrostatic reconstruction: both sides seen over the higher bed.
    const double z_face = std::max(zl, zr);
    const double hl_star = std::max(0.0, hl + zl - z_face);
    const double hr_star = std::max(0.0, hr + zr - z_face);
    const FaceFlux flux = hll_flux(hl_star, ul, hr_star, ur, g, dry_depth_);
    max_speed = std::max(max_speed, flux.speed);
    // A wall passes no mass; imposing it exactly keeps the volume to round-off.
    w.mass_flux[f] = wall ? 0.0 : flux.mass;
    w.momentum_flux_left[f] = flux.momentum + 0.5 * g * (hl * hl - hl_star * hl_star);
    w.momentum_flux_right[f] = flux.momentum + 0.5 * g * (hr * hr - hr_star * hr_star);
  }
  const double inverse_dx = 1.0 / dx_;
  for (int i = 0; i < n; ++i) {
    // Audusse's centred bed-slope term; zero at first order (flat faces).
    const double bed_source = 0.5 * g * (w.h_left[i] + w.h_right[i]) * (w.z_left[i] - w.z_right[i]);
    w.dh[i] = -(w.mass_flux[i + 1] - w.mass_flux[i]) * inverse_dx;
    w.dhu[i] = (bed_source - (w.momentum_flux_left[i + 1] - w.momentum_flux_right[i])) * inverse_dx;
  }
  return max_speed;
}

void ShallowWater1D::clean(std::vector<double>& h, std::vector<double>& hu) const {
  for (size_t i = 0; i < h.size(); ++i) {
    // Under the CFL condition h stays >= 0 up to round-off; clip that.
    if (h[i] < 0) h[i] = 0;
    if (h[i] <= dry_depth_) hu[i] = 0;
  }
}

double ShallowWater1D::step(double dt) {
  if (!(dt > 0)) throw std::invalid_argument("ShallowWater1D::step: dt must be positive");
  const size_t n = h_.size();
  double speed = rates(h_, hu_, work_);
  for (size_t i = 0; i < n; ++i) {
    stage_h_[i] = h_[i] + dt * work_.dh[i];
    stage_hu_[i] = hu_[i] + dt * work_.dhu[i];
  }
  clean(stage_h_, stage_hu_);
  if (scheme_ == Scheme::kFirstOrder) {
    h_.swap(stage_h_);
    hu_.swap(stage_hu_);
    return dt * speed / dx_;
  }
  speed = std::max(speed, rates(stage_h_, stage_hu_, work_));
  for (size_t i = 0; i < n; ++i) {
    h_[i] = 0.5 * (h_[i] + stage_h_[i] + dt * work_.dh[i]);
    hu_[i] = 0.5 * (hu_[i] + stage_hu_[i] + dt * work_.dhu[i]);
  }
  clean(h_, hu_);
  return dt * speed / dx_;
}

double ShallowWater1D::max_wave_speed() const {
  const int n = cells_;
  const double dry = dry_depth_;
  auto u_of = [&](int i) { return h_[i] > dry ? hu_[i] / h_[i] : 0.0; };
  double max_speed = 0;
  for (int f = 0; f <= n; ++f) {
    int l = f - 1, r = f;
    double mirror = 1;
    if (f == 0) {
      l = left_ == Boundary::kPeriodic ? n - 1 : 0;
      if (left_ == Boundary::kWall) mirror = -1;
    } else if (f == n) {
      r = right_ == Boundary::kPeriodic ? 0 : n - 1;
      if (right_ == Boundary::kWall) mirror = -1;
    }
    const double ul = f == 0 ? mirror * u_of(l) : u_of(l);
    const double ur = f == n ? mirror * u_of(r) : u_of(r);
    const FaceFlux flux = hll_flux(h_[l], ul, h_[r], ur, gravity_, dry);
    max_speed = std::max(max_speed, flux.speed);
  }
  return max_speed;
}

double ShallowWater1D::max_stable_dt(double cfl) const {
  const double speed = max_wave_speed();
  if (!(speed > 0)) return std::numeric_limits<double>::infinity();
  return cfl * dx_ / speed;
}

}  // namespace cosim::fluid
