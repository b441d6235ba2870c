// What cosim_web serves, apart from HTTP: a frame in the page's JSON terms,
// and the run state (latest frame, probe history) shared between the
// subscriber thread and the HTTP threads. A new run on the same endpoint
// clears the history and bumps the run number the page sees.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>

#include "cosim.pb.h"

namespace cosim::client {

// {"run":N,"scene":...,"surface":{"dx":...,"height":[...]},"grains":[[x,y,r],...],
//  "probes":{...}, ...}: the surface as one water-surface height per column
// (column_surface_heights) rather than the whole field, which keeps events small.
std::string frame_json(const wire::MonitorFrame& frame, uint64_t run);

// True when `next` cannot continue the run `previous` belongs to: its
// sequence or step goes backwards, or its scene or domain differs, or
// `previous` was the final frame (of which repeats, same sequence, are not
// a new run).
bool starts_new_run(const wire::MonitorFrame& previous, const wire::MonitorFrame& next);

class WebRunState {
 public:
  void update(const wire::MonitorFrame& frame);

  // {"run":N,"frame":<frame or null>,"history":[{"T":..,"probes":{..}},..]}:
  // the initial state embedded in the page.
  std::string initial_state() const;
  std::string latest() const;  // the latest frame's JSON, or "null"
  uint64_t run() const;        // 0 before the first frame, then 1, 2, ...
  size_t history_rows() const;

  // Waits until there is a frame newer than `seen`; false on timeout or stop.
  bool wait_newer(uint64_t& seen, std::chrono::milliseconds timeout, std::string& json);
  void stop();
  bool stopping() const;

 private:
  static constexpr size_t kHistoryRows = 4000;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  bool has_previous_ = false;
  wire::MonitorFrame previous_;  // without its field and grains: only what starts_new_run reads
  uint64_t run_ = 0;
  std::string latest_;
  std::deque<std::string> history_;
  std::deque<double> history_T_;
  uint64_t version_ = 0;
  bool stopping_ = false;
};

}  // namespace cosim::client
