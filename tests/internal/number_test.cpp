// The number grammar of every text input (internal/number.h), tested once
// here; each loader's own tests check that it uses it.
#include "internal/number.h"

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include <gtest/gtest.h>

namespace gf {
namespace {

// The value of `text`, or NAN (never a parsed value) with a failure.
double Parsed(const std::string& text) {
  double value = NAN;
  const NumberStatus status = ParseDouble(text, &value);
  EXPECT_EQ(status, NumberStatus::kOk) << "'" << text << "'";
  return value;
}

NumberStatus DoubleStatus(const std::string& text) {
  double value = 12345.0;
  const NumberStatus status = ParseDouble(text, &value);
  if (status != NumberStatus::kOk) {
    EXPECT_EQ(value, 12345.0) << "a refused number must not set the value";
  }
  return status;
}

TEST(ParseDouble, DecimalNumbersKnownByHand) {
  EXPECT_EQ(Parsed("1"), 1.0);
  EXPECT_EQ(Parsed("+1.5"), 1.5);
  EXPECT_EQ(Parsed("-2e3"), -2000.0);
  EXPECT_EQ(Parsed(".5"), 0.5);
  EXPECT_EQ(Parsed("5."), 5.0);
  EXPECT_EQ(Parsed("1e308"), 1e308);
  EXPECT_EQ(Parsed("0"), 0.0);
  EXPECT_EQ(Parsed("010"), 10.0);  // leading zeros are decimal, not octal
  EXPECT_EQ(Parsed("2.5E-1"), 0.25);
  EXPECT_EQ(Parsed("1e+2"), 100.0);
  EXPECT_EQ(Parsed("-0.125"), -0.125);
  EXPECT_EQ(Parsed("0.1"), 0.1);  // rounded to nearest, as the compiler rounds the literal
  EXPECT_EQ(Parsed("1.7976931348623157e308"), DBL_MAX);
  EXPECT_EQ(Parsed("0e999999"), 0.0);  // zero to any power is zero, not an overflow
  EXPECT_TRUE(std::signbit(Parsed("-0")));
}

TEST(ParseDouble, UnderflowIsZeroWithItsSign) {
  EXPECT_EQ(Parsed("4.9406564584124654e-324"), std::numeric_limits<double>::denorm_min());
  const double tiny = Parsed("1e-400");
  EXPECT_EQ(tiny, 0.0);
  EXPECT_FALSE(std::signbit(tiny));
  const double negative_tiny = Parsed("-0.0001e-999");
  EXPECT_EQ(negative_tiny, 0.0);
  EXPECT_TRUE(std::signbit(negative_tiny));
}

TEST(ParseDouble, NotDecimalIsMalformed) {
  for (const char* text : {"0x10", "0X1p3", "1.2.3", "", " ", "1,5", "--1", "+-1", "-+1", "++1", "+", "-", ".",
                           "e5", "1e", "1e+", "1e-", "1e5.0", " 1", "1 ", "1\n", "\t1", "1_000", "1f", "1d", "0b1",
                           "1..", "..1", "1 2", "one"}) {
    EXPECT_EQ(DoubleStatus(text), NumberStatus::kMalformed) << "'" << text << "'";
  }
  EXPECT_EQ(DoubleStatus(std::string("1\0", 2)), NumberStatus::kMalformed);
}

TEST(ParseDouble, InfinityNanAndOverflowAreNotFinite) {
  for (const char* text : {"inf", "-inf", "+inf", "INF", "Infinity", "-infinity", "nan", "-nan", "NaN", "nan(1)",
                           "1e999", "-1e999", "1.8e308", "100000e304"}) {
    EXPECT_EQ(DoubleStatus(text), NumberStatus::kNotFinite) << "'" << text << "'";
  }
  // Spellings that are neither: malformed.
  for (const char* text : {"in", "infinit", "nan(", "nanx", "inf1"}) {
    EXPECT_EQ(DoubleStatus(text), NumberStatus::kMalformed) << "'" << text << "'";
  }
}

TEST(ParseInteger, DecimalIntegersKnownByHand) {
  std::int64_t value = 0;
  EXPECT_EQ(ParseInteger("7", &value), NumberStatus::kOk);
  EXPECT_EQ(value, 7);
  EXPECT_EQ(ParseInteger("+7", &value), NumberStatus::kOk);
  EXPECT_EQ(value, 7);
  EXPECT_EQ(ParseInteger("-12", &value), NumberStatus::kOk);
  EXPECT_EQ(value, -12);
  EXPECT_EQ(ParseInteger("007", &value), NumberStatus::kOk);
  EXPECT_EQ(value, 7);
  EXPECT_EQ(ParseInteger("-0", &value), NumberStatus::kOk);
  EXPECT_EQ(value, 0);
  EXPECT_EQ(ParseInteger("9223372036854775807", &value), NumberStatus::kOk);
  EXPECT_EQ(value, std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(ParseInteger("-9223372036854775808", &value), NumberStatus::kOk);
  EXPECT_EQ(value, std::numeric_limits<std::int64_t>::min());
}

TEST(ParseInteger, MalformedAndOutOfRange) {
  std::int64_t value = 99;
  for (const char* text : {"", " ", "0x10", "1.0", "1e3", "1.", "--1", "+-1", "+", "-", " 1", "1 ", "1,000", "inf",
                           "nan", "12a"}) {
    EXPECT_EQ(ParseInteger(text, &value), NumberStatus::kMalformed) << "'" << text << "'";
  }
  EXPECT_EQ(ParseInteger("9223372036854775808", &value), NumberStatus::kOutOfRange);
  EXPECT_EQ(ParseInteger("-9223372036854775809", &value), NumberStatus::kOutOfRange);
  EXPECT_EQ(ParseInteger("6", 0, 5, &value), NumberStatus::kOutOfRange);
  EXPECT_EQ(ParseInteger("-1", 0, 5, &value), NumberStatus::kOutOfRange);
  EXPECT_EQ(value, 99) << "a refused integer must not set the value";
  EXPECT_EQ(ParseInteger("5", 0, 5, &value), NumberStatus::kOk);
  EXPECT_EQ(value, 5);
  EXPECT_EQ(ParseInteger("0", 0, 5, &value), NumberStatus::kOk);
  EXPECT_EQ(value, 0);
}

TEST(ParseUnsigned, TheWholeUnsignedRangeAndNothingBelowIt) {
  std::uint64_t value = 99;
  EXPECT_EQ(ParseUnsigned("18446744073709551615", &value), NumberStatus::kOk);  // 2^64 - 1
  EXPECT_EQ(value, std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(ParseUnsigned("+42", &value), NumberStatus::kOk);
  EXPECT_EQ(value, 42u);
  EXPECT_EQ(ParseUnsigned("007", &value), NumberStatus::kOk);  // decimal, not octal
  EXPECT_EQ(value, 7u);
  value = 99;
  EXPECT_EQ(ParseUnsigned("18446744073709551616", &value), NumberStatus::kOutOfRange);  // 2^64
  EXPECT_EQ(ParseUnsigned("-1", &value), NumberStatus::kOutOfRange);
  EXPECT_EQ(ParseUnsigned("-0", &value), NumberStatus::kOutOfRange);
  for (const char* text : {"", "+", "-", "0x10", "1e3", "1.0", " 1", "1 ", "+-1", "inf"}) {
    EXPECT_EQ(ParseUnsigned(text, &value), NumberStatus::kMalformed) << "'" << text << "'";
  }
  EXPECT_EQ(value, 99u) << "a refused integer must not set the value";
}

TEST(TrimBlanks, RemovesWhiteSpaceAtBothEndsOnly) {
  EXPECT_EQ(TrimBlanks("  1.5\t"), "1.5");
  EXPECT_EQ(TrimBlanks("\r\n 1 2 \v\f"), "1 2");
  EXPECT_EQ(TrimBlanks(" \t "), "");
  EXPECT_EQ(TrimBlanks(""), "");
  EXPECT_EQ(TrimBlanks("x"), "x");
}

}  // namespace
}  // namespace gf
