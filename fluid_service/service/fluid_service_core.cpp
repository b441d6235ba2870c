#include "fluid_service_core.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "bad_input.h"
#include "checkpoint_file.h"
#include "io/csv.h"
#include "scene_setup.h"
#include "units.h"

namespace cosim {

namespace fs = std::filesystem;

FluidServiceCore::FluidServiceCore(const LoadedScene& loaded, std::string run_folder)
    : scene_(loaded.scene),
      digest_(scene_digest(loaded.scene)),
      engine_(loaded.scene.fluid().model() == scene::SHALLOW_WATER ? "shallow_water" : "lbm"),
      folder_(std::move(run_folder)),
      model_(fluid::make_fluid_model(loaded.scene, fluid::fluid_units_from_scene(loaded.scene))) {
  if (loaded.scene.has_grains())
    model_->set_grain_coupling(fluid::grain_coupling_from_scene(loaded));
  // The orchestrator's step count (output_schedule), from the same scene and dt.
  last_step_ = std::max<int64_t>(1, to_steps(to_seconds(scene_.run().end(), scene_), model_->dt()));
}

void FluidServiceCore::handle(const wire::Request& request, wire::Reply& reply) {
  reply.Clear();
  stepping_ = 0;
  try {
    switch (request.body_case()) {
      case wire::Request::kHello: {
        const std::string mismatch = hello_mismatch(request.hello(), digest_, engine_);
        if (!mismatch.empty()) {
          reply.mutable_error()->set_message("fluid service: " + mismatch);
          return;
        }
        auto* hello = reply.mutable_hello();
        hello->set_protocol_version(wire::PROTOCOL_CURRENT);
        hello->set_scene_digest(digest_);
        hello->set_engine(engine_);
        hello->set_role("fluid");
        hello->set_dt(model_->dt());
        return;
      }
      case wire::Request::kStep:
        step(request.step(), *reply.mutable_step());
        return;
      case wire::Request::kFinish: {
        // The facts of a failed model describe no run (as the grain core).
        if (failed_) throw RunFailure("the fluid model failed earlier: nothing to finish");
        auto* finish = reply.mutable_finish();
        for (const auto& [key, value] : model_->summary_facts()) {
          auto* fact = finish->add_facts();
          fact->set_key(key);
          fact->set_value(value);
        }
        return;
      }
      case wire::Request::kHeartbeat:
        reply.mutable_heartbeat()->set_sequence(request.heartbeat().sequence());
        return;
      case wire::Request::kCheckpoint:
        checkpoint(request.checkpoint(), *reply.mutable_checkpoint());
        return;
      case wire::Request::kRestore:
        restore(request.restore(), *reply.mutable_restore());
        return;
      case wire::Request::BODY_NOT_SET:
        reply.mutable_error()->set_message("fluid service: empty request");
        return;
    }
  } catch (const RequestRejected& e) {
    // The engine has not acted on it: the service goes on.
    reply.Clear();
    reply.mutable_error()->set_message(std::string("fluid service: request rejected: ") + e.what());
  } catch (const std::exception& e) {
    failed_ = true;
    reply.Clear();
    reply.mutable_error()->set_message(std::string("fluid service: ") + e.what());
    reply.mutable_error()->set_fatal(true);
    // A request may cover several steps: say which one failed.
    if (stepping_ > 0) reply.mutable_error()->set_step(stepping_);
  }
}

void FluidServiceCore::step(const wire::StepRequest& request, wire::StepReply& reply) {
  if (failed_) throw RunFailure("the fluid model failed earlier");
  const int64_t count = std::max<int64_t>(1, request.steps());
  const int64_t first = request.step() - count + 1;
  // One request steps the engine locally: a step past the run's end would
  // keep it busy without bound.
  if (request.step() > last_step_) {
    throw RequestRejected("step " + std::to_string(request.step()) +
                          " requested past the run's last step " + std::to_string(last_step_));
  }
  if (first != step_ + 1 && !(request.step() == 0 && step_ == 0)) {
    throw RequestRejected("step " + std::to_string(first) + " requested after step " +
                          std::to_string(step_));
  }
  check_output_label(request.outputs().profile_label(), "outputs.profile_label");
  check_output_label(request.outputs().snapshot_label(), "outputs.snapshot_label");
  const auto start = std::chrono::steady_clock::now();
  const auto& map = request.bodies();
  const bool coupled = map.id_size() > 0;
  // Grains move every step: their states cannot wait for the end of a batch.
  if (count > 1 && (coupled || scene_.has_grains())) {
    throw RequestRejected("a request for " + std::to_string(count) +
                          " steps in a scene with grains, which exchange every step");
  }
  if (coupled) {
    const int n = map.id_size();
    if (map.x_size() != n || map.y_size() != n || map.vx_size() != n || map.vy_size() != n ||
        map.omega_size() != n || map.radius_size() != n) {
      throw RequestRejected("the boundary map's fields have different lengths");
    }
    bodies_.resize(static_cast<size_t>(n));
    for (int k = 0; k < n; ++k) {
      const fluid::SolidBody body = {map.x(k),  map.y(k),     map.vx(k),
                                     map.vy(k), map.omega(k), map.radius(k)};
      const bool finite = std::isfinite(body.x) && std::isfinite(body.y) &&
                          std::isfinite(body.vx) && std::isfinite(body.vy) &&
                          std::isfinite(body.omega) && std::isfinite(body.radius);
      if (!finite || !(body.radius > 0)) {
        throw RequestRejected("the state of grain " + std::to_string(map.id(k)) + " at step " +
                              std::to_string(request.step()) +
                              " is not finite or has no positive radius: the grains went unstable "
                              "or the message is corrupt");
      }
      // A grain a domain away from the tank, or larger than it, is no state
      // the walls allow; its cell indexes would not fit an int.
      const double length = scene_.domain().length(), height = scene_.domain().height();
      if (!(body.x >= -length && body.x <= 2 * length && body.y >= -height &&
            body.y <= 2 * height && body.radius <= std::max(length, height))) {
        throw RunFailure("the state of grain " + std::to_string(map.id(k)) + " at step " +
                         std::to_string(request.step()) + " (x = " + std::to_string(body.x) +
                         " m, y = " + std::to_string(body.y) +
                         " m, r = " + std::to_string(body.radius) +
                         " m) lies a domain away from the tank: the grains went unstable or the "
                         "message is corrupt");
      }
      bodies_[static_cast<size_t>(k)] = body;
    }
    // Step 0 places the grains; later steps move them before the fluid steps.
    stepped_ = true;
    model_->set_bodies(bodies_);
  }
  stepped_ = true;
  // Each step as if it had its own request: the engine cannot tell.
  for (int64_t next = first; next <= request.step() && request.step() > 0; ++next) {
    stepping_ = next;
    model_->step();
    step_ = next;
  }
  stepping_ = 0;
  if (coupled) {
    model_->body_loads(loads_);
    auto* forces = reply.mutable_forces();
    forces->mutable_id()->Add(map.id().begin(), map.id().end());
    for (const auto& load : loads_) {
      forces->add_fx(load.fx);
      forces->add_fy(load.fy);
      forces->add_torque(load.torque);
    }
  }
  write_outputs(request.outputs(), reply);
  // Diagnostics scan the whole lattice, gas included: only with the probes.
  if (request.outputs().probes()) {
    const fluid::FluidDiagnostics d = model_->diagnostics();
    if (!d.finite) {
      throw RunFailure("the fluid became non-finite (NaN or Inf) at step " + std::to_string(step_) +
                       ": the scene is unstable");
    }
    auto* diagnostics = reply.mutable_diagnostics();
    diagnostics->set_total_mass(d.total_mass);
    diagnostics->set_initial_mass(d.initial_mass);
    diagnostics->set_peak_velocity(d.peak_velocity);
    diagnostics->set_peak_mach(d.peak_mach);
    diagnostics->set_finite(d.finite);
  }
  reply.set_step(step_);
  reply.set_compute_seconds(
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

void FluidServiceCore::write_outputs(const wire::OutputRequest& outputs, wire::StepReply& reply) {
  const fs::path folder(folder_);
  if (outputs.probes()) {
    columns_.clear();
    model_->evaluate_probes(scene_.outputs().probes(), columns_);
    for (const auto& column : columns_) {
      auto* probe = reply.add_probes();
      probe->set_name(column.name);
      probe->set_value(column.value);
    }
  }
  if (!outputs.profile_label().empty()) {
    fs::create_directories(folder / "profiles");
    io::CsvTable table({"x", "h"}, {"m", "m"});
    for (const auto& [x, h] : model_->surface_profile()) table.add_row({x, h});
    std::string error;
    const auto path = folder / "profiles" / ("surface_" + outputs.profile_label() + ".csv");
    if (!table.write(path.string(), &error)) throw RunFailure(error);
  }
  if (!outputs.snapshot_label().empty()) {
    fs::create_directories(folder / "snapshots");
    const auto path = folder / "snapshots" / ("snapshot_" + outputs.snapshot_label() + ".png");
    if (!model_->write_snapshot_png(path.string())) {
      throw RunFailure(path.string() + ": cannot write the snapshot");
    }
  }
  if (outputs.monitor_field_stride() > 0) {
    model_->sample_fields(outputs.monitor_field_stride(), sample_);
    auto* field = reply.mutable_monitor_field();
    field->set_nx(sample_.nx);
    field->set_ny(sample_.ny);
    field->set_dx(sample_.dx);
    field->set_fill(sample_.fill.data(), sample_.fill.size());
    field->set_type(sample_.type.data(), sample_.type.size());
  }
  if (outputs.fields()) {
    fs::create_directories(folder / "fields");
    if (!series_) series_ = std::make_unique<io::PvdSeries>((folder / "fluid.pvd").string());
    char name[64];
    std::snprintf(name, sizeof name, "fluid_%08lld.vti", static_cast<long long>(step_));
    const auto path = folder / "fields" / name;
    const double time = static_cast<double>(step_) * model_->dt();
    const io::VtkFrameStamp stamp{time, time / reference_time(scene_), step_, scene_.name()};
    if (!model_->write_fields(path.string(), stamp)) {
      throw RunFailure(path.string() + ": cannot write the fields");
    }
    std::string error;
    if (!series_->add(time, path.string(), &error)) {
      throw RunFailure(error);
    }
  }
}

void FluidServiceCore::checkpoint(const wire::Checkpoint& request, wire::CheckpointReply& reply) {
  if (failed_) throw RunFailure("the fluid model failed earlier: no checkpoint");
  if (request.step() != step_) {
    throw RequestRejected("checkpoint of step " + std::to_string(request.step()) +
                          " requested after step " + std::to_string(step_));
  }
  wire::ServiceState state = service_state_header("fluid", digest_, engine_, step_, request.step());
  state.set_engine_state(model_->save_state());
  state.set_initial_mass(model_->diagnostics().initial_mass);
  save_series(series_.get(), state);
  reply.set_bytes(
      write_service_state(service_state_path_to_write(folder_, "fluid", request.step()), state));
  reply.set_step(step_);
}

wire::ServiceState FluidServiceCore::read_own_state(int64_t step) const {
  // A file that is not a state of this run is the request's fault: the model
  // is untouched.
  try {
    return read_service_state(service_state_path_to_read(folder_, "fluid", step), "fluid", digest_,
                              engine_, step);
  } catch (const BadInput& e) {
    throw RequestRejected(e.what());
  }
}

void FluidServiceCore::restore(const wire::Restore& request, wire::RestoreReply& reply) {
  if (stepped_) throw RequestRejected("restore requested after the run started");
  const wire::ServiceState state = read_own_state(request.step());
  model_->restore_state(state.engine_state());
  step_ = state.step();
  series_ = restore_series((fs::path(folder_) / "fluid.pvd").string(), state);
  reply.set_step(step_);
}

}  // namespace cosim
