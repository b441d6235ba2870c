// How long the orchestrator waits for a service's reply before it names the
// service as wedged, derived from the scene: a generous multiple of the
// step's expected cost, so that a slow machine never trips it, but a main
// thread stuck for minutes (an absurd body, a reply libzmq dropped) is named
// within seconds, like a dead service.
#pragma once

#include <chrono>

#include "scene_loader.h"

namespace cosim::transport {

struct RequestDeadlines {
  std::chrono::milliseconds step{0};
  std::chrono::milliseconds other{0};  // handshake (sample building), checkpoints, Finish
};

// Margins, with their reasons:
// - a lattice cell update costs at most a microsecond here (the fluid kernel
//   runs at tens of millions of updates per second on one core; this covers a
//   loaded machine and the output writes of a frame step);
// - a grain sub-step costs at most two microseconds per grain, with the
//   count bounded by the tank filled with the smallest grains;
// - the deadline is ten times that, plus five seconds, at least ten seconds;
// - other requests (a sample built at the handshake, a state of hundreds of
//   megabytes written) get six step deadlines plus a minute.
inline constexpr double kSecondsPerCellUpdate = 1e-6;
inline constexpr double kSecondsPerGrainSubstep = 2e-6;
inline constexpr double kDeadlineFactor = 10;
inline constexpr std::chrono::milliseconds kDeadlineMargin{5000};
inline constexpr std::chrono::milliseconds kDeadlineFloor{10000};
inline constexpr double kOtherDeadlineFactor = 6;
inline constexpr std::chrono::milliseconds kOtherDeadlineMargin{60000};

// The fluid's deadlines when `role` is "fluid", the grains' when "grain".
RequestDeadlines request_deadlines(const LoadedScene& loaded, const char* role);

}  // namespace cosim::transport
