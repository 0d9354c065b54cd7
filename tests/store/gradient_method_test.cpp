#include "guidefield/store/gradient_method.h"

#include <set>
#include <string>

#include <gtest/gtest.h>

#include "guidefield/core/error.h"

namespace gf {
namespace {

TEST(GradientMethod, NamesAreTheCommandLineContractAndRoundTrip) {
  // The names `--gradient` accepts, in this order (issue 10 added the last two).
  const std::vector<std::string> expected = {"direct-fd", "cached-fd", "ridders", "local", "global", "grid", "analytic", "cached-analytic"};
  ASSERT_EQ(AllGradientMethods().size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const GradientMethod method = AllGradientMethods()[i];
    EXPECT_EQ(GradientMethodName(method), expected[i]);
    EXPECT_EQ(ParseGradientMethod(expected[i]), method);
  }
}

TEST(GradientMethod, UnknownNameIsAnInputErrorListingTheKnownOnes) {
  for (const std::string bad : {"", "Local", "local ", "fd"}) {
    try {
      ParseGradientMethod(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("'" + bad + "' is unknown"), std::string::npos) << message;
      EXPECT_NE(message.find("direct-fd, cached-fd, ridders, local, global, grid, analytic, cached-analytic"), std::string::npos) << message;
      EXPECT_EQ(message.find("--"), std::string::npos) << "a library message names no flag: " << message;
    }
  }
}

TEST(GradientMethod, OnlyTheCachedMethodsUseTheCache) {
  std::set<std::string> cached;
  for (GradientMethod method : AllGradientMethods()) {
    if (UsesCache(method)) cached.insert(GradientMethodName(method));
  }
  EXPECT_EQ(cached, (std::set<std::string>{"cached-fd", "ridders", "local", "cached-analytic"}));
}

}  // namespace
}  // namespace gf
