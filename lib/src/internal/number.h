// Internal: the one grammar for numbers in guidefield's text inputs (mesh
// files, COLMAP text, scenario CSV, command-line arguments; JSON numbers are
// JSON's own). docs/scenes.md, "Numbers in text files and arguments", is the
// user's description of it.
//
//   number  := sign? mantissa exponent?
//   sign    := '+' | '-'
//   mantissa:= digits ('.' digits?)? | '.' digits
//   exponent:= ('e' | 'E') sign? digits
//   integer := sign? digits
//
// Decimal only: no hexadecimal ("0x10"), no "inf", "nan" or "infinity", no
// digit separators, no white space or other bytes before or after (callers
// that allow white space around a field trim it first, with TrimBlanks).
// Leading zeros are decimal ("010" is ten). Parsing does not depend on the
// C or C++ locale.
#pragma once

#include <cstdint>
#include <string_view>

namespace gf {

enum class NumberStatus {
  kOk,
  kMalformed,   // not the grammar above
  kNotFinite,   // a double: "inf", "nan", "infinity" (any case, signed), or beyond ±DBL_MAX ("1e999")
  kOutOfRange,  // an integer: outside the caller's [min, max] (or int64)
};

// The whole of `text` as a double, rounded to nearest. A value too small for
// a double becomes ±0 (underflow is not an error; overflow is). Sets *value
// only on kOk.
NumberStatus ParseDouble(std::string_view text, double* value);

// The whole of `text` as a decimal integer in [min, max]. Sets *value only
// on kOk.
NumberStatus ParseInteger(std::string_view text, std::int64_t min, std::int64_t max, std::int64_t* value);
NumberStatus ParseInteger(std::string_view text, std::int64_t* value);

// The whole of `text` as a decimal integer in [0, 2⁶⁴ − 1] (an optional '+';
// a '-' is kOutOfRange). Sets *value only on kOk.
NumberStatus ParseUnsigned(std::string_view text, std::uint64_t* value);

// `text` without the spaces and tabs (and \r, \n, \v, \f) at either end.
std::string_view TrimBlanks(std::string_view text);

}  // namespace gf
