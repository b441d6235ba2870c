#include "grain_engine.h"

#include <numbers>
#include <stdexcept>

#include "box2d_engine.h"
#include "dem_engine.h"
#include "lammps_engine.h"

namespace cosim::grain {

void BodyStates::resize(std::size_t n) {
  id.resize(n);
  for (auto* v : {&x, &y, &angle, &vx, &vy, &omega, &radius}) v->resize(n);
}

void GrainEngine::set_external_loads(const std::vector<double>& fx, const std::vector<double>& fy,
                                     const std::vector<double>& torque) {
  const std::size_t n = body_count();
  if (fx.size() != n || fy.size() != n || torque.size() != n) {
    throw std::invalid_argument(name() + " set_external_loads: expected one entry per body");
  }
  for (std::size_t i = 0; i < n; ++i) {
    set_external_load(static_cast<int>(i), fx[i], fy[i], torque[i]);
  }
}

BodyStates GrainEngine::states() const {
  BodyStates result;
  read_states(result);
  return result;
}

double disc_mass(const Disc& disc) {
  if (disc.mass > 0) return disc.mass;
  return disc.density * std::numbers::pi * disc.radius * disc.radius;
}

std::unique_ptr<GrainEngine> make_grain_engine(const std::string& name,
                                               const GrainEngineConfig& config) {
  if (name == "dem") return std::make_unique<DemEngine>(config);
  if (name == "box2d") return std::make_unique<Box2dEngine>(config);
  if (name == "lammps") return std::make_unique<LammpsEngine>(config);
  throw std::invalid_argument("unknown grain engine \"" + name +
                              "\"; valid choices are \"dem\", \"box2d\" and \"lammps\"");
}

}  // namespace cosim::grain
