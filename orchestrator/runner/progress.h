// A progress display for long runs, on stderr: a bar that redraws in place on
// a terminal, or a line every 10% when stderr is a file or a pipe (CI logs).
// Every line fits the terminal's width (80 columns when it is not known), so
// that a redraw never wraps.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace cosim {

struct ProgressLine {
  std::string label;  // the scene's name; shortened to fit
  int64_t step = 0;
  int64_t total_steps = 1;
  double T = 0;
  double steps_per_second = 0;
  double eta_seconds = -1;  // < 0: not known yet
  // Short "name value" items in order of importance, the rate after them:
  // those that do not fit the width are left out, from the last.
  std::vector<std::string> diagnostics;
};

// One line of at most `width` characters: the bar, the percentage, the step,
// T and the ETA (cut only below about 50 columns), the label shortened to fit,
// the diagnostics that fit.
std::string format_progress_line(const ProgressLine& line, int width);

class ProgressDisplay {
 public:
  ProgressDisplay(std::string label, int64_t total_steps, bool enabled);
  // Cheap to call every step: redraws at most a few times per second.
  void update(int64_t step, double T, const std::vector<std::string>& diagnostics);
  void finish(const std::string& closing);
  double elapsed_seconds() const;
  // A resumed run starts at `step`: rates count the steps done since.
  void resume_at(int64_t step) { first_step_ = step; }

 private:
  std::string label_;
  int64_t total_;
  bool enabled_;
  bool terminal_;
  int width_;
  int last_decile_ = -1;
  int64_t first_step_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

std::string format_duration(double seconds);

}  // namespace cosim
