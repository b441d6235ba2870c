// cosim_web: a small web server that shows a run live in a browser. It
// subscribes to the monitoring stream, keeps the latest frame and the probe
// history, serves one page (client/web/index.html) and pushes every new frame
// to it as a server-sent event.
#include <httplib.h>
#include <pthread.h>

#include <atomic>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <mutex>
#include <string>
#include <thread>

#include "command_line.h"
#include "frame_subscriber.h"
#include "web_page.h"

namespace {

constexpr const char* kUsage =
    R"(usage: cosim_web [ENDPOINT] [--port N] [--bind ADDRESS] [--server-key K]

Serves a page that draws the run live (water surface, grains, wave-gauge time series)
from the monitoring stream at ENDPOINT (default tcp://127.0.0.1:5570).

--port N          HTTP port (default 8080; 0 picks a free one, printed at start)
--bind ADDRESS    where to listen (default 127.0.0.1; anything else exposes the page
                  to the network)
--server-key K    the run's CURVE public key (Z85, or a file holding it)

Pages: /  the live view, /frame.json  the latest frame, /events  the event stream.
Stops on Ctrl-C or SIGTERM.
)";

struct Options {
  std::string endpoint = cosim::client::kDefaultEndpoint;
  int port = 8080;
  std::string bind = "127.0.0.1";
  std::string server_key;
};

Options parse(int argc, char** argv) {
  cosim::client::CommandLine line("cosim_web", kUsage, argc, argv);
  Options options;
  bool endpoint_given = false;
  while (line.next()) {
    const std::string& arg = line.word();
    if (arg == "--port") {
      const std::string text = line.value();
      char* end = nullptr;
      const long port = std::strtol(text.c_str(), &end, 10);
      if (text.empty() || end == text.c_str() || *end != '\0' || port < 0 || port > 65535)
        line.fail("--port needs a port number from 0 to 65535, got '" + text + "'");
      options.port = static_cast<int>(port);
    } else if (arg == "--bind") {
      options.bind = line.value();
    } else if (arg == "--server-key") {
      try {
        options.server_key = cosim::client::read_server_key(line.value());
      } catch (const std::exception& e) {
        line.fail(e.what());
      }
    } else if (line.is_flag() || endpoint_given) {
      line.fail("unexpected argument " + arg);
    } else {
      options.endpoint = arg;
      endpoint_given = true;
    }
  }
  // The subscriber starts on its own thread, where a bad endpoint could
  // only end the program: it is refused here, by name.
  cosim::client::require_endpoint_form("cosim_web", options.endpoint);
  return options;
}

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

std::string probes_json(const cosim::wire::MonitorFrame& f) {
  std::string out = "{";
  for (int i = 0; i < f.probes_size(); ++i) {
    if (i > 0) out += ',';
    append_json_string(out, f.probes(i).name());
    out += ':';
    append_json_number(out, f.probes(i).value());
  }
  return out + "}";
}

// What the page draws, in the page's own terms: the surface as a water depth
// per column rather than the whole field, which keeps events small.
std::string frame_json(const cosim::wire::MonitorFrame& f) {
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
    out += ",\"depth\":[";
    const std::vector<double> depths = cosim::client::column_depths(f);
    for (size_t i = 0; i < depths.size(); ++i) {
      if (i > 0) out += ',';
      append_json_number(out, depths[i]);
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

// The latest frame and the probe history, shared between the subscriber
// thread and the HTTP threads.
class RunState {
 public:
  void update(const cosim::wire::MonitorFrame& f) {
    std::string json = frame_json(f);
    {
      std::lock_guard lock(mutex_);
      if (f.probes_size() > 0 && (history_.empty() || history_T_.back() < f.t_nondimensional())) {
        history_.push_back(probes_json(f));
        history_T_.push_back(f.t_nondimensional());
        if (history_.size() > kHistoryRows) {
          history_.pop_front();
          history_T_.pop_front();
        }
      }
      latest_ = std::move(json);
      ++version_;
    }
    changed_.notify_all();
  }

  // The initial state embedded in the page.
  std::string initial_state() const {
    std::lock_guard lock(mutex_);
    std::string out =
        "{\"frame\":" + (latest_.empty() ? std::string("null") : latest_) + ",\"history\":[";
    for (size_t i = 0; i < history_.size(); ++i) {
      if (i > 0) out += ',';
      out += "{\"T\":";
      append_json_number(out, history_T_[i]);
      out += ",\"probes\":" + history_[i] + "}";
    }
    return out + "]}";
  }

  std::string latest() const {
    std::lock_guard lock(mutex_);
    return latest_.empty() ? "null" : latest_;
  }

  // Waits until there is a frame newer than `seen`; false on timeout or stop.
  bool wait_newer(uint64_t& seen, std::chrono::milliseconds timeout, std::string& json) {
    std::unique_lock lock(mutex_);
    if (!changed_.wait_for(lock, timeout, [&] { return version_ > seen || stopping_; }) ||
        stopping_) {
      return false;
    }
    seen = version_;
    json = latest_;
    return true;
  }

  void stop() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    changed_.notify_all();
  }
  bool stopping() const {
    std::lock_guard lock(mutex_);
    return stopping_;
  }

 private:
  static constexpr size_t kHistoryRows = 4000;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::string latest_;
  std::deque<std::string> history_;
  std::deque<double> history_T_;
  uint64_t version_ = 0;
  bool stopping_ = false;
};

std::string page_with_state(const RunState& state) {
  std::string page = cosim::client::kWebPage;
  const std::string placeholder = cosim::client::kInitialStatePlaceholder;
  const size_t at = page.find(placeholder);
  // "</" inside a script would end it early; JSON may escape "/" freely.
  std::string json = state.initial_state();
  for (size_t p = json.find("</"); p != std::string::npos; p = json.find("</", p + 3))
    json.replace(p, 2, "<\\/");
  if (at != std::string::npos) page.replace(at, placeholder.size(), json);
  return page;
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse(argc, argv);
  // Signals go to the main thread only, which waits for them below.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  RunState state;
  std::atomic<bool> stop{false};
  std::thread subscriber_thread([&] {
    cosim::client::FrameSubscriber subscriber(options.endpoint, options.server_key);
    while (!stop.load()) {
      if (auto frame = subscriber.receive_latest(std::chrono::milliseconds(200)))
        state.update(*frame);
    }
  });

  httplib::Server server;
  server.Get("/", [&](const httplib::Request&, httplib::Response& response) {
    response.set_header("Cache-Control", "no-store");
    response.set_content(page_with_state(state), "text/html; charset=utf-8");
  });
  server.Get("/frame.json", [&](const httplib::Request&, httplib::Response& response) {
    response.set_header("Cache-Control", "no-store");
    response.set_content(state.latest(), "application/json");
  });
  server.Get("/events", [&](const httplib::Request&, httplib::Response& response) {
    response.set_header("Cache-Control", "no-store");
    response.set_chunked_content_provider(
        "text/event-stream", [&state, seen = uint64_t{0}](size_t, httplib::DataSink& sink) mutable {
          std::string json;
          // A comment line every second keeps proxies from closing the stream
          // and lets a closed browser tab be noticed.
          const std::string message = state.wait_newer(seen, std::chrono::seconds(1), json)
                                          ? "data: " + json + "\n\n"
                                          : std::string(": waiting\n\n");
          if (state.stopping()) return false;
          return sink.write(message.data(), message.size());
        });
  });

  int port = options.port;
  if (port == 0) {
    port = server.bind_to_any_port(options.bind);
  } else if (!server.bind_to_port(options.bind, port)) {
    port = -1;
  }
  if (port < 0) {
    std::fprintf(stderr, "cosim_web: cannot listen on %s:%d\n", options.bind.c_str(), options.port);
    stop = true;
    subscriber_thread.join();
    return 1;
  }
  std::printf("cosim_web: serving http://%s:%d/ (frames from %s)\n", options.bind.c_str(), port,
              options.endpoint.c_str());
  std::fflush(stdout);
  std::thread server_thread([&] { server.listen_after_bind(); });

  int received = 0;
  sigwait(&signals, &received);
  state.stop();
  stop = true;
  server.stop();
  server_thread.join();
  subscriber_thread.join();
  return 0;
}
