#include "guidefield/field/slice.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "guidefield/core/error.h"
#include "scene_fixtures.h"

namespace gf {
namespace {

using test::Omni;

// test::MakeBoxRoom: bounds [0.2, 3.8]², a pillar over x, y ∈ [2.6, 3.0].
Scene SmallRoom() {
  return test::MakeBoxRoom(4, {Omni(1.0, 1.0, 1.5), Omni(3.4, 1.2, 1.5), Omni(1.2, 3.4, 1.8)},
                           test::SmallViewSettings(8, 6, 70));
}

SliceOptions Options(double step_m, std::optional<double> theta_deg) {
  SliceOptions options;
  options.step_m = step_m;
  options.theta_deg = theta_deg;
  return options;
}

// With step 0.65 over [0.2, 3.8]: 3.6 / 0.65 = 5.54, so 5 whole steps and 6
// points per axis, at 0.2, 0.85, 1.5, 2.15, 2.8, 3.45. Only (2.8, 2.8) lies
// in the pillar [2.6, 3.0]²; every other point is at least 0.45 m from it.
constexpr double kStep = 0.65;
constexpr int kPoints = 6;
bool InPillar(double x, double y) { return x > 2.6 && x < 3.0 && y > 2.6 && y < 3.0; }

TEST(ComputeSlice, FixedHeadingGridAndValues) {
  const Scene scene = SmallRoom();
  const FieldEvaluator field(scene, FieldOptions::FromScene(scene));
  const FieldSlice slice = ComputeSlice(field, Options(kStep, 30.0));
  EXPECT_EQ(slice.columns, kPoints);
  EXPECT_EQ(slice.rows, kPoints);
  EXPECT_EQ(slice.x0_m, 0.2);
  EXPECT_EQ(slice.y0_m, 0.2);
  EXPECT_EQ(slice.step_m, kStep);
  const std::size_t n_points = static_cast<std::size_t>(kPoints) * kPoints;
  ASSERT_EQ(slice.phi.size(), n_points);
  ASSERT_EQ(slice.best_theta_deg.size(), n_points);
  ASSERT_EQ(slice.outside_fraction.size(), n_points);
  ASSERT_EQ(slice.obstacle.size(), n_points);
  int obstacles = 0;
  for (int j = 0; j < kPoints; ++j) {
    for (int i = 0; i < kPoints; ++i) {
      const std::size_t n = static_cast<std::size_t>(j) * kPoints + i;
      const double x = 0.2 + i * kStep, y = 0.2 + j * kStep;
      SCOPED_TRACE(testing::Message() << "point (" << x << ", " << y << ")");
      EXPECT_EQ(slice.obstacle[n], InPillar(x, y) ? 1 : 0);
      obstacles += slice.obstacle[n];
      if (slice.obstacle[n]) {
        EXPECT_TRUE(std::isnan(slice.phi[n]));
        continue;
      }
      const FieldSample sample = field.Evaluate({x, y, 30.0});
      EXPECT_EQ(slice.phi[n], sample.phi);
      EXPECT_EQ(slice.best_theta_deg[n], 30.0);
      EXPECT_EQ(slice.outside_fraction[n], sample.outside_fraction);
      EXPECT_EQ(slice.outside_fraction[n], 0.0);  // a closed room
    }
  }
  EXPECT_EQ(obstacles, 1);
  EXPECT_EQ(slice.obstacle[4 * kPoints + 4], 1);  // (2.8, 2.8)
}

TEST(ComputeSlice, HeadingIsReportedWrapped) {
  const Scene scene = SmallRoom();
  const FieldEvaluator field(scene, FieldOptions::FromScene(scene));
  const FieldSlice slice = ComputeSlice(field, Options(1.8, -330.0));  // 3 × 3 points
  ASSERT_EQ(slice.columns, 3);
  ASSERT_EQ(slice.rows, 3);
  for (std::size_t n = 0; n < slice.phi.size(); ++n) {
    if (!slice.obstacle[n]) {
      EXPECT_EQ(slice.best_theta_deg[n], 30.0) << n;
    }
  }
}

TEST(ComputeSlice, MinimumOverThe36HeadingsByBruteForce) {
  const Scene scene = SmallRoom();
  const FieldEvaluator field(scene, FieldOptions::FromScene(scene));
  const FieldSlice slice = ComputeSlice(field, Options(kStep, std::nullopt));
  ASSERT_EQ(slice.columns, kPoints);
  ASSERT_EQ(slice.rows, kPoints);
  int headings_not_zero = 0;
  for (int j = 0; j < kPoints; ++j) {
    for (int i = 0; i < kPoints; ++i) {
      const std::size_t n = static_cast<std::size_t>(j) * kPoints + i;
      const double x = 0.2 + i * kStep, y = 0.2 + j * kStep;
      SCOPED_TRACE(testing::Message() << "point (" << x << ", " << y << ")");
      if (InPillar(x, y)) {
        EXPECT_EQ(slice.obstacle[n], 1);
        EXPECT_TRUE(std::isnan(slice.phi[n]));
        continue;
      }
      ASSERT_EQ(slice.obstacle[n], 0);
      double best = std::numeric_limits<double>::infinity(), best_theta = -1.0, best_outside = -1.0;
      for (int h = 0; h < 36; ++h) {
        const double theta = 10.0 * h;
        const FieldSample sample = field.Evaluate({x, y, theta});
        if (sample.phi < best) {  // the first (lowest) heading wins ties
          best = sample.phi;
          best_theta = theta;
          best_outside = sample.outside_fraction;
        }
      }
      EXPECT_EQ(slice.phi[n], best);
      EXPECT_EQ(slice.best_theta_deg[n], best_theta);
      EXPECT_EQ(slice.outside_fraction[n], best_outside);
      headings_not_zero += best_theta != 0.0;
    }
  }
  EXPECT_GT(headings_not_zero, 0);  // the minimum really looked beyond θ = 0
}

TEST(ComputeSlice, FourDirections) {
  const Scene scene = SmallRoom();
  const FieldEvaluator field(scene, FieldOptions::FromScene(scene));
  SliceOptions options = Options(1.8, std::nullopt);
  options.directions = 4;
  const FieldSlice slice = ComputeSlice(field, options);
  for (int n = 0; n < 9; ++n) {
    const double x = 0.2 + (n % 3) * 1.8, y = 0.2 + (n / 3) * 1.8;
    if (slice.obstacle[n]) continue;
    double best = INFINITY;
    for (double theta : {0.0, 90.0, 180.0, 270.0}) best = std::min(best, field.Evaluate({x, y, theta}).phi);
    EXPECT_EQ(slice.phi[n], best) << n;
  }
}

TEST(ComputeSlice, StepLargerThanTheBoundsGivesOnePoint) {
  const Scene scene = SmallRoom();
  const FieldEvaluator field(scene, FieldOptions::FromScene(scene));
  const FieldSlice slice = ComputeSlice(field, Options(10.0, 0.0));
  EXPECT_EQ(slice.columns, 1);
  EXPECT_EQ(slice.rows, 1);
  ASSERT_EQ(slice.phi.size(), 1u);
  EXPECT_EQ(slice.phi[0], field.Evaluate({0.2, 0.2, 0.0}).phi);
}

TEST(ComputeSlice, ExactMultipleOfTheStepIncludesTheFarEdge) {
  // 3.6 / 0.4 = 9 (8.999… in floating point): 10 points, the last at 3.8.
  const Scene scene = SmallRoom();
  const FieldEvaluator field(scene, FieldOptions::FromScene(scene));
  const FieldSlice slice = ComputeSlice(field, Options(0.4, 0.0));
  EXPECT_EQ(slice.columns, 10);
  EXPECT_EQ(slice.rows, 10);
}

TEST(ComputeSlice, SameResultOnOneThread) {
  const Scene scene = SmallRoom();
  const FieldEvaluator field(scene, FieldOptions::FromScene(scene));
  const FieldSlice many = ComputeSlice(field, Options(0.45, std::nullopt));
  FieldSlice one;
  {
    tbb::global_control only_one(tbb::global_control::max_allowed_parallelism, 1);
    one = ComputeSlice(field, Options(0.45, std::nullopt));
  }
  ASSERT_EQ(one.phi.size(), many.phi.size());
  for (std::size_t n = 0; n < one.phi.size(); ++n) {
    EXPECT_EQ(one.obstacle[n], many.obstacle[n]) << n;
    if (!one.obstacle[n]) {
      EXPECT_EQ(one.phi[n], many.phi[n]) << n;
    }
    EXPECT_EQ(one.best_theta_deg[n], many.best_theta_deg[n]) << n;
  }
}

TEST(SliceOptionsValidate, RejectsBadStepsNamingTheContext) {
  const Bounds bounds{0.2, 0.2, 3.8, 3.8};
  for (double step : {-0.15, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                      -std::numeric_limits<double>::infinity()}) {
    SCOPED_TRACE(step);
    try {
      Options(step, 0.0).Validate("ctx", bounds);
      ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("ctx: ", 0), 0u) << e.what();
    }
  }
}

TEST(SliceOptionsValidate, RejectsTooFineAGridTooFewDirectionsAndABadTheta) {
  const Bounds bounds{0.0, 0.0, 3.6, 3.6};
  // 0.001 m over 3.6 m: 3601² ≈ 13 million points.
  EXPECT_THROW(Options(0.001, 0.0).Validate("ctx", bounds), InputError);
  // 0.0036 m: 1001² = 1,002,001 points, just over the limit; 0.004 m: 901² fits.
  EXPECT_THROW(Options(0.0036, 0.0).Validate("ctx", bounds), InputError);
  EXPECT_NO_THROW(Options(0.004, 0.0).Validate("ctx", bounds));
  SliceOptions no_directions = Options(0.15, std::nullopt);
  no_directions.directions = 0;
  EXPECT_THROW(no_directions.Validate("ctx", bounds), InputError);
  EXPECT_THROW(Options(0.15, std::numeric_limits<double>::quiet_NaN()).Validate("ctx", bounds), InputError);
  EXPECT_NO_THROW(Options(0.15, std::nullopt).Validate("ctx", bounds));
  EXPECT_NO_THROW(Options(0.15, 720.0).Validate("ctx", bounds));
}

TEST(ComputeSlice, ValidatesItsOptions) {
  const Scene scene = SmallRoom();
  const FieldEvaluator field(scene, FieldOptions::FromScene(scene));
  EXPECT_THROW(ComputeSlice(field, Options(-1.0, std::nullopt)), InputError);
  EXPECT_THROW(ComputeSlice(field, Options(std::numeric_limits<double>::quiet_NaN(), 0.0)), InputError);
}

TEST(SliceOptions, TheDefaultStepIsChosenFromTheBounds) {
  // The paper's 0.15 m where it fits in 10,000 points: 3.6 m → 25² = 625.
  EXPECT_EQ(SliceStepFor(Bounds{0.0, 0.0, 3.6, 3.6}), 0.15);
  // A 200 × 200 m site: 0.15 m would be 1,334² points; the step that keeps
  // it within 10,000 is 2.0 m (101² = 10,201 is over, so 2.05 m: 98² = 9,604).
  const double step = SliceStepFor(Bounds{0.0, 0.0, 200.0, 200.0});
  const double side = std::floor(200.0 / step + 1e-9) + 1.0;
  EXPECT_LE(side * side, 10000.0);
  EXPECT_NEAR(step, 2.05, 1e-9);
  // The default (step 0) is accepted on a 2 km site, where 0.15 m would be 178 million points.
  EXPECT_NO_THROW(Options(0.0, 0.0).Validate("ctx", Bounds{0.0, 0.0, 200.0, 200.0}));
  EXPECT_THROW(Options(0.15, 0.0).Validate("ctx", Bounds{0.0, 0.0, 2000.0, 2000.0}), InputError);
  EXPECT_NO_THROW(Options(0.0, 0.0).Validate("ctx", Bounds{0.0, 0.0, 2000.0, 2000.0}));
}

TEST(SliceOptions, Defaults) {
  const SliceOptions options;
  EXPECT_EQ(options.step_m, 0.0);  // chosen from the bounds
  EXPECT_FALSE(options.theta_deg.has_value());
  EXPECT_EQ(options.directions, 36);
  EXPECT_EQ(options.walkable.max_step_m, 0.3);
}

TEST(SliceCsv, WritesEveryPointWithObstaclesLeftEmpty) {
  // Two columns, one row, built by hand: (0.5, 1) free, (0.75, 1) an obstacle.
  FieldSlice slice;
  slice.x0_m = 0.5;
  slice.y0_m = 1.0;
  slice.step_m = 0.25;
  slice.columns = 2;
  slice.rows = 1;
  slice.phi = {0.125, std::numeric_limits<double>::quiet_NaN()};
  slice.best_theta_deg = {90.0, 0.0};
  slice.outside_fraction = {0.5, 0.0};
  slice.obstacle = {0, 1};
  EXPECT_EQ(SliceCsv(slice),
            "x_m,y_m,phi,best_theta_deg,outside_fraction,obstacle\n"
            "0.5,1,0.125,90,0.5,0\n"
            "0.75,1,,,,1\n");
}

}  // namespace
}  // namespace gf
