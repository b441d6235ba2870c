#include "web_state.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "frame_subscriber.h"

namespace cosim::client {
namespace {

void append_json_string(std::string& out, const std::string& text) {
  out += '"';
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04x", static_cast<unsigned>(c));
      out += escaped;
    } else {
      out += c;
    }
  }
  out += '"';
}

void append_json_number(std::string& out, double value) {
  if (!std::isfinite(value)) {
    out += "null";
    return;
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.7g", value);
  out += text;
}

std::string probes_json(const wire::MonitorFrame& f) {
  std::string out = "{";
  for (int i = 0; i < f.probes_size(); ++i) {
    if (i > 0) out += ',';
    append_json_string(out, f.probes(i).name());
    out += ':';
    append_json_number(out, f.probes(i).value());
  }
  return out + "}";
}

}  // namespace

std::string frame_json(const wire::MonitorFrame& f, uint64_t run) {
  std::string out = "{\"scene\":";
  append_json_string(out, f.scene());
  auto number = [&out](const char* key, double value) {
    out += ",\"";
    out += key;
    out += "\":";
    append_json_number(out, value);
  };
  auto flag = [&out](const char* key, bool value) {
    out += ",\"";
    out += key;
    out += value ? "\":true" : "\":false";
  };
  number("sequence", static_cast<double>(f.sequence()));
  number("run", static_cast<double>(run));
  number("step", static_cast<double>(f.step()));
  number("total_steps", static_cast<double>(f.total_steps()));
  number("t", f.t());
  number("T", f.t_nondimensional());
  number("wall_seconds", f.wall_seconds());
  number("steps_per_second", f.steps_per_second());
  number("eta_seconds", f.eta_seconds());
  number("mass_drift", f.mass_drift());
  number("peak_mach", f.peak_mach());
  number("grain_kinetic_energy", f.grain_kinetic_energy());
  number("domain_length", f.domain_length());
  number("domain_height", f.domain_height());
  number("h0", f.h0());
  flag("has_fluid", f.has_fluid());
  flag("has_grains", f.has_grains());
  flag("final", f.final());
  out += ",\"status\":";
  append_json_string(out, f.status());
  out += ",\"reason\":";
  append_json_string(out, f.reason());
  out += ",\"surface\":";
  if (f.has_field()) {
    out += "{\"dx\":";
    append_json_number(out, f.field().dx());
    out += ",\"height\":[";
    const std::vector<double> heights = column_surface_heights(f);
    for (size_t i = 0; i < heights.size(); ++i) {
      if (i > 0) out += ',';
      append_json_number(out, heights[i]);
    }
    out += "]}";
  } else {
    out += "null";
  }
  out += ",\"grains\":[";
  const int grains = std::min({f.grain_x_size(), f.grain_y_size(), f.grain_radius_size()});
  for (int g = 0; g < grains; ++g) {
    if (g > 0) out += ',';
    out += '[';
    append_json_number(out, f.grain_x(g));
    out += ',';
    append_json_number(out, f.grain_y(g));
    out += ',';
    append_json_number(out, f.grain_radius(g));
    out += ']';
  }
  out += "],\"probes\":" + probes_json(f) + "}";
  return out;
}

bool starts_new_run(const wire::MonitorFrame& previous, const wire::MonitorFrame& next) {
  // The publisher repeats the final frame, same sequence, for viewers that
  // missed it: a repeat belongs to the run it ends.
  if (previous.final() && next.final() && next.sequence() == previous.sequence()) return false;
  // Each run numbers its frames from 1 and its steps from 0 (or from a
  // checkpoint's step), so a continuation never goes backwards in either.
  return previous.final() || next.sequence() <= previous.sequence() ||
         next.step() < previous.step() || next.scene() != previous.scene() ||
         next.domain_length() != previous.domain_length() ||
         next.domain_height() != previous.domain_height();
}

void WebRunState::update(const wire::MonitorFrame& f) {
  std::lock_guard lock(mutex_);
  if (!has_previous_ || starts_new_run(previous_, f)) {
    ++run_;
    history_.clear();
    history_T_.clear();
  }
  has_previous_ = true;
  previous_.set_sequence(f.sequence());
  previous_.set_step(f.step());
  previous_.set_scene(f.scene());
  previous_.set_domain_length(f.domain_length());
  previous_.set_domain_height(f.domain_height());
  previous_.set_final(f.final());
  if (f.probes_size() > 0 && (history_.empty() || history_T_.back() < f.t_nondimensional())) {
    history_.push_back(probes_json(f));
    history_T_.push_back(f.t_nondimensional());
    if (history_.size() > kHistoryRows) {
      history_.pop_front();
      history_T_.pop_front();
    }
  }
  latest_ = frame_json(f, run_);
  ++version_;
  changed_.notify_all();
}

std::string WebRunState::initial_state() const {
  std::lock_guard lock(mutex_);
  std::string out = "{\"run\":";
  append_json_number(out, static_cast<double>(run_));
  out += ",\"frame\":" + (latest_.empty() ? std::string("null") : latest_) + ",\"history\":[";
  for (size_t i = 0; i < history_.size(); ++i) {
    if (i > 0) out += ',';
    out += "{\"T\":";
    append_json_number(out, history_T_[i]);
    out += ",\"probes\":" + history_[i] + "}";
  }
  return out + "]}";
}

std::string WebRunState::latest() const {
  std::lock_guard lock(mutex_);
  return latest_.empty() ? "null" : latest_;
}

uint64_t WebRunState::run() const {
  std::lock_guard lock(mutex_);
  return run_;
}

size_t WebRunState::history_rows() const {
  std::lock_guard lock(mutex_);
  return history_.size();
}

bool WebRunState::wait_newer(uint64_t& seen, std::chrono::milliseconds timeout, std::string& json) {
  std::unique_lock lock(mutex_);
  if (!changed_.wait_for(lock, timeout, [&] { return version_ > seen || stopping_; }) ||
      stopping_) {
    return false;
  }
  seen = version_;
  json = latest_;
  return true;
}

void WebRunState::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
}

bool WebRunState::stopping() const {
  std::lock_guard lock(mutex_);
  return stopping_;
}

}  // namespace cosim::client
