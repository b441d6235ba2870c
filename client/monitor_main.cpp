// cosim_monitor: watches a run from another terminal. One progress line,
// redrawn in place on a terminal (one line per frame otherwise), and a clear
// message when the run ends or the stream goes silent.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "command_line.h"
#include "frame_subscriber.h"

namespace {

constexpr const char* kUsage =
    R"(usage: cosim_monitor [ENDPOINT] [--silence SECONDS] [--give-up SECONDS] [--server-key K]
       cosim_monitor --keygen PREFIX

Watches a run that publishes monitoring frames (orchestrator run --monitor E, or a scene
with a monitoring block) and shows progress, ETA, steps per second and diagnostics.

ENDPOINT            where the run publishes (default tcp://127.0.0.1:5570)
--silence SECONDS   say the stream went silent after this long without a frame (default 5)
--give-up SECONDS   stop after this long without a frame (default: wait until Ctrl-C)
--server-key K      the run's CURVE public key (Z85, or a file holding it): for runs
                    published with orchestrator --monitor-key
--keygen PREFIX     write a new key pair: PREFIX.key (secret, for --monitor-key) and
                    PREFIX.pub (public, for viewers' --server-key), then exit

Exit codes: 0 the run completed, 3 the run failed, 4 gave up waiting, 2 bad arguments.
)";

struct Options {
  std::string endpoint = cosim::client::kDefaultEndpoint;
  double silence_seconds = 5;
  double give_up_seconds = 0;
  std::string server_key;
};

Options parse(int argc, char** argv) {
  cosim::client::CommandLine line("cosim_monitor", kUsage, argc, argv);
  Options options;
  bool endpoint_given = false;
  while (line.next()) {
    const std::string& arg = line.word();
    if (arg == "--silence") {
      options.silence_seconds = line.positive_value();
    } else if (arg == "--give-up") {
      options.give_up_seconds = line.positive_value();
    } else if (arg == "--server-key") {
      options.server_key = line.value();
    } else if (arg == "--keygen") {
      const std::string prefix = line.value();
      try {
        cosim::client::write_key_pair(prefix);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "cosim_monitor: %s\n", e.what());
        std::exit(1);
      }
      std::printf(
          "wrote %s.key (secret: orchestrator --monitor-key) and %s.pub (public: "
          "viewers' --server-key)\n",
          prefix.c_str(), prefix.c_str());
      std::exit(0);
    } else if (line.is_flag() || endpoint_given) {
      line.fail("unexpected argument " + arg);
    } else {
      options.endpoint = arg;
      endpoint_given = true;
    }
  }
  return options;
}

std::string progress_bar(double fraction, int width) {
  const int filled = static_cast<int>(std::lround(std::clamp(fraction, 0.0, 1.0) * width));
  return "[" + std::string(static_cast<size_t>(filled), '#') +
         std::string(static_cast<size_t>(width - filled), '.') + "]";
}

std::string status_line(const cosim::wire::MonitorFrame& f) {
  char text[512];
  const double fraction = f.total_steps() > 0
                              ? static_cast<double>(f.step()) / static_cast<double>(f.total_steps())
                              : 0;
  std::snprintf(text, sizeof text, "%s %5.1f%%  step %lld/%lld  T %.3f  %.0f steps/s  ETA %s",
                progress_bar(fraction, 24).c_str(), 100 * fraction,
                static_cast<long long>(f.step()), static_cast<long long>(f.total_steps()),
                f.t_nondimensional(), f.steps_per_second(),
                cosim::client::format_seconds(f.eta_seconds()).c_str());
  std::string line = text;
  if (f.has_fluid()) {
    std::snprintf(text, sizeof text, "  mass drift %.1e  Ma %.3f", f.mass_drift(), f.peak_mach());
    line += text;
  }
  if (f.has_grains()) {
    std::snprintf(text, sizeof text, "  grain KE %.3g J/m (%d grains)", f.grain_kinetic_energy(),
                  f.grain_x_size());
    line += text;
  }
  const double wall = f.wall_seconds();
  if (wall > 0) {
    std::snprintf(text, sizeof text, "  time: fluid %.0f%% grain %.0f%% other %.0f%%",
                  100 * f.fluid_compute_seconds() / wall, 100 * f.grain_compute_seconds() / wall,
                  100 * f.other_seconds() / wall);
    line += text;
  }
  return line;
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse(argc, argv);
  const bool terminal = isatty(STDOUT_FILENO) != 0;
  const auto connection =
      cosim::client::subscribe_or_exit("cosim_monitor", options.endpoint, options.server_key);
  cosim::client::FrameSubscriber& subscriber = *connection;
  std::printf("cosim_monitor: waiting for frames on %s\n", options.endpoint.c_str());
  std::fflush(stdout);

  using Clock = std::chrono::steady_clock;
  auto last_frame = Clock::now();
  bool silent_reported = false;
  bool any_frame = false;
  for (;;) {
    const auto frame = subscriber.receive_latest(std::chrono::milliseconds(250));
    const double quiet_for = std::chrono::duration<double>(Clock::now() - last_frame).count();
    if (!frame) {
      if (!silent_reported && quiet_for >= options.silence_seconds) {
        std::printf("%sno frame for %.0f s: %s\n", terminal && any_frame ? "\n" : "", quiet_for,
                    any_frame ? "the run has stopped, hung or lost its connection (still waiting)"
                              : "no run is publishing here yet (still waiting)");
        std::fflush(stdout);
        silent_reported = true;
      }
      if (options.give_up_seconds > 0 && quiet_for >= options.give_up_seconds) {
        std::printf("cosim_monitor: gave up after %.0f s without a frame\n", quiet_for);
        return 4;
      }
      continue;
    }
    last_frame = Clock::now();
    if (silent_reported) {
      std::printf("stream resumed\n");
      silent_reported = false;
    }
    if (!any_frame) {
      std::printf("run '%s' (%s%s%s)\n", frame->scene().c_str(), frame->has_fluid() ? "fluid" : "",
                  frame->has_fluid() && frame->has_grains() ? " + " : "",
                  frame->has_grains() ? "grains" : "");
      any_frame = true;
    }
    const std::string line = status_line(*frame);
    if (terminal) {
      std::printf("\r%s\033[K", line.c_str());
    } else {
      std::printf("%s\n", line.c_str());
    }
    std::fflush(stdout);
    if (frame->final()) {
      const bool completed = frame->status() == "completed";
      std::printf("%srun %s at step %lld (T %.3f) after %s%s%s\n", terminal ? "\n" : "",
                  completed ? "completed" : "FAILED", static_cast<long long>(frame->step()),
                  frame->t_nondimensional(),
                  cosim::client::format_seconds(frame->wall_seconds()).c_str(),
                  frame->reason().empty() ? "" : ": ", frame->reason().c_str());
      return completed ? 0 : 3;
    }
  }
}
