// CURVE on the services' tcp sockets: each service is a CURVE server that
// serves one client key, the orchestrator's. The launcher makes a key pair
// per run for each service and for the orchestrator, and hands them over in
// the environment (a command line is readable by every user); each program
// removes them from its environment once read. A peer without the keys is
// refused at the handshake, before a byte of it reaches a service's socket
// queue. ipc sockets need none: their folder is the owner's only.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <zmq.hpp>

namespace cosim::transport {

// A service's own secret key, and the public key of the one client it serves.
inline constexpr const char* kCurveSecretKeyVariable = "COSIM_CURVE_SECRET_KEY";
inline constexpr const char* kCurveClientKeyVariable = "COSIM_CURVE_CLIENT_KEY";
// The orchestrator's: its secret key (the same variable), and each service's
// public key (COSIM_CURVE_FLUID_KEY, COSIM_CURVE_GRAIN_KEY).
std::string curve_server_key_variable(const std::string& role);

// Z85 text, 40 characters each.
struct CurveKeyPair {
  std::string public_key;
  std::string secret_key;
};

// False when libzmq was built without CURVE.
bool curve_available();
// A fresh pair (libsodium's random source). Throws RunFailure without CURVE.
CurveKeyPair make_curve_key_pair();
// The public key of a Z85 secret key; empty if it is not one.
std::string curve_public_key_of(const std::string& secret_key);
// True for 40 characters of Z85 that decode to a key.
bool is_curve_key(const std::string& key);

struct CurveServerKeys {
  std::string secret_key;
  std::string client_public_key;
};

struct CurveClientKeys {
  std::string secret_key;
  std::string public_key;
  std::string server_public_key;
};

// A service's keys from the environment, removed from it; none when neither
// variable is set. Throws BadInput naming the variable when one is missing or
// not a key.
std::optional<CurveServerKeys> take_curve_server_keys_from_environment();

// The orchestrator's keys for each role from the environment, removed from
// it, for the services the launcher keyed.
class CurveClientEnvironment {
 public:
  // Reads (and removes) every variable; throws BadInput naming one that is
  // not a key, or a service key without the orchestrator's secret key.
  static CurveClientEnvironment take();
  // None when the launcher gave no key for this role's service.
  std::optional<CurveClientKeys> for_role(const std::string& role) const;

 private:
  std::string secret_key_;
  std::string public_key_;
  std::string fluid_key_;
  std::string grain_key_;
};

// Makes `socket` a CURVE server (before bind, where options take effect),
// its connections checked by a CurveAuthenticator of the same context.
void make_curve_server(zmq::socket_t& socket, const CurveServerKeys& keys);
// Makes `socket` a CURVE client of the server with that public key (before
// connect).
void make_curve_client(zmq::socket_t& socket, const CurveClientKeys& keys);

// Answers libzmq's authentication requests (ZAP) for the CURVE servers of
// one context, from its own thread: only the allowed client key is admitted.
// Without a handler libzmq admits any client that knows the server's key.
// Construct it before binding the servers; it must outlive them.
class CurveAuthenticator {
 public:
  CurveAuthenticator(zmq::context_t& context, const std::string& allowed_client_public_key);
  ~CurveAuthenticator();
  CurveAuthenticator(const CurveAuthenticator&) = delete;
  CurveAuthenticator& operator=(const CurveAuthenticator&) = delete;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace cosim::transport
