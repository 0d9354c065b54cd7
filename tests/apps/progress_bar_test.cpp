#include "progress_bar.h"

#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace gf {
namespace {

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

TEST(ProgressTest, DisabledPrintsNothing) {
  testing::internal::CaptureStderr();
  {
    ProgressBar bar("quiet", 50, /*enabled=*/false);
    for (int i = 0; i < 50; ++i) bar.Advance();
    bar.Finish();
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(ProgressTest, PrintsOneLinePerDecileFromManyThreads) {
  testing::internal::CaptureStderr();  // stderr is now a file, not a terminal
  {
    ProgressBar bar("work", 100);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) {
      threads.emplace_back([&bar] {
        for (int i = 0; i < 25; ++i) bar.Advance();
      });
    }
    for (std::thread& thread : threads) thread.join();
    bar.Finish();
    bar.Finish();  // a second Finish prints nothing more
  }
  const std::vector<std::string> lines = Lines(testing::internal::GetCapturedStderr());
  ASSERT_EQ(lines.size(), 10u);
  for (int d = 1; d <= 9; ++d) EXPECT_EQ(lines[d - 1], "work: " + std::to_string(10 * d) + "%");
  EXPECT_EQ(lines.back().rfind("work: 100% (", 0), 0u) << lines.back();
  EXPECT_EQ(lines.back().substr(lines.back().size() - 3), " s)") << lines.back();
}

TEST(ProgressTest, LargeStepsCatchUpOnSkippedDeciles) {
  testing::internal::CaptureStderr();
  {
    ProgressBar bar("jump", 10);
    bar.Advance(7);
    bar.Advance(3);
  }  // the destructor finishes
  const std::vector<std::string> lines = Lines(testing::internal::GetCapturedStderr());
  ASSERT_EQ(lines.size(), 10u);
  EXPECT_EQ(lines[0], "jump: 10%");
  EXPECT_EQ(lines[6], "jump: 70%");
  EXPECT_EQ(lines[9].rfind("jump: 100% (", 0), 0u) << lines[9];
}

TEST(ProgressTest, EarlyFinishReportsWhereItStopped) {
  testing::internal::CaptureStderr();
  {
    ProgressBar bar("partial", 200);
    for (int i = 0; i < 50; ++i) bar.Advance();
    bar.Finish();
    bar.Advance(150);  // after Finish: ignored
  }
  const std::vector<std::string> lines = Lines(testing::internal::GetCapturedStderr());
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "partial: 10%");
  EXPECT_EQ(lines[1], "partial: 20%");
  EXPECT_EQ(lines[2].rfind("partial: 25% (", 0), 0u) << lines[2];
}

TEST(ProgressTest, ZeroTotalFinishesAtOneHundredPercent) {
  testing::internal::CaptureStderr();
  {
    ProgressBar bar("empty", 0);
    bar.Finish();
  }
  const std::vector<std::string> lines = Lines(testing::internal::GetCapturedStderr());
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].rfind("empty: 100% (", 0), 0u) << lines[0];
}

}  // namespace
}  // namespace gf
