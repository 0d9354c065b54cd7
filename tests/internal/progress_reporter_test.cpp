#include "internal/progress_reporter.h"

#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace gf {
namespace {

struct Report {
  std::string label;
  std::size_t done, total;
  bool last;
};

TEST(ProgressReporter, ReportsZeroFirstTotalOnceLastAndNeverGoesBack) {
  std::vector<Report> reports;
  const ProgressCallback callback = [&](const ProgressUpdate& u) { reports.push_back({u.label, u.done, u.total, u.last}); };
  {
    ProgressReporter progress(callback, "work", 400);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) {
      threads.emplace_back([&progress] {
        for (int i = 0; i < 100; ++i) progress.Advance();
      });
    }
    for (std::thread& thread : threads) thread.join();
    progress.Finish();
    progress.Finish();  // a second Finish reports nothing
  }                     // nor does the destructor after Finish
  ASSERT_GE(reports.size(), 2u);
  EXPECT_EQ(reports.front().done, 0u);
  EXPECT_EQ(reports.back().done, 400u);
  // 400 advances: 399 reports below the total (the last one is Finish's),
  // plus the first and the last.
  EXPECT_EQ(reports.size(), 401u);
  std::size_t at_total = 0;
  for (std::size_t i = 0; i < reports.size(); ++i) {
    EXPECT_EQ(reports[i].label, "work");
    EXPECT_EQ(reports[i].total, 400u);
    if (i > 0) {
      EXPECT_GT(reports[i].done, reports[i - 1].done);
    }
    EXPECT_EQ(reports[i].last, i + 1 == reports.size());
    at_total += reports[i].done == 400u ? 1 : 0;
  }
  EXPECT_EQ(at_total, 1u);
}

TEST(ProgressReporter, CutShortWorkReportsHowFarItGotAndAnEmptyCallbackIsSilent) {
  std::vector<Report> reports;
  const ProgressCallback callback = [&](const ProgressUpdate& u) { reports.push_back({u.label, u.done, u.total, u.last}); };
  {
    ProgressReporter progress(callback, "cut short", 10);
    progress.Advance(3);
  }  // e.g. an exception left the loop: the last report says how far it got
  ASSERT_EQ(reports.size(), 3u);
  EXPECT_EQ(reports[1].done, 3u);
  EXPECT_FALSE(reports[1].last);
  EXPECT_EQ(reports[2].done, 3u);
  EXPECT_TRUE(reports[2].last);

  // The callback is the reporter's own copy: a temporary one is fine.
  std::size_t calls = 0;
  {
    ProgressReporter from_temporary([&calls](const ProgressUpdate&) { ++calls; }, "temporary", 2);
    from_temporary.Advance();
  }
  EXPECT_EQ(calls, 3u);  // 0, 1, and the last

  const ProgressCallback empty;
  ProgressReporter silent(empty, "silent", 5);
  silent.Advance(5);  // nothing to call, nothing to crash
  silent.Finish();
}

}  // namespace
}  // namespace gf
