// A progress display for long runs, on stderr: a bar that redraws in place on
// a terminal, or a line every 10% when stderr is a file or a pipe (CI logs).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace cosim {

class ProgressDisplay {
 public:
  ProgressDisplay(std::string label, int64_t total_steps, bool enabled);
  // Cheap to call every step: redraws at most a few times per second.
  void update(int64_t step, double T, const std::string& diagnostics);
  void finish(const std::string& closing);
  double elapsed_seconds() const;
  // A resumed run starts at `step`: rates count the steps done since.
  void resume_at(int64_t step) { first_step_ = step; }

 private:
  std::string label_;
  int64_t total_;
  bool enabled_;
  bool terminal_;
  int last_decile_ = -1;
  int64_t first_step_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

std::string format_duration(double seconds);

}  // namespace cosim
