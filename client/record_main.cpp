// cosim_record: records a run's monitoring stream as PNG frames (and an MP4
// when ffmpeg is on PATH), for talks and for checking a run after the fact.
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "command_line.h"
#include "frame_subscriber.h"

namespace fs = std::filesystem;

namespace {

constexpr const char* kUsage =
    R"(usage: cosim_record ENDPOINT OUTDIR [--width PX] [--fps F] [--max-frames N]
                    [--silence SECONDS] [--server-key K]

Writes every monitoring frame it receives as OUTDIR/frame_NNNNNN.png (water shaded by fill
fraction, the free surface as a dark line, grains as sand-coloured discs, the initial depth
as a dashed red line; axes in metres, the time and a scale bar) and OUTDIR/frames.csv (frame,step,t,T,wall_s). When the run ends,
the stream stays silent, N frames are written or on Ctrl-C, it stops and, if ffmpeg is on
PATH, encodes OUTDIR/run.mp4.

--width PX          image width in pixels (default 960; the height follows the domain)
--fps F             video frame rate (default 10)
--max-frames N      stop after N frames
--silence SECONDS   stop after this long without a frame, once frames have come (default 10)
--server-key K      the run's CURVE public key (Z85, or a file holding it)

Exit codes: 0 recorded to the end of the run, 4 stopped early (silence, limit, Ctrl-C),
2 bad arguments, 1 cannot write.
)";

volatile std::sig_atomic_t g_interrupted = 0;
void on_signal(int) {
  g_interrupted = 1;
}

struct Options {
  std::string endpoint;
  fs::path folder;
  int width = 960;
  double fps = 10;
  long max_frames = 0;
  double silence_seconds = 10;
  std::string server_key;
};

Options parse(int argc, char** argv) {
  cosim::client::CommandLine line("cosim_record", kUsage, argc, argv);
  Options options;
  int positional = 0;
  while (line.next()) {
    const std::string& arg = line.word();
    if (arg == "--width") {
      options.width = static_cast<int>(line.positive_value());
    } else if (arg == "--fps") {
      options.fps = line.positive_value();
    } else if (arg == "--max-frames") {
      options.max_frames = static_cast<long>(line.positive_value());
    } else if (arg == "--silence") {
      options.silence_seconds = line.positive_value();
    } else if (arg == "--server-key") {
      options.server_key = line.value();
    } else if (line.is_flag()) {
      line.fail("unknown option " + arg);
    } else if (positional == 0) {
      options.endpoint = arg;
      ++positional;
    } else if (positional == 1) {
      options.folder = arg;
      ++positional;
    } else {
      line.fail("unexpected argument " + arg);
    }
  }
  if (positional < 2) line.fail("give ENDPOINT and OUTDIR");
  if (options.folder.empty()) line.fail("OUTDIR: the folder name is empty");
  if (options.width < 16 || options.width > 8192) line.fail("--width must be between 16 and 8192");
  return options;
}

bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  std::stringstream directories(path);
  std::string directory;
  while (std::getline(directories, directory, ':')) {
    if (!directory.empty() && access((fs::path(directory) / program).c_str(), X_OK) == 0)
      return true;
  }
  return false;
}

void encode_video(const Options& options, long frames) {
  if (frames == 0) return;
  if (!on_path("ffmpeg")) {
    std::printf("cosim_record: ffmpeg is not on PATH: PNG frames only\n");
    return;
  }
  const fs::path video = options.folder / "run.mp4";
  const std::string command =
      "ffmpeg -y -loglevel error -framerate " + std::to_string(options.fps) + " -i '" +
      (options.folder / "frame_%06d.png").string() + "' -pix_fmt yuv420p '" + video.string() + "'";
  if (std::system(command.c_str()) == 0) {
    std::printf("cosim_record: video %s\n", video.c_str());
  } else {
    std::printf("cosim_record: ffmpeg failed; the PNG frames are kept\n");
  }
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse(argc, argv);
  std::error_code error;
  fs::create_directories(options.folder, error);
  std::ofstream index(options.folder / "frames.csv");
  if (error || !index) {
    std::fprintf(stderr, "cosim_record: cannot write into %s\n", options.folder.c_str());
    return 1;
  }
  index << "frame,step,t,T,wall_s\n";
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  const auto connection =
      cosim::client::subscribe_or_exit("cosim_record", options.endpoint, options.server_key);
  cosim::client::FrameSubscriber& subscriber = *connection;
  std::printf("cosim_record: recording %s into %s\n", options.endpoint.c_str(),
              options.folder.c_str());
  std::fflush(stdout);
  using Clock = std::chrono::steady_clock;
  auto last_frame = Clock::now();
  long frames = 0;
  int exit_code = 4;
  std::string why = "interrupted";
  while (g_interrupted == 0) {
    const auto frame = subscriber.receive_latest(std::chrono::milliseconds(250));
    if (!frame) {
      const double quiet = std::chrono::duration<double>(Clock::now() - last_frame).count();
      if (frames > 0 && quiet >= options.silence_seconds) {
        why = "no frame for " + std::to_string(static_cast<int>(quiet)) + " s";
        break;
      }
      continue;
    }
    last_frame = Clock::now();
    ++frames;
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06ld.png", frames);
    std::string write_error;
    if (!cosim::client::render_frame_with_axes(*frame, options.width)
             .write_png((options.folder / name).string(), &write_error)) {
      std::fprintf(stderr, "cosim_record: %s\n", write_error.c_str());
      return 1;
    }
    index << frames << ',' << frame->step() << ',' << frame->t() << ',' << frame->t_nondimensional()
          << ',' << frame->wall_seconds() << '\n';
    index.flush();
    if (frame->final()) {
      why = "the run " + frame->status() + (frame->reason().empty() ? "" : ": " + frame->reason());
      exit_code = 0;
      break;
    }
    if (options.max_frames > 0 && frames >= options.max_frames) {
      why = "frame limit reached";
      break;
    }
  }
  std::printf("cosim_record: %ld frames written (%s)\n", frames, why.c_str());
  encode_video(options, frames);
  return exit_code;
}
