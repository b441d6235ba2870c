// The service side of the transport: a ServiceCore behind a ZeroMQ socket.
// A service executable loads its scene, builds its core and calls serve().
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "curve.h"
#include "frame.h"
#include "liveness.h"
#include "service_core.h"

namespace cosim::transport {

struct ServeOptions {
  std::string role = "service";  // "fluid" or "grain", for messages
  Liveness liveness;
  // Largest request accepted, so that garbage announcing a huge size cannot
  // exhaust memory.
  int64_t max_request_bytes = kMaxMessageBytes;
  bool handle_stop_signals = true;  // SIGTERM and SIGINT stop serving
  // Non-empty: every request must carry it (RequestGate).
  std::string session_token;
  // Set: both sockets are CURVE servers that admit only the client key.
  std::optional<CurveServerKeys> curve;
};

enum class ServeEnd {
  kFinished,  // a Finish request was answered
  kStopped,   // SIGTERM or SIGINT
};

// Binds `endpoint` (and its heartbeat endpoint), then answers requests until
// a Finish of the bound session or a stop signal. Frames that are not
// well-formed Requests, or that RequestGate refuses, get a non-fatal Error
// reply and the service keeps serving. Throws BadInput for a
// malformed endpoint and RunFailure when it cannot bind.
ServeEnd serve(ServiceCore& core, const std::string& endpoint, const ServeOptions& options = {});

// The same, building the core once the sockets are bound and the heartbeat
// runs, so that a slow start (generating a grain sample) reads as alive.
using CoreBuilder = std::function<ServiceCore&()>;
ServeEnd serve(const CoreBuilder& build_core, const std::string& endpoint,
               const ServeOptions& options = {});

}  // namespace cosim::transport
