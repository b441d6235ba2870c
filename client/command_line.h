// The command line every client program shares: --help, flags that take the
// next word as their value, positional words, and one way to fail (the
// program's name, the problem, a pointer to --help, exit code 2).
#pragma once

#include <memory>
#include <string>

#include "frame_subscriber.h"

namespace cosim::client {

class CommandLine {
 public:
  CommandLine(std::string program, const char* usage, int argc, char** argv);

  // Moves to the next word; false when none is left. --help and -h print the
  // usage and exit 0.
  bool next();
  const std::string& word() const { return word_; }
  bool is_flag() const { return word_.rfind("--", 0) == 0; }
  // The current flag's value: the word after it.
  std::string value();
  // The current flag's value as a number > 0.
  double positive_value();

  [[noreturn]] void fail(const std::string& message) const;
  const std::string& program() const { return program_; }

 private:
  std::string program_;
  const char* usage_;
  int argc_;
  char** argv_;
  int index_ = 0;
  std::string word_;
};

// The ENDPOINT argument's form (endpoint_form.h), checked before any socket
// sees it; a bad one is "<program>: ENDPOINT: <why>", exit code 2.
void require_endpoint_form(const std::string& program, const std::string& endpoint);

// A subscriber on endpoint, CURVE-encrypted when server_key (the key, or a
// file holding it) is not empty. A bad key or endpoint is a bad argument:
// "<program>: <why>", exit code 2.
std::unique_ptr<FrameSubscriber> subscribe_or_exit(const std::string& program,
                                                   const std::string& endpoint,
                                                   const std::string& server_key);

}  // namespace cosim::client
