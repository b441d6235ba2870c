#include "endpoint.h"

#include <charconv>

#include "bad_input.h"

namespace cosim::transport {

namespace {

constexpr std::string_view kIpc = "ipc://";
constexpr std::string_view kTcp = "tcp://";

struct TcpAddress {
  std::string host;
  int port = 0;
};

TcpAddress parse_tcp(const std::string& endpoint) {
  const std::string rest = endpoint.substr(kTcp.size());
  const size_t colon = rest.rfind(':');
  if (colon == std::string::npos) {
    throw BadInput("endpoint " + endpoint + ": a tcp endpoint needs a port (tcp://HOST:PORT)");
  }
  TcpAddress address;
  address.host = rest.substr(0, colon);
  const std::string port = rest.substr(colon + 1);
  const auto [end, error] = std::from_chars(port.data(), port.data() + port.size(), address.port);
  // The heartbeat listens on the next port, so the last port cannot be used.
  if (error != std::errc() || end != port.data() + port.size() || address.port < 1 ||
      address.port > 65534) {
    throw BadInput("endpoint " + endpoint + ": the port must be a number from 1 to 65534");
  }
  return address;
}

}  // namespace

void check_endpoint(const std::string& endpoint) {
  if (endpoint.rfind(kIpc, 0) == 0) {
    if (endpoint.size() == kIpc.size()) {
      throw BadInput("endpoint " + endpoint + ": an ipc endpoint needs a path (ipc:///tmp/name)");
    }
    return;
  }
  if (endpoint.rfind(kTcp, 0) == 0) {
    parse_tcp(endpoint);
    return;
  }
  throw BadInput("endpoint '" + endpoint + "': use ipc://PATH or tcp://HOST:PORT");
}

std::string bind_endpoint(const std::string& endpoint) {
  check_endpoint(endpoint);
  if (endpoint.rfind(kTcp, 0) != 0) return endpoint;
  const TcpAddress address = parse_tcp(endpoint);
  if (!address.host.empty()) return endpoint;
  return std::string(kTcp) + kDefaultBindAddress + ":" + std::to_string(address.port);
}

std::string connect_endpoint(const std::string& endpoint) {
  const std::string bound = bind_endpoint(endpoint);
  if (bound.rfind(kTcp, 0) != 0) return bound;
  const TcpAddress address = parse_tcp(bound);
  if (address.host != "*" && address.host != "0.0.0.0") return bound;
  return std::string(kTcp) + "127.0.0.1:" + std::to_string(address.port);
}

std::string heartbeat_endpoint(const std::string& endpoint) {
  check_endpoint(endpoint);
  if (endpoint.rfind(kIpc, 0) == 0) return endpoint + ".heartbeat";
  const TcpAddress address = parse_tcp(endpoint);
  return std::string(kTcp) + address.host + ":" + std::to_string(address.port + 1);
}

}  // namespace cosim::transport
