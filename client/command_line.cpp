#include "command_line.h"

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <utility>

#include "endpoint_form.h"

namespace cosim::client {

CommandLine::CommandLine(std::string program, const char* usage, int argc, char** argv)
    : program_(std::move(program)), usage_(usage), argc_(argc), argv_(argv) {}

bool CommandLine::next() {
  if (index_ + 1 >= argc_) return false;
  word_ = argv_[++index_];
  if (word_ == "--help" || word_ == "-h") {
    std::fputs(usage_, stdout);
    std::exit(0);
  }
  return true;
}

std::string CommandLine::value() {
  if (index_ + 1 >= argc_) fail(word_ + " needs a value");
  if (argv_[index_ + 1][0] == '\0') fail(word_ + ": the value is empty");
  return argv_[++index_];
}

double CommandLine::positive_value() {
  const std::string text = value();
  char* end = nullptr;
  const double number = std::strtod(text.c_str(), &end);
  if (text.empty() || end == text.c_str() || *end != '\0' || !(number > 0))
    fail(word_ + " needs a positive number, got '" + text + "'");
  return number;
}

void CommandLine::fail(const std::string& message) const {
  std::fprintf(stderr, "%s: %s (see --help)\n", program_.c_str(), message.c_str());
  std::exit(2);
}

void require_endpoint_form(const std::string& program, const std::string& endpoint) {
  const std::string problem = endpoint_form_problem(endpoint, 65535, false);
  if (!problem.empty()) {
    std::fprintf(stderr, "%s: ENDPOINT: %s (see --help)\n", program.c_str(), problem.c_str());
    std::exit(2);
  }
}

std::unique_ptr<FrameSubscriber> subscribe_or_exit(const std::string& program,
                                                   const std::string& endpoint,
                                                   const std::string& server_key) {
  require_endpoint_form(program, endpoint);
  try {
    return std::make_unique<FrameSubscriber>(
        endpoint, server_key.empty() ? std::string() : read_server_key(server_key));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", program.c_str(), e.what());
    std::exit(2);
  }
}

}  // namespace cosim::client
