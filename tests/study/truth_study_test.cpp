// The truth study's statistics on rows made by hand, where every answer can
// be counted on one's fingers, and the trajectory reader's contract.

#include "guidefield/study/truth_study.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "test_util.h"

namespace gf {
namespace {

TruthRow Row(int view, int texture, double phi, double mae, bool argmin, bool nearest, double coverage = 1.0) {
  TruthRow row;
  row.view = view;
  row.texture = texture;
  row.phi_eq1 = row.phi_eq2 = phi;
  row.error.mean_absolute_error = mae;
  row.error.ncc_error = mae;  // the same ranking for both measures
  row.error.pixels = 100;
  row.coverage = coverage;
  row.argmin_eq1 = row.argmin_eq2 = argmin;
  row.nearest = nearest;
  return row;
}

TEST(TruthStudy, StatisticsOfHandMadeRows) {
  // View 0: Φ ranks the textures as E does; argmin (texture 0) beats the
  // nearest (texture 2). View 1: Φ ranks them backwards; argmin (texture 0)
  // loses to the nearest (texture 1). View 2: argmin is the nearest (a tie).
  std::vector<TruthRow> rows = {
      Row(0, 0, 0.1, 0.01, true, false), Row(0, 1, 0.2, 0.02, false, false), Row(0, 2, 0.3, 0.03, false, true),
      Row(1, 0, 0.1, 0.03, true, false), Row(1, 1, 0.2, 0.02, false, true),  Row(1, 2, 0.3, 0.01, false, false),
      Row(2, 0, 0.1, 0.02, true, true),  Row(2, 1, 0.2, 0.04, false, false), Row(2, 2, 0.3, 0.05, false, false),
  };
  TruthOptions options;
  const TruthSummary summary = SummarizeTruth(rows, options);
  EXPECT_EQ(summary.views, 3u);
  EXPECT_EQ(summary.used_rows, 9u);
  for (int metric = 0; metric < 2; ++metric) {
    for (int error = 0; error < 2; ++error) {
      const TruthStatistics& s = summary.statistics[metric][error];
      ASSERT_TRUE(s.spearman_within_view.has_value());
      EXPECT_NEAR(*s.spearman_within_view, (1.0 - 1.0 + 1.0) / 3.0, 1e-12);  // ρ = 1, −1, 1
      EXPECT_EQ(s.views_with_spearman, 3u);
      EXPECT_NEAR(s.argmin_beats_nearest, 1.0 / 3.0, 1e-12);
      EXPECT_NEAR(s.argmin_ties_nearest, 1.0 / 3.0, 1e-12);
      EXPECT_NEAR(s.mean_error_argmin, (0.01 + 0.03 + 0.02) / 3.0, 1e-12);
      EXPECT_NEAR(s.mean_error_nearest, (0.03 + 0.02 + 0.02) / 3.0, 1e-12);
      EXPECT_NEAR(s.mean_error_best, (0.01 + 0.01 + 0.02) / 3.0, 1e-12);
      EXPECT_EQ(s.views, 3u);
    }
  }
}

TEST(TruthStudy, RowsBelowTheCoverageThresholdAreLeftOut) {
  std::vector<TruthRow> rows = {Row(0, 0, 0.1, 0.01, true, false), Row(0, 1, 0.2, 0.50, false, true, 0.2),
                                Row(0, 2, 0.3, 0.03, false, false), Row(0, 3, 0.4, 0.04, false, false)};
  TruthOptions options;
  options.min_coverage = 0.5;
  const TruthSummary summary = SummarizeTruth(rows, options);
  EXPECT_EQ(summary.used_rows, 3u);
  EXPECT_FALSE(rows[1].used);
  const TruthStatistics& s = summary.statistics[1][0];
  // The other three are ranked exactly: ρ = 1; the nearest's error is not
  // measured, so the view does not count in the argmin-vs-nearest share.
  EXPECT_NEAR(*s.spearman_within_view, 1.0, 1e-12);
  EXPECT_EQ(s.views, 0u);
  EXPECT_NEAR(s.sparsification.ause, 0.0, 1e-12);  // Φ orders the used rows as E does
}

TEST(TruthStudy, TrajectoryPosesAreReadByColumnName) {
  const std::string dir = test::ScratchDir();
  const std::string path = test::WriteFile(dir, "walk.csv", "x,theta,t,y,phi\n1.5,90,0,2.5,0.1\n1.6,91,0.5,2.4,0.2\n");
  const TimedPoses read = ReadTrajectoryPoses(path);
  ASSERT_EQ(read.poses.size(), 2u);
  EXPECT_EQ(read.poses[1].x_m, 1.6);
  EXPECT_EQ(read.poses[1].y_m, 2.4);
  EXPECT_EQ(read.poses[1].theta_deg, 91.0);
  EXPECT_EQ(read.times_s[1], 0.5);
  const std::string no_theta = test::WriteFile(dir, "no_theta.csv", "t,x,y\n0,1,1\n");
  EXPECT_NE(test::InputErrorMessage(no_theta, [&] { ReadTrajectoryPoses(no_theta); }).find("theta"), std::string::npos);
  const std::string nan = test::WriteFile(dir, "nan.csv", "t,x,y,theta\n0,1,1,0\n1,nan,1,0\n");
  EXPECT_NE(test::InputErrorMessage(nan, [&] { ReadTrajectoryPoses(nan); }).find("nan.csv:3: x"), std::string::npos);
  const std::string huge = test::WriteFile(dir, "huge.csv", "t,x,y,theta\n0,1.9e18,1,0\n");
  EXPECT_NE(test::InputErrorMessage(huge, [&] { ReadTrajectoryPoses(huge); }).find("huge.csv:2: x, y beyond 1e6 m"), std::string::npos);
  const std::string empty = test::WriteFile(dir, "empty.csv", "t,x,y,theta\n");
  EXPECT_NE(test::InputErrorMessage(empty, [&] { ReadTrajectoryPoses(empty); }).find("no rows"), std::string::npos);
}

}  // namespace
}  // namespace gf
