// The handshake both ends of a connection run before the first step: the
// orchestrator's Hello names the protocol version, the scene's digest and
// the engine it expects; a service refuses a Hello that does not match its
// own.
#pragma once

#include <string>

#include "cosim.pb.h"
#include "scene.pb.h"

namespace cosim {

// 64-bit FNV-1a of the canonical scene text, as 16 hex digits: both ends of a
// connection must run the same scene, overrides included.
std::string scene_digest(const scene::Scene& scene);

// Checks a Hello against this side's version, digest and engine; returns an
// empty string when they match, else the reason.
std::string hello_mismatch(const wire::Hello& hello, const std::string& digest,
                           const std::string& engine);

}  // namespace cosim
