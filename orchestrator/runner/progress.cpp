#include "progress.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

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

namespace {

// The terminal's columns, else $COLUMNS, else 80; a redraw that wraps
// scrolls the terminal instead of redrawing in place.
int terminal_width(bool terminal) {
  if (terminal) {
    winsize size{};
    if (ioctl(STDERR_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 0) return size.ws_col;
  }
  if (const char* columns = std::getenv("COLUMNS")) {
    const long value = std::strtol(columns, nullptr, 10);
    if (value >= 20 && value <= 1000) return static_cast<int>(value);
  }
  return 80;
}

}  // namespace

std::string format_progress_line(const ProgressLine& line, int width) {
  width = std::max(width, 20);
  const int64_t total = std::max<int64_t>(line.total_steps, 1);
  const double fraction =
      std::clamp(static_cast<double>(line.step) / static_cast<double>(total), 0.0, 1.0);
  constexpr int kBar = 10;
  std::string bar(static_cast<size_t>(fraction * kBar), '#');
  bar.resize(kBar, '.');
  char core[160];
  std::snprintf(core, sizeof core, "[%s] %3.0f%% %lld/%lld T=%.3f ETA %s", bar.c_str(),
                100 * fraction, static_cast<long long>(line.step), static_cast<long long>(total),
                line.T, format_duration(line.eta_seconds).c_str());
  const std::string head = core;
  // The label keeps up to 12 characters while the diagnostics are fitted,
  // then takes what they leave, at most a third of the width.
  const auto fits = [&](size_t used) { return used <= static_cast<size_t>(width); };
  const size_t label_minimum = std::min<size_t>(line.label.size(), 12);
  size_t used = head.size() + (label_minimum > 0 ? label_minimum + 1 : 0);
  std::vector<std::string> items = line.diagnostics;
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.0f steps/s", line.steps_per_second);
  items.emplace_back(rate);
  std::string tail;
  for (const auto& item : items) {
    if (!fits(used + 1 + item.size())) break;
    tail += " " + item;
    used += 1 + item.size();
  }
  const int room = std::min(width / 3, width - static_cast<int>(head.size() + tail.size()) - 1);
  std::string label = line.label;
  if (static_cast<int>(label.size()) > room) {
    label = room >= 4 ? label.substr(0, static_cast<size_t>(room - 1)) + "~" : "";
  }
  std::string text = (label.empty() ? "" : label + " ") + head + tail;
  if (text.size() > static_cast<size_t>(width)) text.resize(static_cast<size_t>(width));
  return text;
}

ProgressDisplay::ProgressDisplay(std::string label, int64_t total_steps, bool enabled)
    : label_(std::move(label)),
      total_(total_steps > 0 ? total_steps : 1),
      enabled_(enabled),
      terminal_(isatty(STDERR_FILENO) != 0),
      width_(terminal_width(terminal_)),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

double ProgressDisplay::elapsed_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressDisplay::update(int64_t step, double T, const std::vector<std::string>& diagnostics) {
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
  ProgressLine line;
  line.label = label_;
  line.step = step;
  line.total_steps = total_;
  line.T = T;
  line.steps_per_second = elapsed > 0 ? static_cast<double>(step - first_step_) / elapsed : 0;
  line.eta_seconds =
      line.steps_per_second > 0 ? static_cast<double>(total_ - step) / line.steps_per_second : -1;
  line.diagnostics = diagnostics;
  // On a terminal one column stays free: a line that fills the last column
  // leaves some terminals' cursor on the next line.
  const std::string text = format_progress_line(line, terminal_ ? width_ - 1 : width_);
  std::fprintf(stderr, "%s%s%s", terminal_ ? "\r" : "", text.c_str(), terminal_ ? "\033[K" : "\n");
  std::fflush(stderr);
}

void ProgressDisplay::finish(const std::string& closing) {
  if (!enabled_) return;
  std::fprintf(stderr, "%s%s\n", terminal_ ? "\n" : "", closing.c_str());
  std::fflush(stderr);
}

}  // namespace cosim
