// One convention for errors (docs/conventions.md):
//   - internal invariants: assert;
//   - bad parameters to a core API: std::invalid_argument (the cores throw it);
//   - bad user input (files, flags, requests): InputError, whose message names the source
//     (file, line or key) and what is wrong; the CLI prints it and exits with status 2.
#pragma once

#include <stdexcept>
#include <string>

namespace echelon {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace echelon
