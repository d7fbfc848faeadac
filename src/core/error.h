// Error types that map onto granpack's exit codes (docs/cli.md "Common to every command"):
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

// A packing refused because it is not at equilibrium: bad input (exit 2)
// to the command line, granpack.ConvergenceError in Python.
class NotAtEquilibrium : public InputError {
 public:
  using InputError::InputError;
};

// An input file that is not there: bad input (exit 2) to the command line,
// FileNotFoundError in Python.
class MissingFile : public InputError {
 public:
  using InputError::InputError;
};

// "<file>: <message>", unless the message already starts with the file: for
// readers passing on a check that does not know which file it is checking.
inline std::string in_file(const std::string& file, const std::string& message) {
  return message.rfind(file, 0) == 0 ? message : file + ": " + message;
}

}  // namespace granpack
