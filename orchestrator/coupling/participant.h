// One side of the coupling, as the orchestrator sees it: it sends a Request
// and later receives the Reply. Splitting the two lets the parallel (Jacobi)
// scheme have both services compute at once; the serial scheme sends and
// receives in turn.
//
// Two implementations: InProcessParticipant (a ServiceCore called directly)
// and the remote one (the same ServiceCore in another process, behind
// ZeroMQ). Same messages, same code: bit-identical results.
#pragma once

#include <memory>
#include <string>

#include "cosim.pb.h"
#include "service_core.h"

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

class InProcessParticipant : public Participant {
 public:
  InProcessParticipant(std::string name, std::unique_ptr<ServiceCore> core)
      : name_(std::move(name)), core_(std::move(core)) {}
  const std::string& name() const override { return name_; }
  // The work happens at send(), so that receive() order cannot change results.
  void send(const wire::Request& request) override { core_->handle(request, pending_); }
  void receive(wire::Reply& reply) override { reply.Swap(&pending_); }

 private:
  std::string name_;
  std::unique_ptr<ServiceCore> core_;
  wire::Reply pending_;
};

}  // namespace cosim::coupling
