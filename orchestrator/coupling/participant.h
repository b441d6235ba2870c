// One side of the coupling, as the orchestrator sees it: it sends a Request
// and later receives the Reply. Splitting the two lets the parallel (Jacobi)
// scheme have both services compute at once; the serial scheme sends and
// receives in turn.
//
// The coupling library knows only this interface. The programs that compose
// a run supply the implementations: InProcessParticipant (a ServiceCore
// called directly, orchestrator/in_process/) and RemoteParticipant (the same
// ServiceCore in another process, behind ZeroMQ, orchestrator/remote/). Same
// messages, same code: bit-identical results.
#pragma once

#include <string>

#include "cosim.pb.h"

namespace cosim::coupling {

class Participant {
 public:
  virtual ~Participant() = default;
  virtual const std::string& name() const = 0;  // "fluid" or "grain"
  virtual void send(const wire::Request& request) = 0;
  // Throws RunFailure if the participant is lost (dead, hung, or garbled).
  virtual void receive(wire::Reply& reply) = 0;

  void exchange(const wire::Request& request, wire::Reply& reply) {
    send(request);
    receive(reply);
  }
};

}  // namespace cosim::coupling
