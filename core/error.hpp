// Errors raised by core/: every message names the file and, where it can, the line or element.
#pragma once

#include <stdexcept>
#include <string>

namespace fg {

// Bad input data: a file that is missing, unparsable or inconsistent, or arrays that disagree.
// what() is the full user-facing message, e.g. "face.obj:12: face index 9999 out of range (the
// mesh has 5000 vertices)".
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A numerical method that cannot proceed (singular system, too few constraints, ...).
class SolveError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace fg
