#include "internal/number.h"

#include <cctype>
#include <charconv>
#include <limits>
#include <system_error>

namespace gf {
namespace {

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

bool EqualsNoCase(std::string_view text, std::string_view lower) {
  if (text.size() != lower.size()) return false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(text[i])) != lower[i]) return false;
  }
  return true;
}

// What strtod and from_chars would read as an infinity or a NaN. These are
// refused as "not finite" rather than "malformed", so that a message can say
// what is wrong with them.
bool SpellsNonFinite(std::string_view unsigned_text) {
  if (EqualsNoCase(unsigned_text, "inf") || EqualsNoCase(unsigned_text, "infinity") ||
      EqualsNoCase(unsigned_text, "nan")) {
    return true;
  }
  return unsigned_text.size() >= 5 && EqualsNoCase(unsigned_text.substr(0, 4), "nan(") &&
         unsigned_text.back() == ')';
}

// Where `text`, after its sign, stops being digits.
std::size_t Digits(std::string_view text, std::size_t at) {
  while (at < text.size() && IsDigit(text[at])) ++at;
  return at;
}

}  // namespace

NumberStatus ParseDouble(std::string_view text, double* value) {
  const bool has_sign = !text.empty() && (text[0] == '+' || text[0] == '-');
  const bool negative = has_sign && text[0] == '-';
  const std::size_t begin = has_sign ? 1 : 0;
  if (SpellsNonFinite(text.substr(begin))) return NumberStatus::kNotFinite;

  // The grammar, checked here so that nothing else from_chars or strtod
  // would take (hexadecimal, "inf", a second sign) can pass.
  std::size_t at = Digits(text, begin);
  const std::size_t integer_digits = at - begin;
  std::size_t fraction_digits = 0;
  std::size_t fraction_begin = at;
  if (at < text.size() && text[at] == '.') {
    fraction_begin = at + 1;
    at = Digits(text, fraction_begin);
    fraction_digits = at - fraction_begin;
  }
  if (integer_digits + fraction_digits == 0) return NumberStatus::kMalformed;
  long long exponent = 0;
  if (at < text.size() && (text[at] == 'e' || text[at] == 'E')) {
    ++at;
    bool exponent_negative = false;
    if (at < text.size() && (text[at] == '+' || text[at] == '-')) exponent_negative = text[at++] == '-';
    const std::size_t exponent_begin = at;
    for (; at < text.size() && IsDigit(text[at]); ++at) {
      if (exponent < 1000000000LL) exponent = exponent * 10 + (text[at] - '0');  // saturates: only its sign matters
    }
    if (at == exponent_begin) return NumberStatus::kMalformed;
    if (exponent_negative) exponent = -exponent;
  }
  if (at != text.size()) return NumberStatus::kMalformed;

  double parsed = 0.0;
  const char* first = text.data() + (negative ? 0 : begin);  // from_chars takes '-' but not '+'
  const char* last = text.data() + text.size();
  const auto [end, error] = std::from_chars(first, last, parsed);
  if (end != last) return NumberStatus::kMalformed;  // cannot happen: from_chars reads this grammar
  if (error == std::errc::result_out_of_range) {
    // Overflow or underflow; the decimal exponent of the first significant
    // digit says which (out of range means beyond 1e308 or below 1e-323).
    std::size_t leading_zeros = 0;
    while (leading_zeros < integer_digits && text[begin + leading_zeros] == '0') ++leading_zeros;
    long long magnitude = 0;
    if (leading_zeros < integer_digits) {
      magnitude = exponent + static_cast<long long>(integer_digits - leading_zeros) - 1;
    } else {
      std::size_t zeros = 0;
      while (zeros < fraction_digits && text[fraction_begin + zeros] == '0') ++zeros;
      magnitude = exponent - static_cast<long long>(zeros) - 1;
    }
    if (magnitude >= 0) return NumberStatus::kNotFinite;
    *value = negative ? -0.0 : 0.0;
    return NumberStatus::kOk;
  }
  if (error != std::errc()) return NumberStatus::kMalformed;
  *value = parsed;
  return NumberStatus::kOk;
}

NumberStatus ParseInteger(std::string_view text, std::int64_t min, std::int64_t max, std::int64_t* value) {
  const bool has_sign = !text.empty() && (text[0] == '+' || text[0] == '-');
  const std::size_t begin = has_sign ? 1 : 0;
  if (begin == text.size() || Digits(text, begin) != text.size()) return NumberStatus::kMalformed;
  std::int64_t parsed = 0;
  const char* first = text.data() + (text[0] == '+' ? 1 : 0);
  const char* last = text.data() + text.size();
  const auto [end, error] = std::from_chars(first, last, parsed);
  if (error == std::errc::result_out_of_range) return NumberStatus::kOutOfRange;
  if (error != std::errc() || end != last) return NumberStatus::kMalformed;
  if (parsed < min || parsed > max) return NumberStatus::kOutOfRange;
  *value = parsed;
  return NumberStatus::kOk;
}

NumberStatus ParseInteger(std::string_view text, std::int64_t* value) {
  using Limits = std::numeric_limits<std::int64_t>;
  return ParseInteger(text, Limits::min(), Limits::max(), value);
}

NumberStatus ParseUnsigned(std::string_view text, std::uint64_t* value) {
  const bool has_sign = !text.empty() && (text[0] == '+' || text[0] == '-');
  const std::size_t begin = has_sign ? 1 : 0;
  if (begin == text.size() || Digits(text, begin) != text.size()) return NumberStatus::kMalformed;
  if (text[0] == '-') {  // the grammar's integer, but below 0 ("-0" included: a sign says it meant negative)
    return NumberStatus::kOutOfRange;
  }
  std::uint64_t parsed = 0;
  const char* last = text.data() + text.size();
  const auto [end, error] = std::from_chars(text.data() + begin, last, parsed);
  if (error == std::errc::result_out_of_range) return NumberStatus::kOutOfRange;
  if (error != std::errc() || end != last) return NumberStatus::kMalformed;
  *value = parsed;
  return NumberStatus::kOk;
}

std::string_view TrimBlanks(std::string_view text) {
  constexpr std::string_view kBlanks = " \t\r\n\v\f";
  const std::size_t first = text.find_first_not_of(kBlanks);
  if (first == std::string_view::npos) return {};
  return text.substr(first, text.find_last_not_of(kBlanks) - first + 1);
}

}  // namespace gf
