// Error types that map onto granpack's exit codes (DESIGN.md):
//   InputError   -> exit 2 (bad usage or input; the message names the key,
//                   the value and what is allowed)
//   PhysicsError -> exit 1 (e.g. no equilibrium reached; with a diagnosis)
#pragma once

#include <stdexcept>
#include <string>

namespace granpack {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class PhysicsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace granpack
