// The fluid service's logic: drives a FluidModel one step per request (or,
// in grain-free scenes, as many as the request asks for),
// writes the fluid's own outputs (profiles, snapshots, ParaView fields) into
// the run folder, and returns probes, diagnostics and (coupled scenes) forces.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "checkpoint.pb.h"
#include "fluid_model.h"
#include "io/vtk.h"
#include "scene_loader.h"
#include "service_core.h"

namespace cosim {

class FluidServiceCore : public ServiceCore {
 public:
  // Builds the model now, so that a bad scene fails before any handshake.
  FluidServiceCore(const LoadedScene& loaded, std::string run_folder);
  void handle(const wire::Request& request, wire::Reply& reply) override;

  const std::string& engine() const { return engine_; }
  double dt() const { return model_->dt(); }

 private:
  void step(const wire::StepRequest& request, wire::StepReply& reply);
  void write_outputs(const wire::OutputRequest& outputs, wire::StepReply& reply);
  // Saves the model, step, initial mass and field series after step_ into
  // <run>/checkpoints/step_<step>/fluid.state; restore() reads them back
  // before the first step.
  void checkpoint(const wire::Checkpoint& request, wire::CheckpointReply& reply);
  void restore(const wire::Restore& request, wire::RestoreReply& reply);
  wire::ServiceState read_own_state(int64_t step) const;

  scene::Scene scene_;
  std::string digest_;
  std::string engine_;
  std::string folder_;
  std::unique_ptr<fluid::FluidModel> model_;
  std::unique_ptr<io::PvdSeries> series_;
  std::vector<fluid::ProbeColumn> columns_;
  fluid::MonitorSample sample_;           // reused between monitoring frames
  std::vector<fluid::SolidBody> bodies_;  // reused every coupled step
  std::vector<fluid::BodyLoad> loads_;
  int64_t last_step_ = 1;  // the run's end: no request may reach past it
  int64_t step_ = 0;
  int64_t stepping_ = 0;  // the step the engine is computing, 0 between steps
  bool failed_ = false;
  bool stepped_ = false;  // a step was asked for: too late to restore
};

}  // namespace cosim
