// Endpoints of the services: `ipc://PATH` (the default, one machine) and
// `tcp://HOST:PORT` (services on other hosts). Each service listens on two
// endpoints: its requests endpoint and, beside it, a heartbeat endpoint
// derived from the first, so that one address is all a peer needs to know.
#pragma once

#include <string>

namespace cosim::transport {

// Where a tcp service listens unless told otherwise: loopback only, so a
// service is not reachable from the network by accident.
inline constexpr const char* kDefaultBindAddress = "127.0.0.1";

// Checks the form of an endpoint; throws BadInput naming what is wrong.
void check_endpoint(const std::string& endpoint);

// The endpoint a service binds: `tcp://:PORT` means the default bind address.
std::string bind_endpoint(const std::string& endpoint);

// The endpoint a client connects to: a service bound to every interface
// (`*` or 0.0.0.0) is reached through loopback.
std::string connect_endpoint(const std::string& endpoint);

// The heartbeat endpoint beside a requests endpoint: `ipc://PATH.heartbeat`,
// or the next tcp port on the same host.
std::string heartbeat_endpoint(const std::string& endpoint);

}  // namespace cosim::transport
