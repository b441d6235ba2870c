// cosim_web: a small web server that shows a run live in a browser. It
// subscribes to the monitoring stream, keeps the latest frame and the probe
// history, serves one page (client/web/index.html) and pushes every new frame
// to it as a server-sent event.
#include <httplib.h>
#include <pthread.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "command_line.h"
#include "frame_subscriber.h"
#include "web_page.h"
#include "web_state.h"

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

std::string page_with_state(const cosim::client::WebRunState& state) {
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

  cosim::client::WebRunState state;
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
