// The command line's own number parsing (cli_util.h), in the grammar of
// docs/scenes.md, "Numbers in text files and arguments".
#include "cli_util.h"

#include <string>

#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "test_util.h"

namespace gf {
namespace {

TEST(CliParsePose, ThreeDecimalNumbersBlanksAroundThemIgnored) {
  const Pose pose = cli::ParsePose(" +1.5, -2e0 ,90", "--pose");
  EXPECT_EQ(pose.x_m, 1.5);
  EXPECT_EQ(pose.y_m, -2.0);
  EXPECT_EQ(pose.theta_deg, 90.0);
  const Pose dots = cli::ParsePose(".5,5.,0", "--pose");
  EXPECT_EQ(dots.x_m, 0.5);
  EXPECT_EQ(dots.y_m, 5.0);
}

TEST(CliParsePose, AnythingElseIsAnInputErrorNamingTheArgument) {
  for (const char* text : {"0x10,0,0", "inf,0,0", "0,nan,0", "1e999,0,0", "1,2", "1,2,3,4", "1,,2", "1,2,3,", "",
                           "1 2 3", "1,2,3x", "--1,0,0"}) {
    const std::string message = test::InputErrorMessage("--start: ", [&] { cli::ParsePose(text, "--start"); });
    EXPECT_EQ(message, std::string("--start: '") + text +
                           "' is not X,Y,THETA (three finite numbers: metres, metres, degrees)");
  }
}

TEST(CliParseIndex, DecimalIndexBelowTheCount) {
  EXPECT_EQ(cli::ParseIndex("0", 3), 0);
  EXPECT_EQ(cli::ParseIndex("+2", 3), 2);
  EXPECT_EQ(cli::ParseIndex(" 1 ", 3), 1);
  EXPECT_EQ(cli::ParseIndex("02", 3), 2);  // decimal, not octal
  for (const char* text : {"3", "-1", "0x1", "1.0", "", "1e0", "one", "9999999999999999999999"}) {
    EXPECT_EQ(cli::ParseIndex(text, 3), std::nullopt) << text;
  }
  EXPECT_EQ(cli::ParseIndex("0", 0), std::nullopt);
}

}  // namespace
}  // namespace gf
