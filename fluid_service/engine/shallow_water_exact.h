// Exact solutions of the ideal dam break on a flat, frictionless bed: water
// at rest of depth h_left for x < x_dam and h_right for x > x_dam, the dam
// removed at t = 0.
//
//  - Ritter (1892), h_right = 0: a centred rarefaction from x_dam - c_l t to
//    the dry front at x_dam + 2 c_l t, with c = sqrt(g h). At the dam site
//    h = 4/9 h_left and u = 2/3 c_l.
//  - Stoker (1957), h_right > 0: the rarefaction, then a plateau of depth h_m
//    moving at u_m, then a bore (shock) at speed S into the still water. h_m
//    solves the rarefaction relation u_m = 2 (c_l - c_m) together with the
//    bore's Rankine-Hugoniot relations,
//      u_m = (h_m - h_r) sqrt(g (h_m + h_r) / (2 h_m h_r)),
//      S = h_m u_m / (h_m - h_r),
//    found here by bisection on (h_r, h_l), where their difference changes
//    sign once, to the last bit.
#pragma once

namespace cosim::fluid {

class DamBreakSolution {
 public:
  // 0 <= h_right < h_left, gravity > 0; throws std::invalid_argument otherwise.
  DamBreakSolution(double h_left, double h_right, double gravity, double x_dam = 0.0);

  bool dry_bed() const { return h_right_ == 0; }

  // Depth and velocity at (x, t); at t <= 0 the initial state.
  double depth(double x, double t) const;
  double velocity(double x, double t) const;

  // Stoker's plateau (Ritter: 0, there is none) and bore speed (Ritter: the
  // dry-front speed 2 c_l).
  double plateau_depth() const { return h_middle_; }
  double plateau_velocity() const { return u_middle_; }
  double bore_speed() const { return front_speed_; }
  double front_speed() const { return front_speed_; }
  // Speeds of the edges of the rarefaction fan: the head -c_l, and the tail
  // u_m - c_m (Ritter: the fan reaches the front, 2 c_l).
  double rarefaction_head_speed() const;
  double rarefaction_tail_speed() const;

  double h_left() const { return h_left_; }
  double h_right() const { return h_right_; }
  double x_dam() const { return x_dam_; }

 private:
  double h_left_, h_right_, g_, x_dam_;
  double c_left_;
  double h_middle_ = 0, u_middle_ = 0, front_speed_ = 0;
};

}  // namespace cosim::fluid
