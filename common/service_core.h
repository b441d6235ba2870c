// What a service does with one request, without any transport: the fluid and
// grain services' logic. The same object answers in-process calls (tests, the
// --in-process mode) and, behind a ZeroMQ socket, remote ones.
#pragma once

#include <string>

#include "cosim.pb.h"
#include "scene.pb.h"

namespace cosim {

class ServiceCore {
 public:
  virtual ~ServiceCore() = default;
  // Never throws: failures become an Error reply (fatal when the engine
  // cannot go on).
  virtual void handle(const wire::Request& request, wire::Reply& reply) = 0;
};

// 64-bit FNV-1a of the canonical scene text, as 16 hex digits: both ends of a
// connection must run the same scene, overrides included.
std::string scene_digest(const scene::Scene& scene);

// Checks a Hello against this side's version, digest and engine; returns an
// empty string when they match, else the reason.
std::string hello_mismatch(const wire::Hello& hello, const std::string& digest,
                           const std::string& engine);

}  // namespace cosim
