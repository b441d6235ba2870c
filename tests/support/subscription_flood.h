// A peer that floods a socket with distinct subscriptions, spoken as raw
// ZMTP 3.0 over a TCP socket so that the flooder itself keeps no
// subscription tree (a ZeroMQ SUB socket would, in the test's own memory),
// and the test process's resident memory, for the bound the flood must keep.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>

namespace cosim::testing_support {

// A loopback port P with P + 1 free too, as the kernel hands them out now.
inline int free_port_pair() {
  for (int attempt = 0; attempt < 50; ++attempt) {
    const int probe = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t length = sizeof address;
    bind(probe, reinterpret_cast<sockaddr*>(&address), sizeof address);
    getsockname(probe, reinterpret_cast<sockaddr*>(&address), &length);
    const int port = ntohs(address.sin_port);
    const int next = socket(AF_INET, SOCK_STREAM, 0);
    address.sin_port = htons(static_cast<uint16_t>(port + 1));
    const bool next_free = bind(next, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0;
    close(next);
    close(probe);
    if (next_free && port < 65534) return port;
  }
  throw std::runtime_error("no free port pair");
}

// VmRSS of this process, bytes.
inline int64_t resident_bytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stoll(line.substr(6)) * 1024;
  }
  return -1;
}

// Connects to the publisher on 127.0.0.1:port and sends `count` distinct
// subscriptions of `topic_bytes` random bytes each, then keeps the
// connection open for `hold` (closing at once, with the publisher's greeting
// unread, would reset the connection and lose the subscriptions in flight).
// Returns how many were sent (fewer if the publisher stopped reading for
// 10 s).
// `socket_type` is what the flooder claims to be ("SUB", "DEALER", ...).
inline int64_t flood_subscriptions(int port, int64_t count, int topic_bytes,
                                   std::chrono::milliseconds hold,
                                   const std::string& socket_type = "SUB") {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = htons(static_cast<uint16_t>(port));
  if (connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    close(fd);
    throw std::runtime_error("cannot connect to port " + std::to_string(port));
  }
  timeval timeout{10, 0};
  setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &timeout, sizeof timeout);
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  auto send_all = [fd](const std::string& bytes) {
    size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = send(fd, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
      if (n <= 0) return false;
      done += static_cast<size_t>(n);
    }
    return true;
  };
  // Greeting: signature, version 3.0, the NULL mechanism, as a client.
  std::string greeting(64, '\0');
  greeting[0] = '\xff';
  greeting[9] = '\x7f';
  greeting[10] = 3;
  greeting.replace(12, 4, "NULL");
  send_all(greeting);
  char peer[64];
  for (size_t got = 0; got < sizeof peer;) {
    const ssize_t n = recv(fd, peer + got, sizeof peer - got, 0);
    if (n <= 0) break;
    got += static_cast<size_t>(n);
  }
  // READY with the Socket-Type property.
  const std::string ready = std::string("\x05READY", 6) + "\x0bSocket-Type" + std::string(3, '\0') +
                            static_cast<char>(socket_type.size()) + socket_type;
  send_all(std::string("\x04", 1) + static_cast<char>(ready.size()) + ready);
  std::mt19937 random(17);
  std::uniform_int_distribution<int> byte(0, 255);
  int64_t sent = 0;
  std::string batch;
  while (sent < count) {
    batch.clear();
    for (int k = 0; k < 1000 && sent + k < count; ++k) {
      // A short message frame: flags 0, size, then 1 (subscribe) and the topic.
      batch += '\0';
      batch += static_cast<char>(topic_bytes + 1);
      batch += '\x01';
      for (int b = 0; b < topic_bytes; ++b) batch += static_cast<char>(byte(random));
    }
    if (!send_all(batch)) break;
    sent += std::min<int64_t>(1000, count - sent);
  }
  std::this_thread::sleep_for(hold);
  // Reads what the publisher sent (greeting, READY), so that closing does
  // not reset the connection.
  char drain[4096];
  while (recv(fd, drain, sizeof drain, MSG_DONTWAIT) > 0) {
  }
  close(fd);
  return sent;
}

}  // namespace cosim::testing_support
