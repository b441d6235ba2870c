#include "grain_service_core.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "bad_input.h"
#include "checkpoint_file.h"
#include "io/png_image.h"
#include "sub_step_count.h"
#include "units.h"

namespace cosim {

namespace fs = std::filesystem;

namespace {

// Two discs touch for the deposit analysis when their gap is below this
// fraction of the mean radius: the spring-dashpot overlap is ~1% of a
// diameter, and Box2D keeps a slop of 0.005 of its unit length.
constexpr double kTouchToleranceRadii = 0.05;

void copy_states(const grain::BodyStates& states, wire::BoundaryMap& map) {
  map.Clear();
  map.mutable_id()->Add(states.id.begin(), states.id.end());
  map.mutable_x()->Add(states.x.begin(), states.x.end());
  map.mutable_y()->Add(states.y.begin(), states.y.end());
  map.mutable_angle()->Add(states.angle.begin(), states.angle.end());
  map.mutable_vx()->Add(states.vx.begin(), states.vx.end());
  map.mutable_vy()->Add(states.vy.begin(), states.vy.end());
  map.mutable_omega()->Add(states.omega.begin(), states.omega.end());
  map.mutable_radius()->Add(states.radius.begin(), states.radius.end());
}

}  // namespace

GrainServiceCore::GrainServiceCore(const LoadedScene& loaded, std::string run_folder)
    : scene_(loaded.scene),
      digest_(scene_digest(loaded.scene)),
      folder_(std::move(run_folder)),
      setup_(grain::build_grain_setup(loaded.scene, loaded.directory)),
      wet_(loaded.scene.has_fluid()) {
  if (wet_) {
    dt_ = derive_lattice_units(scene_).dt;
    substeps_ = setup_.substeps_for(dt_);
  } else {
    substeps_ = setup_.fixed_substeps > 0 ? setup_.fixed_substeps : grain::kDryFrameSubsteps;
    dt_ = setup_.step * substeps_;
  }
  has_gate_ = setup_.gate_wall >= 0;
  setup_.engine->read_states(states_);
}

void GrainServiceCore::handle(const wire::Request& request, wire::Reply& reply) {
  reply.Clear();
  try {
    switch (request.body_case()) {
      case wire::Request::kHello: {
        const std::string mismatch = hello_mismatch(request.hello(), digest_, setup_.engine_name);
        if (!mismatch.empty()) {
          reply.mutable_error()->set_message("grain service: " + mismatch);
          return;
        }
        auto* hello = reply.mutable_hello();
        hello->set_protocol_version(wire::PROTOCOL_CURRENT);
        hello->set_scene_digest(digest_);
        hello->set_engine(setup_.engine_name);
        hello->set_role("grain");
        hello->set_dt(dt_);
        hello->set_bodies(static_cast<int32_t>(setup_.engine->body_count()));
        return;
      }
      case wire::Request::kStep:
        step(request.step(), *reply.mutable_step());
        return;
      case wire::Request::kFinish:
        finish(*reply.mutable_finish());
        return;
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
        reply.mutable_error()->set_message("grain service: empty request");
        return;
    }
  } catch (const RequestRejected& e) {
    // The engine has not acted on it: the service goes on.
    reply.Clear();
    reply.mutable_error()->set_message(std::string("grain service: request rejected: ") + e.what());
  } catch (const std::exception& e) {
    failed_ = true;
    reply.Clear();
    reply.mutable_error()->set_message(std::string("grain service: ") + e.what());
    reply.mutable_error()->set_fatal(true);
  }
}

void GrainServiceCore::step(const wire::StepRequest& request, wire::StepReply& reply) {
  if (failed_) throw RunFailure("the grain engine failed earlier");
  if (request.step() != step_ + 1 && !(request.step() == 0 && step_ == 0)) {
    throw RequestRejected("step " + std::to_string(request.step()) + " requested after step " +
                          std::to_string(step_));
  }
  check_output_label(request.outputs().profile_label(), "outputs.profile_label");
  check_output_label(request.outputs().snapshot_label(), "outputs.snapshot_label");
  const auto start = std::chrono::steady_clock::now();
  if (request.step() > 0) {
    const auto& loads = request.loads();
    if (loads.id_size() > 0) {
      const size_t n = setup_.engine->body_count();
      if (static_cast<size_t>(loads.id_size()) != n || loads.fx_size() != loads.id_size() ||
          loads.fy_size() != loads.id_size() || loads.torque_size() != loads.id_size()) {
        throw RequestRejected("the loads name " + std::to_string(loads.id_size()) +
                              " bodies, the " + "engine has " + std::to_string(n));
      }
      // A non-finite load would carry a grain to a non-finite position, which
      // the contact search cannot place in a cell: refuse it here, named.
      for (int k = 0; k < loads.id_size(); ++k) {
        const struct {
          const char* name;
          double value;
        } parts[] = {{"fx", loads.fx(k)}, {"fy", loads.fy(k)}, {"torque", loads.torque(k)}};
        for (const auto& part : parts) {
          if (!std::isfinite(part.value)) {
            throw RequestRejected("the hydrodynamic load on grain " + std::to_string(loads.id(k)) +
                                  " is not finite (" + part.name + " = " +
                                  std::to_string(part.value) + ") at step " +
                                  std::to_string(request.step()) +
                                  ": the fluid went unstable or the message is corrupt");
          }
        }
      }
      load_x_.assign(loads.fx().begin(), loads.fx().end());
      load_y_.assign(loads.fy().begin(), loads.fy().end());
      load_torque_.assign(loads.torque().begin(), loads.torque().end());
      setup_.engine->set_external_loads(load_x_, load_y_, load_torque_);
    }
    stepped_ = true;
    // The gate opens at the start of the first step that begins at or after
    // the release time (integer steps: no time is accumulated).
    const double step_start = static_cast<double>(request.step() - 1) * dt_;
    if (setup_.gate_wall >= 0 && step_start >= setup_.gate_release_time) {
      grain::release_gate(setup_);
    }
    setup_.engine->advance(dt_, substeps_);
    step_ = request.step();
    setup_.engine->read_states(states_);
    // A grain a domain away from the tank went through a wall: the walls
    // hold every state the loads of a stable fluid can give, and the outputs
    // (deposit bins, the fluid's cells) index by position.
    const double length = scene_.domain().length(), height = scene_.domain().height();
    for (size_t i = 0; i < states_.size(); ++i) {
      if (!std::isfinite(states_.x[i]) || !std::isfinite(states_.y[i])) {
        throw RunFailure("grain " + std::to_string(states_.id[i]) + " became non-finite at step " +
                         std::to_string(step_));
      }
      if (!(states_.x[i] >= -length && states_.x[i] <= 2 * length && states_.y[i] >= -height &&
            states_.y[i] <= 2 * height)) {
        throw RunFailure("grain " + std::to_string(states_.id[i]) + " left the tank at step " +
                         std::to_string(step_) + " (x = " + std::to_string(states_.x[i]) +
                         " m, y = " + std::to_string(states_.y[i]) +
                         " m): the grains went unstable or the loads are corrupt");
      }
    }
  }
  stepped_ = true;
  // Dry scenes send bodies only when a monitoring frame is due (the stride is
  // the orchestrator's "frame due" signal; grains need no field).
  if (wet_ || request.outputs().monitor_field_stride() > 0)
    copy_states(states_, *reply.mutable_bodies());
  write_outputs(request.outputs(), reply);
  reply.set_step(step_);
  reply.set_compute_seconds(
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

double GrainServiceCore::kinetic_energy() const {
  const double density = scene_.grains().material().density();
  double energy = 0;
  for (size_t i = 0; i < states_.size(); ++i) {
    const double r = states_.radius[i];
    const double mass = density * M_PI * r * r;
    energy += 0.5 * mass * (states_.vx[i] * states_.vx[i] + states_.vy[i] * states_.vy[i]) +
              0.25 * mass * r * r * states_.omega[i] * states_.omega[i];
  }
  return energy;
}

void GrainServiceCore::write_outputs(const wire::OutputRequest& outputs, wire::StepReply& reply) {
  const fs::path folder(folder_);
  const double tolerance = kTouchToleranceRadii * setup_.mean_radius;
  if (outputs.probes()) {
    const double front = grain::front_position(states_, tolerance);
    front_times_.push_back(static_cast<double>(step_) * dt_);
    fronts_.push_back(front);
    const double energy = kinetic_energy();
    auto add = [&](const char* name, double value) {
      auto* probe = reply.add_probes();
      probe->set_name(name);
      probe->set_value(value);
    };
    add("grains_front", front);
    add("grains_kinetic_energy", energy);
    // Mean grain velocity: the settling speed of a single grain, the bulk
    // motion of a column.
    double vx = 0, vy = 0;
    for (size_t i = 0; i < states_.size(); ++i) {
      vx += states_.vx[i];
      vy += states_.vy[i];
    }
    const double count = std::max<double>(1.0, static_cast<double>(states_.size()));
    add("grains_mean_vx", vx / count);
    add("grains_mean_vy", vy / count);
    reply.mutable_diagnostics()->set_kinetic_energy(energy);
    reply.mutable_diagnostics()->set_finite(true);
  }
  if (!outputs.profile_label().empty() && !wet_) {
    fs::create_directories(folder / "profiles");
    const auto deposit = grain::analyse_deposit(states_, setup_.column_width, tolerance);
    std::string error;
    const auto path = folder / "profiles" / ("deposit_" + outputs.profile_label() + ".csv");
    if (!grain::write_deposit_profile_csv(path.string(), states_, deposit, setup_.mean_radius,
                                          &error)) {
      throw RunFailure(error);
    }
  }
  if (!outputs.snapshot_label().empty() && !wet_) {
    // Dry scenes: the grains alone, side view, 4 pixels per mean radius.
    fs::create_directories(folder / "snapshots");
    const double pixels_per_metre = 4.0 / setup_.mean_radius;
    const int width = std::max(16, static_cast<int>(scene_.domain().length() * pixels_per_metre));
    const int height = std::max(16, static_cast<int>(scene_.domain().height() * pixels_per_metre));
    io::RgbImage image(width, height, {250, 248, 240});
    for (size_t i = 0; i < states_.size(); ++i) {
      image.fill_circle(states_.x[i] * pixels_per_metre,
                        height - 1 - states_.y[i] * pixels_per_metre,
                        states_.radius[i] * pixels_per_metre, {150, 105, 60});
    }
    std::string error;
    const auto path = folder / "snapshots" / ("snapshot_" + outputs.snapshot_label() + ".png");
    if (!image.write_png(path.string(), &error)) throw RunFailure(error);
  }
  if (outputs.fields()) {
    fs::create_directories(folder / "fields");
    if (!series_) series_ = std::make_unique<io::PvdSeries>((folder / "grains.pvd").string());
    char name[64];
    std::snprintf(name, sizeof name, "grains_%08lld.vtp", static_cast<long long>(step_));
    const auto path = folder / "fields" / name;
    std::string error;
    const double time = static_cast<double>(step_) * dt_;
    const io::VtkFrameStamp stamp{time, time / reference_time(scene_), step_, scene_.name()};
    if (!grain::write_grain_vtp(path.string(), states_, setup_.engine->contact_force_magnitudes(),
                                stamp, &error) ||
        !series_->add(time, path.string(), &error) ||
        !grain::append_grain_frame_csv((folder / "grains.csv").string(), states_, stamp, &error)) {
      throw RunFailure(error);
    }
  }
}

void GrainServiceCore::finish(wire::FinishReply& reply) {
  // The states of a failed step are no deposit: its positions may lie
  // anywhere, and the analysis indexes bins by them.
  if (failed_) throw RunFailure("the grain engine failed earlier: nothing to finish");
  const fs::path folder(folder_);
  const double tolerance = kTouchToleranceRadii * setup_.mean_radius;
  auto fact = [&](const std::string& key, const std::string& value) {
    auto* f = reply.add_facts();
    f->set_key(key);
    f->set_value(value);
  };
  auto number = [](double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.10g", v);
    return std::string(buffer);
  };
  std::string error;
  if (!grain::write_final_state_csv((folder / "final_state.csv").string(), states_, &error)) {
    throw RunFailure(error);
  }
  fact("engine", setup_.engine_name);
  fact("grains", std::to_string(states_.size()));
  fact("dem_step_s", number(setup_.step));
  fact("dem_critical_step_s", number(setup_.critical_time_step));
  fact("substeps_per_coupling_step", std::to_string(substeps_));
  fact("packing_fraction", number(setup_.packing_fraction));
  fact("column_width_m", number(setup_.column_width));
  fact("column_height_m", number(setup_.column_height));
  if (!wet_) {
    const auto deposit = grain::analyse_deposit(states_, setup_.column_width, tolerance);
    // A run finished before any probe row still has its present front.
    if (fronts_.empty()) {
      front_times_.push_back(static_cast<double>(step_) * dt_);
      fronts_.push_back(deposit.front);
    }
    if (!grain::write_deposit_profile_csv((folder / "deposit_profile.csv").string(), states_,
                                          deposit, setup_.mean_radius, &error)) {
      throw RunFailure(error);
    }
    const double time_scale = std::sqrt(setup_.column_height / scene_gravity(scene_));  // sqrt(H/g)
    fact("runout_m", number(deposit.runout));
    fact("deposit_front_m", number(deposit.front));
    fact("deposit_height_m", number(deposit.final_height));
    fact("grains_outside_pile", std::to_string(deposit.outside_count));
    fact("front_settling_time_sqrt_H_over_g",
         number(grain::front_settling_time(front_times_, fronts_, deposit.runout) / time_scale));
  }
}

void GrainServiceCore::checkpoint(const wire::Checkpoint& request, wire::CheckpointReply& reply) {
  if (failed_) throw RunFailure("the grain engine failed earlier: no checkpoint");
  if (request.step() != step_) {
    throw RequestRejected("checkpoint of step " + std::to_string(request.step()) +
                          " requested after step " + std::to_string(step_));
  }
  wire::ServiceState state =
      service_state_header("grain", digest_, setup_.engine_name, step_, request.step());
  state.set_engine_state(setup_.engine->save_state());
  state.set_gate_released(has_gate_ && setup_.gate_wall < 0);
  state.mutable_front_times()->Add(front_times_.begin(), front_times_.end());
  state.mutable_fronts()->Add(fronts_.begin(), fronts_.end());
  save_series(series_.get(), state);
  reply.set_bytes(
      write_service_state(service_state_path_to_write(folder_, "grain", request.step()), state));
  reply.set_step(step_);
}

wire::ServiceState GrainServiceCore::read_own_state(int64_t step) const {
  // A file that is not a state of this run is the request's fault: the
  // engine is untouched.
  try {
    return read_service_state(service_state_path_to_read(folder_, "grain", step), "grain", digest_,
                              setup_.engine_name, step);
  } catch (const BadInput& e) {
    throw RequestRejected(e.what());
  }
}

void GrainServiceCore::restore(const wire::Restore& request, wire::RestoreReply& reply) {
  if (stepped_) throw RequestRejected("restore requested after the run started");
  const wire::ServiceState state = read_own_state(request.step());
  // The engine's walls must match the saved ones before its state goes in.
  if (state.gate_released()) grain::release_gate(setup_);
  setup_.engine->restore_state(state.engine_state());
  step_ = state.step();
  front_times_.assign(state.front_times().begin(), state.front_times().end());
  fronts_.assign(state.fronts().begin(), state.fronts().end());
  series_ = restore_series((fs::path(folder_) / "grains.pvd").string(), state);
  std::string error;
  if (!grain::cut_grain_frames_csv((fs::path(folder_) / "grains.csv").string(), step_, &error)) {
    throw RunFailure(error);
  }
  setup_.engine->read_states(states_);
  reply.set_step(step_);
}

}  // namespace cosim
