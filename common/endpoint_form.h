// The form of a ZeroMQ endpoint given by a user (an option or a scene
// field), checked before any socket sees it: libzmq refuses a garbled one
// without saying which option it came from, and takes a port past 65535
// modulo 65536, binding another port than the one asked for.
#pragma once

#include <string>

namespace cosim {

// Empty when `endpoint` is ipc://PATH, inproc://NAME or tcp://HOST:PORT with
// PORT from 1 to max_port (or `*` when allow_any_port: a port the system
// picks); else what is wrong, for a message that names the option.
inline std::string endpoint_form_problem(const std::string& endpoint, int max_port,
                                         bool allow_any_port) {
  auto has_space = [](const std::string& text) {
    for (const char c : text) {
      if (static_cast<unsigned char>(c) <= ' ' || c == 0x7f) return true;
    }
    return false;
  };
  if (endpoint.empty()) return "an endpoint cannot be empty";
  if (has_space(endpoint)) return "'" + endpoint + "' has a space or control character";
  for (const std::string scheme : {"ipc://", "inproc://"}) {
    if (endpoint.rfind(scheme, 0) == 0) {
      if (endpoint.size() == scheme.size()) {
        return "'" + endpoint + "': " + scheme + " needs a name after it";
      }
      return "";
    }
  }
  const std::string tcp = "tcp://";
  if (endpoint.rfind(tcp, 0) != 0) {
    return "'" + endpoint + "' is not an endpoint: use tcp://HOST:PORT or ipc://PATH";
  }
  const std::string address = endpoint.substr(tcp.size());
  const size_t colon = address.rfind(':');
  const std::string port_range =
      "a port from 1 to " + std::to_string(max_port) + (allow_any_port ? " (or *)" : "");
  if (colon == std::string::npos) {
    return "'" + endpoint + "' needs a port: tcp://HOST:PORT with " + port_range;
  }
  const std::string host = address.substr(0, colon);
  const std::string port = address.substr(colon + 1);
  if (host.empty()) return "'" + endpoint + "' needs a host before the port";
  if (host.front() == '[' && host.back() != ']') {
    return "'" + endpoint + "': an IPv6 host goes in brackets, tcp://[::1]:PORT";
  }
  if (port == "*" && allow_any_port) return "";
  bool digits = !port.empty() && port.size() <= 5;
  for (const char c : port) digits = digits && c >= '0' && c <= '9';
  const long number = digits ? std::stol(port) : -1;
  if (number < 1 || number > max_port) {
    return "'" + endpoint + "': the port '" + port + "' is not " + port_range;
  }
  return "";
}

}  // namespace cosim
