#include "lbm_probes.h"

#include <algorithm>
#include <cmath>

namespace cosim::fluid {

double column_surface_height(const std::vector<double>& fill, const std::vector<CellType>& types,
                             int nx, int ny, int column) {
  return column_height_function(ny, [&](int y) {
    const size_t k = static_cast<size_t>(y) * nx + column;
    return std::pair{types[k], fill[k]};
  });
}

void evaluate_lbm_probes(const LbmEngine& engine, const LatticeUnits& units,
                         const google::protobuf::RepeatedPtrField<scene::Probe>& probes,
                         std::vector<ProbeColumn>& out) {
  const int nx = units.nx, ny = units.ny;
  std::vector<double> fill;
  std::vector<CellType> types;
  if (!probes.empty()) {
    fill = engine.fill_field();
    types = engine.type_field();
  }
  for (const auto& probe : probes) {
    switch (probe.kind()) {
      case scene::FRONT_POSITION: {
        // Right edge of the furthest bottom-row cell at least half full,
        // so that a column of width a starts at x = a.
        int furthest = -1;
        for (int x = 0; x < nx; ++x)
          if (fill[static_cast<size_t>(x)] >= 0.5) furthest = x;
        const double front = units.metres(furthest + 1.0);
        out.push_back({probe.name(), front});
        if (probe.reference_length() > 0)
          out.push_back({probe.name() + "_Z", front / probe.reference_length()});
        break;
      }
      case scene::WATER_DEPTH: {
        const int column =
            std::clamp(static_cast<int>(std::floor(probe.x() / units.dx)), 0, nx - 1);
        const double h = units.metres(column_surface_height(fill, types, nx, ny, column));
        out.push_back({probe.name(), h});
        out.push_back({probe.name() + "_H", units.h0 > 0 ? h / units.h0 : 0.0});
        break;
      }
      case scene::TOTAL_MASS:
        out.push_back({probe.name(), units.physical_mass(engine.total_mass())});
        break;
      case scene::MAX_VELOCITY:
        out.push_back({probe.name(), units.physical_velocity(engine.peak_speed())});
        out.push_back({probe.name() + "_mach", engine.peak_speed() * std::sqrt(3.0)});
        break;
      default:
        break;
    }
  }
}

std::vector<std::pair<double, double>> lbm_surface_profile(const LbmEngine& engine,
                                                           const LatticeUnits& units) {
  const std::vector<double> fill = engine.fill_field();
  const std::vector<CellType> types = engine.type_field();
  std::vector<std::pair<double, double>> profile;
  profile.reserve(static_cast<size_t>(units.nx));
  for (int x = 0; x < units.nx; ++x)
    profile.emplace_back(units.metres(x + 0.5),
                         units.metres(column_surface_height(fill, types, units.nx, units.ny, x)));
  return profile;
}

}  // namespace cosim::fluid
