// guidefield — errors at the API boundary.
//
// Every failure a caller can cause (a bad file, a bad argument) is reported as
// a gf::Error (or a subclass) whose what() is one line saying which input is
// wrong and how. Internal invariants use GF_CHECK (check.h) instead.
#pragma once

#include <stdexcept>
#include <string>

namespace gf {

// Base of every exception guidefield throws on purpose.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// A file or value supplied by the user is missing, malformed or out of range.
// The message names the file (or argument) first: "scene.json: bounds: ...".
class InputError : public Error {
 public:
  using Error::Error;
};

// A failure inside a dependency (Embree, Ceres, FLANN, the file system).
class RuntimeFailure : public Error {
 public:
  using Error::Error;
};

}  // namespace gf
