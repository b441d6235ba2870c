#include "progress.h"

#include <unistd.h>

#include <cstdio>

namespace cosim {

std::string format_duration(double seconds) {
  if (!(seconds >= 0) || seconds > 1e7) return "--:--";
  const auto total = static_cast<long>(seconds + 0.5);
  char buffer[32];
  if (total >= 3600) {
    std::snprintf(buffer, sizeof buffer, "%ld:%02ld:%02ld", total / 3600, (total / 60) % 60,
                  total % 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "%02ld:%02ld", total / 60, total % 60);
  }
  return buffer;
}

ProgressDisplay::ProgressDisplay(std::string label, int64_t total_steps, bool enabled)
    : label_(std::move(label)),
      total_(total_steps > 0 ? total_steps : 1),
      enabled_(enabled),
      terminal_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

double ProgressDisplay::elapsed_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressDisplay::update(int64_t step, double T, const std::string& diagnostics) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double fraction = static_cast<double>(step) / static_cast<double>(total_);
  const int decile = static_cast<int>(fraction * 10);
  const bool redraw = terminal_
                          ? now - last_draw_ > std::chrono::milliseconds(200) || step == total_
                          : decile != last_decile_;
  if (!redraw) return;
  last_draw_ = now;
  last_decile_ = decile;
  const double elapsed = elapsed_seconds();
  const double rate = elapsed > 0 ? static_cast<double>(step - first_step_) / elapsed : 0;
  const double eta = rate > 0 ? static_cast<double>(total_ - step) / rate : -1;
  constexpr int kWidth = 24;
  const int filled = static_cast<int>(fraction * kWidth);
  std::string bar(static_cast<size_t>(filled), '#');
  bar.resize(kWidth, '.');
  std::fprintf(stderr, "%s%s [%s] %3.0f%% step %lld/%lld T=%.3f %.0f steps/s ETA %s %s%s",
               terminal_ ? "\r" : "", label_.c_str(), bar.c_str(), 100 * fraction,
               static_cast<long long>(step), static_cast<long long>(total_), T, rate,
               format_duration(eta).c_str(), diagnostics.c_str(), terminal_ ? "\033[K" : "\n");
  std::fflush(stderr);
}

void ProgressDisplay::finish(const std::string& closing) {
  if (!enabled_) return;
  std::fprintf(stderr, "%s%s\n", terminal_ ? "\n" : "", closing.c_str());
  std::fflush(stderr);
}

}  // namespace cosim
