// Normal sub-model: a linear spring on the overlap. For a gap delta (negative
// in contact) the elastic normal force is -k_n*delta, N/m.
#pragma once

namespace cosim::grain::dem {

struct LinearNormalSpring {
  double k_n = 0;  // N/m per m

  double force(double gap) const { return -k_n * gap; }
};

}  // namespace cosim::grain::dem
