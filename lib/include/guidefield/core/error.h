// guidefield — errors at the API boundary.
//
// Every failure a caller can cause (a bad file, a bad argument) is reported as
// a gf::Error (or a subclass) whose what() is one line saying which input is
// wrong and how. Internal invariants use GF_CHECK (check.h) instead.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace gf {

// The longest message an Error keeps, in bytes; a longer one is cut.
inline constexpr std::size_t kMaxMessageBytes = 2000;

// `text` as it may be shown on one terminal line: valid UTF-8 is kept; a
// control character (line breaks and ESC included, C1 controls too) and every
// byte that is not part of valid UTF-8 is written as \xNN; after `max_bytes`
// bytes of input the rest is cut and "..." appended (never inside a UTF-8
// sequence). Values quoted from input files go through this, so a file can
// never colour, clear or split the user's terminal.
std::string PrintableText(std::string_view text, std::size_t max_bytes = kMaxMessageBytes);

// Base of every exception guidefield throws on purpose. what() is
// PrintableText(message): always one printable line, whatever the input
// quoted in it.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message);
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
