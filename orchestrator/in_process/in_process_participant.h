// The in-process mode: the services' cores called directly, in the program
// that composes them (the orchestrator's --in-process, the tests). The
// coupling library knows only Participant; this is where it meets the
// engines, so that it links none of them.
#pragma once

#include <memory>
#include <string>

#include "lockstep.h"
#include "participant.h"
#include "scene_loader.h"
#include "service_core.h"

namespace cosim::coupling {

// A ServiceCore behind the Participant interface: the same messages as over
// the wire, so results are bit-identical to the remote mode.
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

namespace cosim {

// The fluid and grain cores a scene needs, in this process.
Participants make_in_process_participants(const LoadedScene& loaded,
                                          const std::string& output_folder);

}  // namespace cosim
