// Errors in what the user gave us: a scene file, an override, a command line.
// Programs turn these into exit code 2, with nothing written.
#pragma once

#include <stdexcept>
#include <string>

namespace cosim {

class BadInput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A failure during a run (instability, lost service): exit code 3.
class RunFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace cosim
