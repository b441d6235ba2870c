// What a service does with one request, without any transport: the fluid and
// grain services' logic. The same object answers in-process calls (tests, the
// --in-process mode) and, behind a ZeroMQ socket, remote ones. It sits in
// common, not with the transport, so that the cores implement it without
// linking ZeroMQ.
#pragma once

#include "cosim.pb.h"
#include "handshake.h"

namespace cosim {

// A service answers the Hello with the handshake's check (handshake.h).
class ServiceCore {
 public:
  virtual ~ServiceCore() = default;
  // Never throws: failures become an Error reply (fatal when the engine
  // cannot go on).
  virtual void handle(const wire::Request& request, wire::Reply& reply) = 0;
};

}  // namespace cosim
