// The one set of JSON helpers (internal/json_util.h), tested once here; the
// loaders' tests check their own keys.
#include "internal/json_util.h"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "test_util.h"

namespace gf {
namespace {

using json_util::json;

std::string ParseError(const std::string& text, const json_util::ListNaming* list = nullptr) {
  return test::InputErrorMessage("f.json: ", [&] { json_util::Parse(text, "f.json", list); });
}

TEST(JsonUtil, MalformedJsonIsOneLineNamingTheFile) {
  const std::string message = ParseError("{\"a\": [1,\n 2,]}");
  EXPECT_EQ(message.rfind("f.json: malformed JSON: ", 0), 0u) << message;
  EXPECT_CONTAINS(message, "line 2");
  EXPECT_CONTAINS(ParseError("{\"a\": NaN}"), "malformed JSON");
}

TEST(JsonUtil, NumberBeyondADoubleIsNamed) {
  EXPECT_EQ(ParseError(R"({"view": {"width": 4, "fov_deg": 1e999}})"),
            "f.json: view.fov_deg is not a finite number (1e999 is out of the range of a double)");
  EXPECT_EQ(ParseError(R"({"poses": [{}, {"phi": 1, "gradient": [0, -1e400, 0]}]})"),
            "f.json: poses[1].gradient[1] is not a finite number (-1e400 is out of the range of a double)");
  const json_util::ListNaming cameras{"cameras", "camera"};
  EXPECT_EQ(ParseError(R"({"cameras": [{}, {"name": "b", "position": [1e999]}]})", &cameras),
            "f.json: camera 1 (b): position[0] is not a finite number (1e999 is out of the range of a double)");
}

TEST(JsonUtil, FileNotFound) {
  const std::string missing = test::ScratchDir() + "/none.json";
  EXPECT_EQ(test::InputErrorMessage(missing, [&] { json_util::ParseFile(missing); }), missing + ": file not found");
}

TEST(JsonUtil, RequireOnlyKeys) {
  const json object = json::parse(R"({"width": 1, "fps": 30})");
  EXPECT_EQ(test::InputErrorMessage("v", [&] { json_util::RequireOnlyKeys(object, {"width", "height"}, "v"); }),
            "v: unknown key \"fps\" (allowed: width, height)");
  EXPECT_NO_THROW(json_util::RequireOnlyKeys(object, {"width", "fps"}, "v"));
  EXPECT_EQ(test::InputErrorMessage("v", [&] { json_util::RequireOnlyKeys(json::array(), {"width"}, "v"); }),
            "v: expected a JSON object (got array)");
  const json multiline = json::parse("{\"a\\nb\": 1}");
  EXPECT_EQ(test::InputErrorMessage("v", [&] { json_util::RequireOnlyKeys(multiline, {"a"}, "v"); }),
            "v: unknown key \"a b\" (allowed: a)");
}

TEST(JsonUtil, NumbersAndStrings) {
  const json o = json::parse(R"({"x": -2.5, "n": 7, "big": 3000000000, "s": "t", "f": 40.0})");
  EXPECT_EQ(json_util::FiniteNumber(o, "x", "w"), -2.5);
  EXPECT_EQ(json_util::FiniteNumberOr(o, "y", 4.0, "w"), 4.0);
  EXPECT_EQ(test::InputErrorMessage("w", [&] { json_util::FiniteNumber(o, "y", "w"); }), "w: y is missing");
  EXPECT_EQ(test::InputErrorMessage("w", [&] { json_util::FiniteNumber(o, "s", "w"); }),
            "w: s is not a number (got string)");
  EXPECT_EQ(json_util::FiniteValue(json(std::numeric_limits<double>::max()), "v", "w"),
            std::numeric_limits<double>::max());
  EXPECT_EQ(test::InputErrorMessage("w", [&] { json_util::FiniteValue(json(INFINITY), "v", "w"); }),
            "w: v is not a finite number");

  EXPECT_EQ(json_util::IntegerOr(o, "n", 0, "w"), 7);
  EXPECT_EQ(json_util::IntegerOr(o, "m", -3, "w"), -3);
  EXPECT_EQ(test::InputErrorMessage("w", [&] { json_util::IntegerOr(o, "big", 0, "w"); }),
            "w: big must be an integer in [-1000000000, 1000000000], got 3000000000");
  EXPECT_EQ(test::InputErrorMessage("w", [&] { json_util::IntegerOr(o, "f", 0, "w"); }),
            "w: f must be an integer in [-1000000000, 1000000000] (got a non-integer number)");
  constexpr int kMax = std::numeric_limits<int>::max();
  EXPECT_EQ(json_util::IntegerValue(json(kMax), "v", 1, kMax, "w"), kMax);
  EXPECT_EQ(test::InputErrorMessage("w", [&] { json_util::IntegerValue(json(0), "v", 1, kMax, "w"); }),
            "w: v must be a positive integer, got 0");
  EXPECT_EQ(test::InputErrorMessage("w", [&] { json_util::IntegerValue(json(-1), "v", 0, kMax, "w"); }),
            "w: v must be a non-negative integer, got -1");
  EXPECT_EQ(test::InputErrorMessage("w", [&] { json_util::IntegerValue(json("1"), "v", 1, kMax, "w"); }),
            "w: v must be a positive integer (got string)");

  EXPECT_EQ(json_util::StringOr(o, "s", "d", "w"), "t");
  EXPECT_EQ(json_util::StringOr(o, "t", "d", "w"), "d");
  EXPECT_EQ(test::InputErrorMessage("w", [&] { json_util::StringOr(o, "n", "d", "w"); }), "w: n must be a string");
  EXPECT_EQ(json_util::OneLine("a\nb\r\nc"), "a b  c");
}

}  // namespace
}  // namespace gf
