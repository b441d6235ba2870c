// The grain service's logic: drives a GrainEngine one coupling step per
// request (with its DEM sub-steps inside), applies the hydrodynamic loads it
// is sent, returns the body states (the boundary map), and writes the
// grains' own outputs (ParaView frames, deposit analysis, final state).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "checkpoint.pb.h"
#include "grain_scene.h"
#include "io/vtk.h"
#include "scene_loader.h"
#include "service_core.h"

namespace cosim {

class GrainServiceCore : public ServiceCore {
 public:
  GrainServiceCore(const LoadedScene& loaded, std::string run_folder);
  void handle(const wire::Request& request, wire::Reply& reply) override;

  // The coupling step: the fluid's in wet scenes; in dry scenes a frame of
  // engine sub-steps (coupling.substeps, default grain::kDryFrameSubsteps).
  double dt() const { return dt_; }
  int substeps() const { return substeps_; }

 private:
  void step(const wire::StepRequest& request, wire::StepReply& reply);
  void write_outputs(const wire::OutputRequest& outputs, wire::StepReply& reply);
  void finish(wire::FinishReply& reply);
  // Saves the engine, step, gate, front history and frame series after step_
  // into <run>/checkpoints/step_<step>/grain.state; restore() reads them
  // back before the first step.
  // The DEM restores bit for bit; Box2D loses its contact cache
  // (docs/checkpoints.md).
  void checkpoint(const wire::Checkpoint& request, wire::CheckpointReply& reply);
  void restore(const wire::Restore& request, wire::RestoreReply& reply);
  wire::ServiceState read_own_state(int64_t step) const;
  double kinetic_energy() const;

  scene::Scene scene_;
  std::string digest_;
  std::string folder_;
  grain::GrainSetup setup_;
  double dt_ = 0;
  int substeps_ = 1;
  bool wet_ = false;
  int64_t step_ = 0;
  grain::BodyStates states_;
  std::vector<double> load_x_, load_y_, load_torque_;
  std::unique_ptr<io::PvdSeries> series_;
  std::vector<double> front_times_, fronts_;
  bool failed_ = false;
  bool stepped_ = false;   // a step was asked for: too late to restore
  bool has_gate_ = false;  // the scene has a gate (released or not)
};

}  // namespace cosim
