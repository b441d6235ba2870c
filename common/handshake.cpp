#include "handshake.h"

#include <cstdio>

#include "scene_loader.h"

namespace cosim {

std::string scene_digest(const scene::Scene& scene) {
  const std::string text = scene_to_text(scene);
  uint64_t hash = 1469598103934665603ull;  // FNV-1a offset basis
  for (const unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ull;  // FNV prime
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return hex;
}

std::string hello_mismatch(const wire::Hello& hello, const std::string& digest,
                           const std::string& engine) {
  if (hello.protocol_version() != wire::PROTOCOL_CURRENT) {
    return "protocol version mismatch: peer speaks " + std::to_string(hello.protocol_version()) +
           ", this side speaks " + std::to_string(wire::PROTOCOL_CURRENT);
  }
  if (hello.scene_digest() != digest) {
    // Neither digest is named: the message goes back to a peer that has not
    // shown it belongs to this run.
    return "scene digest mismatch: the peer runs another scene (start both with the same scene "
           "file and --set overrides)";
  }
  if (!hello.engine().empty() && hello.engine() != engine) {
    return "engine mismatch: peer expects '" + hello.engine() + "', this side runs '" + engine +
           "'";
  }
  return "";
}

}  // namespace cosim
