// What a service does with one request, without any transport: the fluid and
// grain services' logic. The same object answers in-process calls (tests, the
// --in-process mode) and, behind a ZeroMQ socket, remote ones. It sits in
// common, not with the transport, so that the cores implement it without
// linking ZeroMQ.
#pragma once

#include <stdexcept>
#include <string>

#include "cosim.pb.h"
#include "handshake.h"

namespace cosim {

// A request the service refuses before its engine acts on it (out of order,
// inconsistent, non-finite, a label that is not a plain name): the reply is
// a non-fatal Error and the service goes on serving, unlike after an engine
// failure.
class RequestRejected : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Output labels become parts of file names: only letters, digits and
// . + - _ (up to 64), so that no request can name a path. Throws
// RequestRejected naming the field otherwise.
inline void check_output_label(const std::string& label, const char* field) {
  bool plain = label.size() <= 64;
  for (const char c : label) {
    const bool allowed = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                         (c >= '0' && c <= '9') || c == '.' || c == '+' || c == '-' || c == '_';
    plain = plain && allowed;
  }
  if (!plain) {
    throw RequestRejected(std::string(field) +
                          " must be a plain name (letters, digits, . + - _; up to 64)");
  }
}

// A service answers the Hello with the handshake's check (handshake.h).
class ServiceCore {
 public:
  virtual ~ServiceCore() = default;
  // Never throws: failures become an Error reply (fatal when the engine
  // cannot go on).
  virtual void handle(const wire::Request& request, wire::Reply& reply) = 0;
};

}  // namespace cosim
