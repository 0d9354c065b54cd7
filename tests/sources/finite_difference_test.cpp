#include "guidefield/sources/finite_difference.h"

#include <cmath>

#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "guidefield/sources/direct_field.h"

namespace gf {
namespace {

constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;

// A smooth field with a known gradient: Φ = sin(x)·cos(y) + 0.05·sin(θ).
FormulaField SmoothField() {
  return FormulaField(
      "smooth",
      [](const Pose& p) { return std::sin(p.x_m) * std::cos(p.y_m) + 0.05 * std::sin(p.theta_deg * kRadPerDeg); },
      [](const Pose& p) {
        return PoseGradient{std::cos(p.x_m) * std::cos(p.y_m), -std::sin(p.x_m) * std::sin(p.y_m),
                            0.05 * std::cos(p.theta_deg * kRadPerDeg) * kRadPerDeg};
      });
}

double ErrorX(const FieldSource& values, FdScheme scheme, double h, const Pose& p) {
  FdOptions options;
  options.scheme = scheme;
  options.step_m = h;
  options.step_deg = h * 100.0;
  const double exact = std::cos(p.x_m) * std::cos(p.y_m);
  return std::fabs(FiniteDifference(values, options).Gradient(p).gradient.d_dx - exact);
}

TEST(FiniteDifference, ForwardIsFirstOrderAndCentralSecondOrder) {
  const FormulaField field = SmoothField();
  const Pose p{0.7, 0.3, 40.0};
  // Halving h halves the forward error (O(h)) and quarters the central one (O(h²)).
  const double forward_ratio = ErrorX(field, FdScheme::kForward, 0.02, p) / ErrorX(field, FdScheme::kForward, 0.01, p);
  const double central_ratio = ErrorX(field, FdScheme::kCentral, 0.02, p) / ErrorX(field, FdScheme::kCentral, 0.01, p);
  EXPECT_NEAR(forward_ratio, 2.0, 0.1);
  EXPECT_NEAR(central_ratio, 4.0, 0.1);
}

TEST(FiniteDifference, AllThreeAxesAgreeWithTheAnalyticGradient) {
  const FormulaField field = SmoothField();
  for (const Pose p : {Pose{0.7, 0.3, 40.0}, Pose{2.0, -1.0, 359.0}, Pose{-0.4, 1.2, 0.5}}) {
    const PoseGradient exact = field.Gradient(p).gradient;
    FdOptions options;
    options.scheme = FdScheme::kCentral;
    options.step_m = 1e-3;
    options.step_deg = 0.1;
    const FieldGradient g = FiniteDifference(field, options).Gradient(p);
    EXPECT_NEAR(g.gradient.d_dx, exact.d_dx, 1e-6);
    EXPECT_NEAR(g.gradient.d_dy, exact.d_dy, 1e-6);
    EXPECT_NEAR(g.gradient.d_dtheta, exact.d_dtheta, 1e-8);  // per degree, across the 0/360 seam too
    EXPECT_EQ(g.cost.evaluations, 7u);  // Φ(p) and six neighbours
  }
}

TEST(FiniteDifference, RiddersExtrapolatesFarBeyondCentralAndEstimatesItsError) {
  const FormulaField field = SmoothField();
  const Pose p{0.7, 0.3, 40.0};
  FdOptions options;
  options.scheme = FdScheme::kRidders;
  options.step_m = 0.2;
  options.step_deg = 20.0;
  const FieldGradient g = FiniteDifference(field, options).Gradient(p);
  const PoseGradient exact = field.Gradient(p).gradient;
  EXPECT_NEAR(g.gradient.d_dx, exact.d_dx, 1e-8);
  EXPECT_NEAR(g.gradient.d_dy, exact.d_dy, 1e-8);
  EXPECT_NEAR(g.gradient.d_dtheta, exact.d_dtheta, 1e-10);
  EXPECT_GT(g.error_estimate, 0.0);
  EXPECT_LT(g.error_estimate, 1e-6);
  EXPECT_EQ(g.confidence, Confidence::kHigh);
  // The same first step with plain central differences is far worse.
  EXPECT_GT(ErrorX(field, FdScheme::kCentral, 0.2, p), 1e-3);
}

TEST(FiniteDifference, RiddersFlagsAJumpAsLowConfidenceAndStaysFinite) {
  // A step of 0.01 at x = 1: no derivative exists there.
  const FormulaField step("step", [](const Pose& p) { return p.x_m > 1.0 ? 0.01 : 0.0; },
                           [](const Pose&) { return PoseGradient{}; });
  FdOptions options;
  options.scheme = FdScheme::kRidders;
  options.step_m = 0.05;
  const FieldGradient g = FiniteDifference(step, options).Gradient({1.001, 0.0, 0.0});
  EXPECT_TRUE(std::isfinite(g.gradient.d_dx));
  EXPECT_EQ(g.confidence, Confidence::kLow);
}

TEST(FiniteDifference, RejectsBadSteps) {
  const FormulaField field = SmoothField();
  FdOptions options;
  options.step_m = 0.0;
  EXPECT_THROW(FiniteDifference(field, options), InputError);
  options.step_m = 0.01;
  options.step_deg = std::nan("");
  EXPECT_THROW(FiniteDifference(field, options), InputError);
}

}  // namespace
}  // namespace gf
