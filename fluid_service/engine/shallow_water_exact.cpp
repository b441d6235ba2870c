#include "shallow_water_exact.h"

#include <cmath>
#include <stdexcept>

namespace cosim::fluid {

DamBreakSolution::DamBreakSolution(double h_left, double h_right, double gravity, double x_dam)
    : h_left_(h_left), h_right_(h_right), g_(gravity), x_dam_(x_dam) {
  if (!(gravity > 0)) throw std::invalid_argument("DamBreakSolution: gravity must be positive");
  if (!(h_right >= 0) || !(h_left > h_right))
    throw std::invalid_argument("DamBreakSolution: needs 0 <= h_right < h_left");
  c_left_ = std::sqrt(g_ * h_left_);
  if (h_right_ == 0) {
    front_speed_ = 2 * c_left_;
    return;
  }
  // Plateau velocity from the rarefaction minus the one from the bore:
  // positive at h_r, negative at h_l, strictly decreasing in between.
  auto mismatch = [&](double h_m) {
    const double from_rarefaction = 2 * (c_left_ - std::sqrt(g_ * h_m));
    const double from_bore =
        (h_m - h_right_) * std::sqrt(g_ * (h_m + h_right_) / (2 * h_m * h_right_));
    return from_rarefaction - from_bore;
  };
  double low = h_right_, high = h_left_;
  for (int iteration = 0; iteration < 200; ++iteration) {
    const double mid = 0.5 * (low + high);
    if (mid <= low || mid >= high) break;  // adjacent doubles: converged
    (mismatch(mid) > 0 ? low : high) = mid;
  }
  h_middle_ = 0.5 * (low + high);
  u_middle_ = 2 * (c_left_ - std::sqrt(g_ * h_middle_));
  front_speed_ = h_middle_ * u_middle_ / (h_middle_ - h_right_);
}

double DamBreakSolution::rarefaction_head_speed() const {
  return -c_left_;
}

double DamBreakSolution::rarefaction_tail_speed() const {
  if (dry_bed()) return 2 * c_left_;
  return u_middle_ - std::sqrt(g_ * h_middle_);
}

double DamBreakSolution::depth(double x, double t) const {
  const double s = x - x_dam_;
  if (t <= 0) return s < 0 ? h_left_ : h_right_;
  const double xi = s / t;
  if (xi <= -c_left_) return h_left_;
  if (xi < rarefaction_tail_speed()) {
    const double two_c_minus_xi = 2 * c_left_ - xi;
    return two_c_minus_xi * two_c_minus_xi / (9 * g_);
  }
  if (dry_bed()) return 0;
  if (xi < front_speed_) return h_middle_;
  return h_right_;
}

double DamBreakSolution::velocity(double x, double t) const {
  const double s = x - x_dam_;
  if (t <= 0) return 0;
  const double xi = s / t;
  if (xi <= -c_left_) return 0;
  if (xi < rarefaction_tail_speed()) return 2.0 / 3.0 * (xi + c_left_);
  if (dry_bed()) return 0;
  if (xi < front_speed_) return u_middle_;
  return 0;
}

}  // namespace cosim::fluid
