#include "shallow_water_probes.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cosim::fluid {

double shallow_water_peak_velocity(const ShallowWater1D& solver) {
  double peak = 0;
  for (const double v : solver.velocity()) peak = std::max(peak, std::abs(v));
  return peak;
}

double shallow_water_front_position(const ShallowWater1D& solver, double threshold) {
  const auto& h = solver.depth();
  const int n = solver.cells();
  if (h[n - 1] >= threshold) return solver.cell_centre(n - 1);
  for (int i = n - 1; i > 0; --i) {
    if (h[i - 1] >= threshold) {
      const double fraction = (h[i - 1] - threshold) / (h[i - 1] - h[i]);
      return solver.cell_centre(i - 1) + fraction * solver.dx();
    }
  }
  return h[0] >= threshold ? solver.cell_centre(0) : 0.0;
}

double shallow_water_depth_at(const ShallowWater1D& solver, double x) {
  const auto& h = solver.depth();
  const int n = solver.cells();
  const double position = x / solver.dx() - 0.5;  // in cell-centre index units
  if (position <= 0) return h[0];
  if (position >= n - 1) return h[n - 1];
  const int i = static_cast<int>(position);
  const double f = position - i;
  return (1 - f) * h[i] + f * h[i + 1];
}

void evaluate_shallow_water_probes(const ShallowWater1D& solver, double h0, double density,
                                   const google::protobuf::RepeatedPtrField<scene::Probe>& probes,
                                   std::vector<ProbeColumn>& out) {
  for (const auto& probe : probes) {
    switch (probe.kind()) {
      case scene::FRONT_POSITION: {
        const double front = shallow_water_front_position(solver, kShallowWaterFrontThreshold * h0);
        out.push_back({probe.name(), front});
        if (probe.reference_length() > 0)
          out.push_back({probe.name() + "_Z", front / probe.reference_length()});
        break;
      }
      case scene::WATER_DEPTH: {
        const double h = shallow_water_depth_at(solver, probe.x());
        out.push_back({probe.name(), h});
        out.push_back({probe.name() + "_H", h / h0});
        break;
      }
      case scene::TOTAL_MASS:
        out.push_back({probe.name(), density * solver.total_volume()});
        break;
      case scene::MAX_VELOCITY: {
        const double speed = shallow_water_peak_velocity(solver);
        out.push_back({probe.name(), speed});
        out.push_back({probe.name() + "_froude", speed / std::sqrt(solver.gravity() * h0)});
        break;
      }
      default:
        throw std::invalid_argument("probe " + probe.name() +
                                    ": kind not supported by the shallow-water model");
    }
  }
}

std::vector<std::pair<double, double>> shallow_water_surface_profile(const ShallowWater1D& solver) {
  std::vector<std::pair<double, double>> profile;
  profile.reserve(static_cast<size_t>(solver.cells()));
  const auto& h = solver.depth();
  for (int i = 0; i < solver.cells(); ++i) profile.emplace_back(solver.cell_centre(i), h[i]);
  return profile;
}

}  // namespace cosim::fluid
