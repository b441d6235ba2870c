// Runs a dry column collapse scene with the grain engine alone and writes its
// deposit analysis (issue 4, validation 5). The orchestrator's run loop does
// the same through grain_scene.h; this driver is what the aspect-ratio sweep
// (scripts/grain_collapse_sweep.py) calls, one run per process.
//
// Writes into --out: summary.json, front.csv (t, T = t/sqrt(H/g), front),
// deposit_profile.csv (x, height), final_state.csv, and with --frames a
// grains_*.vtp series with grains.pvd. Prints key=value lines.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "bad_input.h"
#include "grain_scene.h"
#include "io/csv.h"
#include "io/json.h"
#include "io/vtk.h"
#include "scene_loader.h"
#include "scene_validation.h"
#include "units.h"

namespace {

void print_help() {
  std::printf(
      "usage: grain_dry_collapse SCENE [--out DIR] [--set path=value]... [--grain-engine "
      "dem|box2d]\n"
      "                          [--aspect A] [--end-factor F] [--frames SECONDS]\n"
      "Runs a dry collapse (e.g. scenes/dry_collapse.pbtxt) with the grain engine only.\n"
      "  --aspect A      column height = A * column width; with it the run ends at\n"
      "                  F*sqrt(H/g) (F = --end-factor, default 10)\n"
      "  --frames S      write a .vtp frame every S seconds\n"
      "Exit codes: 0 done, 2 bad input, 3 failure during the run.\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::string scene_path, out_dir = "runs/dry_collapse", engine_override;
  std::vector<std::string> overrides;
  double aspect = 0, end_factor = 10, frame_interval = 0;
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= argc) {
        std::fprintf(stderr, "grain_dry_collapse: %s needs a value\n", arg.c_str());
        std::exit(2);
      }
      return argv[++k];
    };
    if (arg == "--help" || arg == "-h") {
      print_help();
      return 0;
    } else if (arg == "--out") {
      out_dir = value();
    } else if (arg == "--set") {
      overrides.push_back(value());
    } else if (arg == "--grain-engine") {
      engine_override = value();
    } else if (arg == "--aspect") {
      aspect = std::stod(value());
    } else if (arg == "--end-factor") {
      end_factor = std::stod(value());
    } else if (arg == "--frames") {
      frame_interval = std::stod(value());
    } else if (!arg.empty() && arg[0] != '-' && scene_path.empty()) {
      scene_path = arg;
    } else {
      std::fprintf(stderr, "grain_dry_collapse: unknown argument %s (see --help)\n", arg.c_str());
      return 2;
    }
  }
  if (scene_path.empty()) {
    print_help();
    return 2;
  }
  try {
    if (!engine_override.empty()) overrides.push_back("grains.engine=" + engine_override);
    cosim::LoadedScene loaded = cosim::parse_scene(scene_path, overrides);
    auto& scene = loaded.scene;
    const double gravity = scene.domain().has_gravity() ? scene.domain().gravity() : 9.81;
    if (aspect > 0) {
      const double height = aspect * scene.grains().sample().column_width();
      scene.mutable_grains()->mutable_sample()->set_column_height(height);
      scene.mutable_run()->mutable_end()->set_seconds(end_factor * std::sqrt(height / gravity));
    }
    cosim::validate_scene(loaded);
    cosim::grain::GrainSetup setup = cosim::grain::build_grain_setup(scene, loaded.directory);
    const double width = setup.column_width;
    const double height = setup.column_height;
    const double time_scale = std::sqrt(height / gravity);
    const double end = cosim::to_seconds(scene.run().end(), scene);
    std::filesystem::create_directories(out_dir);

    // Output interval 1 ms (front history); every interval is a whole number
    // of engine sub-steps.
    const int substeps = setup.substeps_for(1e-3);
    const double interval = substeps * setup.step;
    const auto intervals = static_cast<int64_t>(std::ceil(end / interval));
    const double tolerance = 0.05 * 2 * setup.mean_radius;
    std::vector<double> times, fronts;
    cosim::io::PvdSeries series(out_dir + "/grains.pvd");
    int64_t frame_every =
        frame_interval > 0 ? std::max<int64_t>(1, std::llround(frame_interval / interval)) : 0;
    cosim::grain::BodyStates states;
    auto write_frame = [&](int64_t k) {
      const std::string name = "grains_" + std::to_string(k) + ".vtp";
      std::string error;
      if (!cosim::grain::write_grain_vtp(out_dir + "/" + name, states,
                                         setup.engine->contact_force_magnitudes(), &error) ||
          !series.add(static_cast<double>(k) * interval, name, &error)) {
        throw cosim::RunFailure(error);
      }
    };
    setup.engine->read_states(states);
    if (frame_every > 0) write_frame(0);
    if (setup.gate_release_time <= 0) cosim::grain::release_gate(setup);
    for (int64_t k = 1; k <= intervals; ++k) {
      setup.engine->advance(interval, substeps);
      const double t = static_cast<double>(k) * interval;
      if (setup.gate_wall >= 0 && t >= setup.gate_release_time) cosim::grain::release_gate(setup);
      setup.engine->read_states(states);
      times.push_back(t);
      fronts.push_back(cosim::grain::front_position(states, tolerance));
      if (frame_every > 0 && k % frame_every == 0) write_frame(k);
    }
    const auto deposit = cosim::grain::analyse_deposit(states, width, tolerance);
    const double settle = cosim::grain::front_settling_time(times, fronts, deposit.runout);
    std::string error;
    cosim::io::CsvTable front_table({"t", "T", "front"});
    for (std::size_t k = 0; k < times.size(); ++k) {
      front_table.add_row({times[k], times[k] / time_scale, fronts[k]});
    }
    if (!front_table.write(out_dir + "/front.csv", &error) ||
        !cosim::grain::write_deposit_profile_csv(out_dir + "/deposit_profile.csv", states, deposit,
                                                 2 * setup.mean_radius, &error) ||
        !cosim::grain::write_final_state_csv(out_dir + "/final_state.csv", states, &error)) {
      throw cosim::RunFailure(error);
    }
    cosim::io::JsonObject summary;
    summary.set("scene", scene.name());
    summary.set("engine", setup.engine_name);
    summary.set("grains", static_cast<int64_t>(states.size()));
    summary.set("column_width_m", width);
    summary.set("column_height_m", height);
    summary.set("aspect_ratio", height / width);
    summary.set("packing_fraction", setup.packing_fraction);
    summary.set("engine_step_s", setup.step);
    summary.set("critical_time_step_s", setup.critical_time_step);
    summary.set("end_s", static_cast<double>(intervals) * interval);
    summary.set("end_T", static_cast<double>(intervals) * interval / time_scale);
    summary.set("front_m", deposit.front);
    summary.set("runout_m", deposit.runout);
    summary.set("runout_over_width", deposit.runout / width);
    summary.set("final_height_m", deposit.final_height);
    summary.set("final_height_over_height", deposit.final_height / height);
    summary.set("pile_grains", deposit.pile_count);
    summary.set("grains_outside_pile", deposit.outside_count);
    summary.set("front_settling_time_T", settle / time_scale);
    summary.set("contact_tolerance_m", tolerance);
    if (!summary.write(out_dir + "/summary.json", &error)) throw cosim::RunFailure(error);
    std::printf(
        "engine=%s grains=%zu aspect_ratio=%.4f width_m=%.5f height_m=%.5f runout_m=%.5f "
        "runout_over_width=%.4f final_height_over_height=%.4f grains_outside_pile=%d "
        "front_settling_time_T=%.3f end_T=%.3f\n",
        setup.engine_name.c_str(), states.size(), height / width, width, height, deposit.runout,
        deposit.runout / width, deposit.final_height / height, deposit.outside_count,
        settle / time_scale, static_cast<double>(intervals) * interval / time_scale);
  } catch (const cosim::BadInput& error) {
    std::fprintf(stderr, "grain_dry_collapse: %s\n", error.what());
    return 2;
  } catch (const std::invalid_argument& error) {
    std::fprintf(stderr, "grain_dry_collapse: %s\n", error.what());
    return 2;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "grain_dry_collapse: %s\n", error.what());
    return 3;
  }
  return 0;
}
