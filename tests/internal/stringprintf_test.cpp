#include "internal/stringprintf.h"

#include <string>

#include <gtest/gtest.h>

namespace gf {
namespace {

TEST(StringPrintf, FormatsLikePrintf) {
  EXPECT_EQ(StringPrintf("%d %s %.2f", 42, "m", 1.005), "42 m 1.00");  // 1.005 is 1.00499… as a double
  EXPECT_EQ(StringPrintf("%g", 2e150), "2e+150");
  EXPECT_EQ(StringPrintf("%016llx", 0xabcULL), "0000000000000abc");
  EXPECT_EQ(StringPrintf("%s", ""), "");
}

// The fixed buffers it replaced (80–512 bytes) cut long messages; a path
// or a scenario name has no such limit.
TEST(StringPrintf, KeepsTextOfAnyLength) {
  const std::string long_name(5000, 'x');
  const std::string text = StringPrintf("scenario %s: infeasible at (%.2f, %.2f)", long_name.c_str(), 1.0, -2.5);
  EXPECT_EQ(text, "scenario " + long_name + ": infeasible at (1.00, -2.50)");
  EXPECT_EQ(text.size(), 9 + 5000 + 29u);  // "scenario ", the name, ": infeasible at (1.00, -2.50)"
}

}  // namespace
}  // namespace gf
