// orchestrator: validates scenes and runs them, driving the fluid and grain
// participants in lockstep: services in other processes (the default; the
// launcher starts them and passes their endpoints) or their cores in this
// process (--in-process). scripts/cosim is the user-facing launcher around it
// (it bootstraps and builds first).
//
// Exit codes: 0 done, 2 bad input (nothing written), 3 failure during a run,
// 130 interrupted (SIGINT or SIGTERM; summary.json says "interrupted").
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "accuracy_choice.h"
#include "bad_input.h"
#include "curve.h"
#include "disk_estimate.h"
#include "endpoint_form.h"
#include "in_process_participant.h"
#include "lockstep.h"
#include "monitor_publisher.h"
#include "remote_participant.h"
#include "request_deadline.h"
#include "request_gate.h"
#include "results_listing.h"
#include "run_folder.h"
#include "scene_loader.h"
#include "slab_plan_from_scene.h"
#include "stability_guard.h"
#include "stop_signal.h"
#include "units.h"
#include "version.h"

namespace {

constexpr const char* kUsage = R"(usage:
  orchestrator check    SCENE [--out DIR] [--set path=value]... [--accuracy 1%|3%|10%]
                        [--fluid-ranks N]
  orchestrator run      SCENE [--out DIR] [--set path=value]... [--grain-engine dem|box2d|lammps]
                        [--accuracy 1%|3%|10%]
                        [--fluid-endpoint E] [--grain-endpoint E] [--in-process] [--quiet]
                        [--monitor E] [--monitor-remote] [--monitor-key FILE] [--resume DIR]
                        [--allow-unstable]
  orchestrator services SCENE [--set path=value]... [--accuracy 1%|3%|10%]
  orchestrator run-folder SCENE [--out DIR] [--resume DIR] [--set path=value]...
  orchestrator accuracy-overrides SCENE --accuracy 1%|3%|10% [--set path=value]...
  orchestrator curve-keypair
  orchestrator --version

check     validates a scene and prints the derived lattice, DEM and memory figures
          (with --accuracy, first the choice and why) and the disk the run will write
          into DIR (--out); refuses (exit 2) when DIR's disk has not that much free.
          With --fluid-ranks N, also the fluid's slabs along x for N MPI ranks (sized
          by the initial liquid): columns, cells and memory per rank, halo bytes per step.
run       runs a scene and writes its outputs into DIR (default runs/<scene name>/).
services  prints the services the scene needs, one a line: fluid, grain.
run-folder
          prints the folder a run writes into (the launcher gives it to the services,
          and writes summary.json there should the orchestrator die without writing it).
accuracy-overrides
          prints the --set assignments --accuracy chooses, one a line (the launcher
          passes them to the services); the choice and why go to stderr.
curve-keypair
          prints a fresh CURVE key pair, public then secret key (Z85), for the
          launcher: over tcp the services and the orchestrator authenticate each
          other with a pair per run, given in the environment (docs/security.md).

--set path=value       override any scalar field, e.g. --set fluid.resolution.mach=0.05
                       or --set outputs.probes[0].x=0.2; enum values by name. An index
                       one past the end of a list appends an entry (--set
                       outputs.probes[4].name=gauge8 adds a fifth probe; further --set
                       lines on [4] fill it in).
--grain-engine NAME    same as --set grains.engine=NAME
--accuracy 1%|3%|10%   the cheapest resolution, precision and collision operator (and
                       grain boundary scheme) that the speed/accuracy sweep found within
                       this error on this kind of scene (docs/models.md); your --set wins
--accuracy-table FILE  the sweep's choices (default docs/figures/accuracy_choices.csv)
--fluid-endpoint E     where the fluid service listens (ipc://PATH or tcp://HOST:PORT)
--grain-endpoint E     where the grain service listens
--in-process           run the services' cores in this process instead
--resume DIR           continue the run in DIR from its last complete checkpoint (the scene
                       sets run.checkpoint_interval); give the same scene and --set
                       overrides; probes.csv and the field series continue, summary.json
                       covers the whole run (docs/checkpoints.md)
--quiet                no progress display
--allow-unstable       run a scene the stability guard refuses (its refusals become
                       warnings; the runtime detector still stops a blow-up): for mapping
                       where the methods fail, as scripts/coupled_stability_map.py does
--stop-with-parent     end the run (as on SIGTERM) when the parent process ends
--monitor E            publish live frames on ZeroMQ endpoint E (also on when the scene
                       has a monitoring block; default tcp://127.0.0.1:5570); watch with
                       client/ programs (docs/monitoring.md)
--monitor-remote       allow a monitor endpoint that is not loopback or ipc
--monitor-key FILE     encrypt the monitor stream with CURVE, the secret key in FILE
                       (cosim_monitor --keygen makes a pair; viewers give --server-key)

scripts/cosim starts the services a scene needs and passes their endpoints; a
service that stops answering (no heartbeat for 1.5 s) ends the run with code 3.

Exit codes: 0 done, 2 bad input (the message names file, line and field), 3 run failure,
130 interrupted (SIGINT or SIGTERM).
)";

struct CommandLine {
  std::string command;
  std::string scene;
  std::string out;
  std::vector<std::string> overrides;
  std::string fluid_endpoint;
  std::string grain_endpoint;
  bool in_process = false;
  bool quiet = false;
  bool allow_unstable = false;
  std::string monitor_endpoint;
  bool monitor_remote = false;
  bool stop_with_parent = false;
  std::string monitor_key_file;
  std::string resume;
  std::string accuracy;
  std::string accuracy_table = "docs/figures/accuracy_choices.csv";
  int fluid_ranks = 0;  // 0: not given
};

CommandLine parse_command_line(int argc, char** argv) {
  CommandLine cl;
  std::vector<std::string> args(argv + 1, argv + argc);
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    // An empty value is a mistake (an unset shell variable), never "the
    // default": an empty --out once meant runs/<name>/ in the current folder.
    auto value = [&](const char* flag) {
      if (i + 1 >= args.size()) throw cosim::BadInput(std::string(flag) + " needs a value");
      if (args[i + 1].empty()) throw cosim::BadInput(std::string(flag) + ": the value is empty");
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      cl.command = "help";
      return cl;
    } else if (a == "--version") {
      cl.command = "version";
      return cl;
    } else if (a == "--set") {
      cl.overrides.push_back(value("--set"));
    } else if (a.rfind("--set=", 0) == 0) {
      if (a.size() == 6) throw cosim::BadInput("--set: the value is empty");
      cl.overrides.push_back(a.substr(6));
    } else if (a == "--out") {
      cl.out = value("--out");
    } else if (a == "--grain-engine") {
      cl.overrides.push_back("grains.engine=" + value("--grain-engine"));
    } else if (a == "--fluid-endpoint") {
      cl.fluid_endpoint = value("--fluid-endpoint");
    } else if (a == "--grain-endpoint") {
      cl.grain_endpoint = value("--grain-endpoint");
    } else if (a == "--resume") {
      cl.resume = value("--resume");
    } else if (a == "--accuracy") {
      cl.accuracy = value("--accuracy");
    } else if (a == "--accuracy-table") {
      cl.accuracy_table = value("--accuracy-table");
    } else if (a == "--fluid-ranks") {
      // The launcher's rule for --grain-ranks: 1 to 9999, digits only.
      const std::string n = value("--fluid-ranks");
      const bool digits =
          n.size() <= 4 && n[0] != '0' && n.find_first_not_of("0123456789") == std::string::npos;
      if (!digits)
        throw cosim::BadInput("--fluid-ranks " + n + ": give a number of ranks from 1 to 9999");
      cl.fluid_ranks = std::stoi(n);
    } else if (a == "--in-process") {
      cl.in_process = true;
    } else if (a == "--transport") {
      throw cosim::BadInput(
          "--transport is an option of scripts/cosim; give the orchestrator "
          "--fluid-endpoint and --grain-endpoint");
    } else if (a == "--quiet") {
      cl.quiet = true;
    } else if (a == "--allow-unstable") {
      cl.allow_unstable = true;
    } else if (a == "--monitor") {
      cl.monitor_endpoint = value("--monitor");
    } else if (a == "--stop-with-parent") {
      cl.stop_with_parent = true;
    } else if (a == "--monitor-remote") {
      cl.monitor_remote = true;
    } else if (a == "--monitor-key") {
      cl.monitor_key_file = value("--monitor-key");
    } else if (a.rfind("--", 0) == 0) {
      throw cosim::BadInput("unknown option " + a + " (see --help)");
    } else if (cl.command.empty()) {
      cl.command = a;
    } else if (cl.scene.empty()) {
      cl.scene = a;
    } else {
      throw cosim::BadInput("unexpected argument " + a + " (see --help)");
    }
  }
  if (cl.command.empty()) throw cosim::BadInput("no command given (see --help)");
  if (cl.command == "curve-keypair") {
    if (!cl.scene.empty()) throw cosim::BadInput("curve-keypair takes no scene");
    return cl;
  }
  if (cl.command != "check" && cl.command != "run" && cl.command != "services" &&
      cl.command != "run-folder" && cl.command != "accuracy-overrides") {
    throw cosim::BadInput("unknown command '" + cl.command +
                          "' (choose check, run, services, run-folder or accuracy-overrides)");
  }
  if (cl.command == "accuracy-overrides" && cl.accuracy.empty()) {
    throw cosim::BadInput("accuracy-overrides: give --accuracy 1%, 3% or 10%");
  }
  if (cl.scene.empty()) throw cosim::BadInput(cl.command + ": no scene file given");
  if (cl.fluid_ranks > 0 && cl.command != "check") {
    throw cosim::BadInput(
        "--fluid-ranks: the fluid service runs on one process so far; `check SCENE "
        "--fluid-ranks N` prints the decomposition it would use");
  }
  // A service's heartbeat listens on the port after its own, so a service
  // port stops one short of the last.
  for (const auto& [flag, endpoint, max_port] :
       {std::tuple{"--monitor", cl.monitor_endpoint, 65535},
        std::tuple{"--fluid-endpoint", cl.fluid_endpoint, 65534},
        std::tuple{"--grain-endpoint", cl.grain_endpoint, 65534}}) {
    if (endpoint.empty()) continue;
    const std::string problem =
        cosim::endpoint_form_problem(endpoint, max_port, std::string(flag) == "--monitor");
    if (!problem.empty()) throw cosim::BadInput(std::string(flag) + ": " + problem);
  }
  if (!cl.resume.empty() && !cl.out.empty() &&
      std::filesystem::path(cl.resume).lexically_normal() !=
          std::filesystem::path(cl.out).lexically_normal()) {
    throw cosim::BadInput("--resume " + cl.resume + " continues the run in that folder: --out " +
                          cl.out + " cannot differ");
  }
  return cl;
}

// The fluid's slabs for `ranks` MPI ranks (slab_plan_from_scene.h), planned
// before check prints anything, so that a refusal comes alone.
cosim::fluid::decomposition::SlabPlan plan_fluid_ranks(const cosim::LoadedScene& loaded,
                                                       int ranks) {
  const cosim::DerivedParameters d = cosim::derive_parameters(loaded);
  if (!d.lattice)
    throw cosim::BadInput("--fluid-ranks: the scene has no lattice Boltzmann fluid to decompose");
  const double bytes_per_cell =
      d.memory_bytes / (static_cast<double>(d.lattice->nx) * d.lattice->ny);
  try {
    return cosim::fluid::slab_plan_from_scene(loaded.scene, ranks, bytes_per_cell);
  } catch (const std::invalid_argument& e) {
    throw cosim::BadInput("--fluid-ranks " + std::to_string(ranks) + ": " + e.what());
  }
}

void print_fluid_ranks(const cosim::fluid::decomposition::SlabPlan& plan) {
  const size_t ranks = plan.blocks.size();
  int64_t liquid = 0;
  for (const auto& block : plan.blocks) liquid += block.liquid_cells;
  std::printf(
      "fluid ranks: %d %s along x%s, sized by the %lld liquid and interface cells of the "
      "initial state (largest slab over the mean: %.3f)\n",
      static_cast<int>(ranks), ranks == 1 ? "slab" : "slabs",
      plan.periodic_x ? " (periodic: the last and the first are neighbours)" : "",
      static_cast<long long>(liquid), plan.liquid_imbalance);
  for (size_t k = 0; k < plan.blocks.size(); ++k) {
    const auto& b = plan.blocks[k];
    std::printf(
        "  rank %zu: columns [%d, %d) (%d), %lld cells, %lld liquid, memory %.1f MiB, halo "
        "%lld bytes in %lld messages sent per step\n",
        k, b.x_begin, b.x_end, b.width(), static_cast<long long>(b.cells),
        static_cast<long long>(b.liquid_cells), b.memory_bytes / (1024.0 * 1024.0),
        static_cast<long long>(b.halo_bytes_sent_per_step),
        static_cast<long long>(b.halo_messages_sent_per_step));
  }
  std::printf("halo per step: %lld bytes in %lld messages (every rank's sends)\n",
              static_cast<long long>(plan.halo_bytes_per_step),
              static_cast<long long>(plan.halo_messages_per_step));
}

void print_check(const cosim::LoadedScene& loaded,
                 const std::optional<cosim::fluid::decomposition::SlabPlan>& fluid_plan) {
  const auto& scene = loaded.scene;
  const cosim::DerivedParameters d = cosim::derive_parameters(loaded);
  std::printf("scene: %s (%s)\n", scene.name().c_str(), loaded.path.c_str());
  std::printf("domain: %g m x %g m, gravity %g m/s^2\n", scene.domain().length(),
              scene.domain().height(), cosim::scene_gravity(scene));
  std::printf("end: t = %g s (T = %g with sqrt(h0/g) = %g s)\n", d.end_seconds,
              d.end_seconds / cosim::reference_time(scene), cosim::reference_time(scene));
  if (d.lattice) {
    const auto& u = *d.lattice;
    std::printf("lattice: %d x %d cells, dx = %.6g m, dt = %.6g s, %lld steps\n", u.nx, u.ny, u.dx,
                u.dt, static_cast<long long>(d.fluid_steps));
    std::printf("relaxation: tau = %.6g, lattice viscosity = %.6g, lattice gravity = %.6g\n", u.tau,
                u.nu_lattice, u.g_lattice);
    std::printf(
        "expected peak velocity: %.4g m/s (%s), Mach = %.4g\n", u.peak_velocity,
        scene.fluid().resolution().has_peak_velocity() ? "given" : "2*sqrt(g*h0), dry-bed front",
        u.mach);
    std::printf("hydrostatic density variation over h0: %.4g%%\n", 100 * u.hydrostatic_variation);
    std::printf("memory estimate: %.1f MiB\n", d.memory_bytes / (1024.0 * 1024.0));
    if (fluid_plan) print_fluid_ranks(*fluid_plan);
  } else if (scene.has_fluid()) {
    std::printf("fluid: shallow-water model, %d cells\n", scene.fluid().shallow_water_cells());
  }
  if (d.has_grains) {
    std::printf("grains: engine %s, smallest radius %.4g m\n", scene.grains().engine().c_str(),
                d.smallest_radius);
    if (!d.grain_sizes_exact) {
      std::printf(
          "grains: a generated sample, judged by its distribution (d_min, mid diameter, "
          "column height); the run's exact steps are in its summary.json\n");
    }
    const char* per = d.lattice ? "fluid step" : "frame";
    if (d.box2d) {
      std::printf("Box2D: step %.4g s (its rule: %.4g s), %d sub-steps per %s\n", d.dem_dt,
                  d.grain_rule_step, d.dem_substeps, per);
    } else {
      std::printf(
          "DEM: critical step %.4g s, step %.4g s (%.3g of critical, allowed %.3g), "
          "%d sub-steps per %s\n",
          d.dem_critical_dt, d.dem_dt, d.dem_dt / d.dem_critical_dt, d.dem_dt_fraction,
          d.dem_substeps, per);
    }
    if (d.lattice) {
      std::printf(
          "hydraulic radius factor kappa = %.4g (%.3g fluid cells between the smallest "
          "touching grains)\n",
          d.hydraulic_radius_factor, d.fluid_gap_cells);
    } else {
      std::printf("%s steps: %lld\n", d.box2d ? "Box2D" : "DEM",
                  static_cast<long long>(d.dem_steps));
    }
  }
}

// The services of a scene, each behind its endpoint. Connecting does not wait:
// the handshake does, so that a scene refused before it costs no time.
cosim::Participants make_remote_participants(const cosim::LoadedScene& loaded,
                                             const CommandLine& cl) {
  cosim::Participants participants;
  // The launcher's session token: every request carries it, and the services
  // serve no other peer.
  const std::string session_token = cosim::transport::take_session_token_from_environment();
  // Over tcp, the launcher's CURVE keys: the services admit only this client.
  const auto curve = cosim::transport::CurveClientEnvironment::take();
  auto remote = [&](const char* role, const std::string& endpoint) {
    if (endpoint.empty()) {
      throw cosim::BadInput(std::string("run: the scene needs the ") + role + " service: give --" +
                            role + "-endpoint (scripts/cosim starts the services) or --in-process");
    }
    cosim::transport::Liveness liveness;
    const auto deadlines = cosim::transport::request_deadlines(loaded, role);
    liveness.step_reply_deadline = deadlines.step;
    liveness.other_reply_deadline = deadlines.other;
    return std::make_unique<cosim::transport::RemoteParticipant>(
        role, endpoint, liveness, session_token, curve.for_role(role));
  };
  if (loaded.scene.has_fluid()) participants.fluid = remote("fluid", cl.fluid_endpoint);
  if (loaded.scene.has_grains()) participants.grain = remote("grain", cl.grain_endpoint);
  return participants;
}

// A choice the validation or the guard refuses says where it came from.
cosim::LoadedScene load_with_choice(const std::string& scene,
                                    const std::vector<std::string>& overrides,
                                    const std::optional<cosim::AccuracyChoice>& accuracy,
                                    std::vector<std::string>* warnings, cosim::GuardPolicy policy) {
  try {
    return cosim::load_scene(scene, overrides, warnings, policy);
  } catch (const cosim::BadInput& e) {
    if (!accuracy || accuracy->applied.empty()) throw;
    std::string applied;
    for (const auto& assignment : accuracy->applied) applied += " --set " + assignment;
    throw cosim::BadInput(std::string(e.what()) + "\n  (--accuracy " +
                          cosim::format_percent(accuracy->target) + " applied" + applied +
                          ", from " + accuracy->row->source + ")");
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const CommandLine cl = parse_command_line(argc, argv);
    if (cl.command == "help") {
      std::fputs(kUsage, stdout);
      return cosim::kExitDone;
    }
    if (cl.command == "version") {
      std::printf("%s\n", cosim::version_line().c_str());
      return cosim::kExitDone;
    }
    if (cl.command == "curve-keypair") {
      const auto pair = cosim::transport::make_curve_key_pair();
      std::printf("%s %s\n", pair.public_key.c_str(), pair.secret_key.c_str());
      return cosim::kExitDone;
    }
    // --accuracy becomes --set overrides ahead of the user's own, so that
    // validation and the guard see the scene as it will run.
    std::optional<cosim::AccuracyChoice> accuracy;
    std::vector<std::string> overrides = cl.overrides;
    if (!cl.accuracy.empty()) {
      const double target = cosim::parse_accuracy_target(cl.accuracy);
      accuracy = cosim::choose_accuracy(cosim::parse_scene(cl.scene, cl.overrides), target,
                                        cl.accuracy_table, cl.overrides);
      overrides = accuracy->applied;
      overrides.insert(overrides.end(), cl.overrides.begin(), cl.overrides.end());
      for (const auto& w : accuracy->warnings) std::fprintf(stderr, "%s\n", w.c_str());
      if (cl.command == "accuracy-overrides") {
        std::fputs(cosim::describe_accuracy_choice(*accuracy).c_str(), stderr);
        for (const auto& assignment : accuracy->applied) std::printf("%s\n", assignment.c_str());
        return cosim::kExitDone;
      }
      if (cl.command == "check")
        std::fputs(cosim::describe_accuracy_choice(*accuracy).c_str(), stdout);
      if (cl.command == "run")
        std::fputs(cosim::describe_accuracy_choice(*accuracy).c_str(), stderr);
    }
    std::vector<std::string> warnings;
    const cosim::LoadedScene loaded = load_with_choice(
        cl.scene, overrides, accuracy, &warnings,
        cl.allow_unstable ? cosim::GuardPolicy::kWarn : cosim::GuardPolicy::kRefuse);
    const std::string run_folder =
        !cl.resume.empty()
            ? cl.resume
            : (cl.out.empty() ? cosim::default_run_folder(loaded.scene.name()) : cl.out);
    if (cl.command == "run-folder") {
      std::printf("%s\n", run_folder.c_str());
      return cosim::kExitDone;
    }
    if (cl.command == "services") {
      // For the launcher, which runs the scene next: the warnings come then.
      if (loaded.scene.has_fluid()) std::printf("fluid\n");
      if (loaded.scene.has_grains()) std::printf("grain\n");
      return cosim::kExitDone;
    }
    for (const auto& w : warnings) std::fprintf(stderr, "%s\n", w.c_str());
    const cosim::DiskEstimate disk = cosim::estimate_disk(loaded);
    const double free_bytes = cosim::free_bytes_at(run_folder);
    if (cl.command == "check") {
      std::optional<cosim::fluid::decomposition::SlabPlan> fluid_plan;
      if (cl.fluid_ranks > 0) fluid_plan = plan_fluid_ranks(loaded, cl.fluid_ranks);
      print_check(loaded, fluid_plan);
      std::fputs(cosim::describe_disk(disk, run_folder, free_bytes).c_str(), stdout);
      cosim::check_free_space(disk, run_folder, free_bytes);
      std::printf("scene is valid\n");
      return cosim::kExitDone;
    }
    // Refused before anything is written; a resumed run has most of it on disk.
    if (cl.resume.empty()) cosim::check_free_space(disk, run_folder, free_bytes);
    cosim::RunOptions options;
    options.output_folder = run_folder;
    options.resume = !cl.resume.empty();
    options.show_progress = !cl.quiet;
    options.command_line.assign(argv, argv + argc);
    // A stop signal ends the run as interrupted (exit 130), with summary.json
    // and the outputs so far written: remote participants give up waiting,
    // and the loop checks before every step.
    cosim::transport::install_stop_signal_handlers();
    const cosim::StopSignalName stop_signal_name = [] {
      const int signal_number = cosim::transport::stop_signal();
      if (signal_number == 0) return std::string();
      if (signal_number == SIGINT) return std::string("SIGINT (Ctrl-C)");
      if (signal_number == SIGTERM) return std::string("SIGTERM");
      return "signal " + std::to_string(signal_number);
    };
    if (cl.stop_with_parent) cosim::transport::stop_with_parent();
    // Bound before the participants are built (a grain sample can take
    // seconds), so that waiting viewers are connected when step 0 comes.
    std::unique_ptr<cosim::monitor::MonitorPublisher> monitor;
    if (!cl.monitor_endpoint.empty() || loaded.scene.has_monitoring()) {
      auto monitor_options =
          cosim::monitor::publisher_options(loaded.scene, cl.monitor_endpoint, cl.monitor_remote);
      if (!cl.monitor_key_file.empty()) {
        monitor_options.curve_secret_key =
            cosim::monitor::read_curve_secret_key(cl.monitor_key_file);
      }
      monitor = std::make_unique<cosim::monitor::MonitorPublisher>(loaded, monitor_options);
      std::fprintf(stderr, "monitor: publishing on %s\n", monitor->endpoint().c_str());
      if (!monitor_options.curve_secret_key.empty()) {
        // Public by design: viewers need it to connect.
        std::fprintf(stderr,
                     "monitor: encrypted (CURVE); viewers connect with --server-key %s (or "
                     "the .pub file beside the key)\n",
                     cosim::monitor::curve_public_key(monitor_options.curve_secret_key).c_str());
      }
      options.observer = monitor.get();
    }
    cosim::Participants participants =
        cl.in_process ? cosim::make_in_process_participants(loaded, options.output_folder)
                      : make_remote_participants(loaded, cl);
    const int code = cosim::run_scene(loaded, participants, options, stop_signal_name);
    const std::string listing = cosim::describe_results(options.output_folder);
    if (code == cosim::kExitDone) {
      std::printf("results: %s\n", listing.c_str());
    } else {
      std::printf("partial results kept: %s\n", listing.c_str());
    }
    return code;
  } catch (const cosim::BadInput& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return cosim::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return cosim::kExitRunFailure;
  }
}
