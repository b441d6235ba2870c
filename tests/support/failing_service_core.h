// A service core that fails at a chosen step, as an engine blowing up would,
// and otherwise passes every request to the real core it wraps. For tests of
// the failure path (exit 3, outputs kept valid, the reason reported).
#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>

#include "service_core.h"

namespace cosim::test_support {

class FailingServiceCore : public ServiceCore {
 public:
  FailingServiceCore(std::unique_ptr<ServiceCore> inner, int64_t failing_step)
      : inner_(std::move(inner)), failing_step_(failing_step) {}
  void handle(const wire::Request& request, wire::Reply& reply) override {
    // A request may cover several steps (grain-free scenes): it fails if
    // the failing step is among them, and names it, as the real core does.
    const int64_t last = request.has_step() ? request.step().step() : -1;
    const int64_t first = last - std::max<int64_t>(1, request.step().steps()) + 1;
    if (request.has_step() && first <= failing_step_ && failing_step_ <= last) {
      reply.Clear();
      reply.mutable_error()->set_message("fluid service: the fluid became non-finite");
      reply.mutable_error()->set_fatal(true);
      reply.mutable_error()->set_step(failing_step_);
      return;
    }
    inner_->handle(request, reply);
  }

 private:
  std::unique_ptr<ServiceCore> inner_;
  int64_t failing_step_;
};

}  // namespace cosim::test_support
