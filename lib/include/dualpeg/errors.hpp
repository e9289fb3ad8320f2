// dualpeg — the two kinds of failure a caller must tell apart.
//
// InputError: the caller gave something the model refuses (a field out of its
// domain, a mode the geometry cannot have, a malformed file). The CLI prints the
// message on stderr and exits with status 2.
// SolverError: the input was fine but a numerical method failed (an optimizer
// did not converge, a system was singular where the theory says it cannot be).
// The CLI exits with status 3. Neither is ever turned into a number.
#pragma once

#include <stdexcept>
#include <string>

namespace dualpeg {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace dualpeg
