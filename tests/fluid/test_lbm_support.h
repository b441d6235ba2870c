// Scenes and measurements shared by the LBM tests.
#pragma once

#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

#include <string>

#include "scene.pb.h"
#include "units.h"

namespace cosim::fluid::testing {

inline scene::Scene parse_scene(const std::string& text) {
  scene::Scene scene;
  EXPECT_TRUE(google::protobuf::TextFormat::ParseFromString(text, &scene)) << text;
  return scene;
}

// The dry dam break the rest and conservation tests share: a square column
// a = h0 = 0.1 m of water at 40 cells per h0, Mach 0.1 on the dry-bed front
// speed 2 sqrt(g h0), water's viscosity (tau = 0.500035, so Smagorinsky is on).
inline std::string dam_break_scene_text(const std::string& op, double cells_per_h0,
                                        const std::string& precision = "DOUBLE",
                                        double length = 0.5, double height = 0.15) {
  return R"(
name: "dam_break_test"
domain { length: )" + std::to_string(length) + R"( height: )" + std::to_string(height) + R"(
  left { kind: NO_SLIP } right { kind: NO_SLIP } bottom { kind: NO_SLIP } top { kind: NO_SLIP } }
fluid {
  model: LBM density: 1000 kinematic_viscosity: 1.0e-6 h0: 0.1
  water { x0: 0 x1: 0.1 y0: 0 y1: 0.1 }
  resolution { cells_per_reference: )" + std::to_string(cells_per_h0) + R"( mach: 0.1 }
  collision { op: )" + op + R"( smagorinsky: true }
  precision: )" + precision + R"(
}
)";
}

}  // namespace cosim::fluid::testing
