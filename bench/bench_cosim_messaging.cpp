// Messaging cost of one coupling step through the transport, without the
// engines: the orchestrator's RemoteParticipant against a service process
// (forked) whose core answers at once, over ipc and tcp loopback, with
// boundary maps and forces of 0 (a fluid-only step), 1000 and 10000 bodies.
// The in-process participant with the same core is the baseline.
//
// Prints key=value lines: messaging_<transport>_bodies<N>_us_per_step (round
// trip of one step, serialization included). Never fails on timing.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

#include "in_process_participant.h"
#include "participant.h"
#include "remote_participant.h"
#include "serve.h"

namespace {

// Answers a step with forces on as many bodies as it was sent, and with the
// probes of the default dam break: what a fluid service returns.
class EchoCore : public cosim::ServiceCore {
 public:
  void handle(const cosim::wire::Request& request, cosim::wire::Reply& reply) override {
    reply.Clear();
    if (!request.has_step()) {
      if (request.has_finish()) reply.mutable_finish();
      if (request.has_hello()) reply.mutable_hello()->set_role("echo");
      return;
    }
    auto* step = reply.mutable_step();
    step->set_step(request.step().step());
    const auto& bodies = request.step().bodies();
    auto* forces = step->mutable_forces();
    for (int i = 0; i < bodies.id_size(); ++i) {
      forces->add_id(bodies.id(i));
      forces->add_fx(bodies.x(i));
      forces->add_fy(bodies.y(i));
      forces->add_torque(bodies.omega(i));
    }
    for (const char* name : {"front", "front_Z", "column", "column_H", "mass", "vmax"}) {
      auto* probe = step->add_probes();
      probe->set_name(name);
      probe->set_value(1.0);
    }
  }
};

void fill_request(cosim::wire::Request& request, int bodies) {
  auto* map = request.mutable_step()->mutable_bodies();
  map->Clear();
  for (int i = 0; i < bodies; ++i) {
    map->add_id(i);
    map->add_x(0.001 * i);
    map->add_y(0.002 * i);
    map->add_angle(0.1);
    map->add_vx(0.01);
    map->add_vy(-0.01);
    map->add_omega(0.5);
    map->add_radius(5e-4);
  }
  request.mutable_step()->mutable_outputs()->set_probes(true);
}

double microseconds_per_step(cosim::coupling::Participant& participant, int bodies, int steps) {
  cosim::wire::Request request;
  cosim::wire::Reply reply;
  fill_request(request, bodies);
  for (int warm = 0; warm < 20; ++warm) participant.exchange(request, reply);
  const auto start = std::chrono::steady_clock::now();
  for (int step = 1; step <= steps; ++step) {
    request.mutable_step()->set_step(step);
    participant.exchange(request, reply);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return 1e6 * seconds / steps;
}

void bench_remote(const std::string& transport, const std::string& endpoint, int bodies,
                  int steps) {
  const pid_t child = fork();
  if (child == 0) {
    EchoCore core;
    cosim::transport::ServeOptions options;
    options.role = "echo";
    cosim::transport::serve(core, endpoint, options);
    _exit(0);
  }
  {
    cosim::transport::RemoteParticipant participant("echo", endpoint);
    // The service serves nothing before a handshake.
    cosim::wire::Request hello;
    hello.mutable_hello();
    cosim::wire::Reply greeting;
    participant.exchange(hello, greeting);
    const double us = microseconds_per_step(participant, bodies, steps);
    std::printf("messaging_%s_bodies%d_us_per_step=%.2f\n", transport.c_str(), bodies, us);
    cosim::wire::Request finish;
    finish.mutable_finish();
    cosim::wire::Reply reply;
    participant.exchange(finish, reply);  // the child's serve() returns
  }
  waitpid(child, nullptr, 0);
}

}  // namespace

int main() {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  const std::string ipc = "ipc:///tmp/cosim-bench-" + std::to_string(getpid());
  const int port = 20000 + static_cast<int>(getpid() % 20000) * 2;
  for (const int bodies : {0, 1000, 10000}) {
    const int steps = bodies >= 10000 ? 300 : 3000;
    cosim::coupling::InProcessParticipant local("echo", std::make_unique<EchoCore>());
    std::printf("messaging_in_process_bodies%d_us_per_step=%.2f\n", bodies,
                microseconds_per_step(local, bodies, steps));
    bench_remote("ipc", ipc, bodies, steps);
    bench_remote("tcp", "tcp://127.0.0.1:" + std::to_string(port), bodies, steps);
  }
  return 0;
}
