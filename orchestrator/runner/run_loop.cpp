#include "run_loop.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "bad_input.h"
#include "fluid_model.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/json.h"
#include "io/number_format.h"
#include "io/vtk.h"
#include "output_schedule.h"
#include "progress.h"
#include "run_folder.h"
#include "stability_guard.h"
#include "units.h"

namespace cosim {

namespace fs = std::filesystem;

namespace {

// probes.csv, one complete line per write and flushed, so that a run that
// stops part-way leaves every row written so far intact.
class ProbeFile {
 public:
  explicit ProbeFile(const std::string& path) : path_(path), out_(path) {
    if (!out_) throw RunFailure(path + ": cannot open for writing");
  }
  void write_row(int64_t step, double t, double T, const std::vector<fluid::ProbeColumn>& columns) {
    std::string line;
    if (!header_written_) {
      line = "step,t,T";
      for (const auto& c : columns) line += "," + c.name;
      line += "\n";
      header_written_ = true;
      column_count_ = columns.size();
    }
    if (columns.size() != column_count_) {
      throw RunFailure(path_ + ": the probe columns changed during the run");
    }
    io::append_number(line, step);
    line += ',';
    io::append_number(line, t);
    line += ',';
    io::append_number(line, T);
    for (const auto& c : columns) {
      line += ',';
      io::append_number(line, c.value);
    }
    line += '\n';
    out_ << line;
    out_.flush();
    if (!out_) throw RunFailure(path_ + ": write failed");
  }

 private:
  std::string path_;
  std::ofstream out_;
  bool header_written_ = false;
  size_t column_count_ = 0;
};

std::string fmt(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

void write_profile(const std::string& path, const std::vector<std::pair<double, double>>& profile) {
  io::CsvTable table({"x", "h"});
  for (const auto& [x, h] : profile) table.add_row({x, h});
  std::string error;
  if (!table.write(path, &error)) throw RunFailure(error);
}

void add_lattice_summary(io::JsonObject& summary, const DerivedParameters& derived) {
  if (!derived.lattice) return;
  const auto& u = *derived.lattice;
  auto& lattice = summary.object("lattice");
  lattice.set("nx", u.nx).set("ny", u.ny).set("dx_m", u.dx).set("dt_s", u.dt);
  lattice.set("tau", u.tau).set("nu_lattice", u.nu_lattice).set("g_lattice", u.g_lattice);
  lattice.set("peak_velocity_m_per_s", u.peak_velocity).set("mach_expected", u.mach);
  lattice.set("hydrostatic_density_variation", u.hydrostatic_variation);
}

int run_fluid_scene(const LoadedScene& loaded, const RunOptions& options,
                    const DerivedParameters& derived) {
  const auto& scene = loaded.scene;
  const fs::path folder(options.output_folder);
  LatticeUnits units = derived.lattice ? *derived.lattice : LatticeUnits{};
  units.gravity = scene_gravity(scene);
  units.h0 = scene.fluid().h0();
  units.rho_reference = scene.fluid().density();

  io::JsonObject summary;
  summary.set("scene", scene.name()).set("scene_file", loaded.path);
  summary.set_strings("overrides", loaded.overrides);
  add_lattice_summary(summary, derived);
  const double reference_time = cosim::reference_time(scene);
  summary.set("reference_time_s", reference_time);

  std::unique_ptr<fluid::FluidModel> model;
  try {
    model = fluid::make_fluid_model(scene, units);
  } catch (const BadInput&) {
    throw;
  }
  const double dt = model->dt();
  const OutputSchedule schedule = make_output_schedule(scene, dt);
  summary.set("model", model->description());
  summary.set("dt_s", dt).set("steps_planned", schedule.total_steps);

  std::string error;
  if (!io::write_file_atomic((folder / "scene.pbtxt").string(), scene_to_text(scene), &error)) {
    throw RunFailure(error);
  }
  if (!schedule.profiles.empty()) fs::create_directories(folder / "profiles");
  if (!schedule.snapshots.empty()) fs::create_directories(folder / "snapshots");
  std::unique_ptr<io::PvdSeries> series;
  if (schedule.field_every > 0) {
    fs::create_directories(folder / "fields");
    series = std::make_unique<io::PvdSeries>((folder / "fields.pvd").string());
  }
  ProbeFile probes((folder / "probes.csv").string());

  std::string status = "completed";
  std::string reason;
  int exit_code = kExitDone;
  ProgressDisplay progress(scene.name(), schedule.total_steps, options.show_progress);
  std::vector<fluid::ProbeColumn> columns;
  fluid::FluidDiagnostics diagnostics = model->diagnostics();
  const double initial_mass = diagnostics.total_mass;
  int64_t step = 0;

  auto write_outputs = [&](int64_t s) {
    const double t = static_cast<double>(s) * dt;
    const double T = t / reference_time;
    if (schedule.probe_due(s)) {
      diagnostics = model->diagnostics();
      if (!diagnostics.finite) {
        throw RunFailure("the fluid became non-finite (NaN or Inf) at step " + std::to_string(s) +
                         ", T = " + fmt("%.4g", T) + ": the scene is unstable");
      }
      columns.clear();
      model->evaluate_probes(scene.outputs().probes(), columns);
      probes.write_row(s, t, T, columns);
    }
    if (auto it = schedule.profiles.find(s); it != schedule.profiles.end()) {
      write_profile((folder / "profiles" / ("surface_" + it->second + ".csv")).string(),
                    model->surface_profile());
    }
    if (auto it = schedule.snapshots.find(s); it != schedule.snapshots.end()) {
      const std::string path =
          (folder / "snapshots" / ("snapshot_" + it->second + ".png")).string();
      if (!model->write_snapshot_png(path)) throw RunFailure(path + ": cannot write snapshot");
    }
    if (series && schedule.field_due(s)) {
      char name[64];
      std::snprintf(name, sizeof name, "fluid_%08lld.vti", static_cast<long long>(s));
      const std::string path = (folder / "fields" / name).string();
      if (!model->write_fields(path)) throw RunFailure(path + ": cannot write fields");
      if (!series->add(t, path, &error)) throw RunFailure(error);
    }
  };

  try {
    write_outputs(0);
    for (step = 1; step <= schedule.total_steps; ++step) {
      model->step();
      write_outputs(step);
      const double T = static_cast<double>(step) * dt / reference_time;
      progress.update(step, T,
                      "mass drift " +
                          fmt("%.1e", (diagnostics.total_mass - initial_mass) /
                                          (initial_mass != 0 ? initial_mass : 1)) +
                          " Ma " + fmt("%.3f", diagnostics.peak_mach));
    }
    step = schedule.total_steps;
  } catch (const std::exception& e) {
    status = "failed";
    reason = e.what();
    exit_code = kExitRunFailure;
  }
  const double wall = progress.elapsed_seconds();
  progress.finish(exit_code == kExitDone
                      ? "done in " + format_duration(wall)
                      : "FAILED at step " + std::to_string(step) + ": " + reason);

  diagnostics = model->diagnostics();
  summary.set("status", status);
  if (!reason.empty()) summary.set("failure", reason);
  const int64_t steps_done = std::min(step, schedule.total_steps);
  summary.set("steps", steps_done);
  summary.set("t_end_s", static_cast<double>(steps_done) * dt);
  summary.set("T_end", static_cast<double>(steps_done) * dt / reference_time);
  summary.set("wall_time_s", wall);
  summary.set("steps_per_second", wall > 0 ? static_cast<double>(steps_done) / wall : 0.0);
  auto& conservation = summary.object("conservation");
  conservation.set("initial_mass_kg_per_m", initial_mass);
  conservation.set("final_mass_kg_per_m", diagnostics.total_mass);
  conservation.set(
      "relative_mass_drift",
      initial_mass != 0 ? (diagnostics.total_mass - initial_mass) / initial_mass : 0.0);
  auto& facts = summary.object("fluid");
  for (const auto& [key, value] : model->summary_facts()) facts.set(key, value);
  if (!summary.write((folder / "summary.json").string(), &error)) {
    std::fprintf(stderr, "error: %s\n", error.c_str());
    return kExitRunFailure;
  }
  if (exit_code != kExitDone) std::fprintf(stderr, "error: %s\n", reason.c_str());
  return exit_code;
}

}  // namespace

int run_scene(const LoadedScene& loaded, const RunOptions& options) {
  const DerivedParameters derived = derive_parameters(loaded);
  if (loaded.scene.has_grains()) {
    throw BadInput(loaded.locate("grains") +
                   ": grains: scenes with grains do not run yet (the grain and coupling "
                   "layers have not landed); `cosim check` validates them");
  }
  prepare_run_folder(options.output_folder);
  return run_fluid_scene(loaded, options, derived);
}

}  // namespace cosim
