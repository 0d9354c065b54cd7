#include "guidefield/field/anchored_source.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "guidefield/sources/direct_field.h"

namespace gf {
namespace {

// The "exact" field: curved in every component.
double ExactPhi(const Pose& p) {
  const double dth = AngleDifferenceDegrees(p.theta_deg, 30.0);
  return 0.5 + 0.3 * p.x_m * p.x_m - 0.2 * p.y_m + 0.1 * p.x_m * p.y_m + 1e-4 * dth * dth;
}
PoseGradient ExactGradient(const Pose& p) {
  const double dth = AngleDifferenceDegrees(p.theta_deg, 30.0);
  return {0.6 * p.x_m + 0.1 * p.y_m, -0.2 + 0.1 * p.x_m, 2e-4 * dth};
}
// A smoothed base that gets the slope wrong.
double BasePhi(const Pose& p) { return 0.4 + 0.1 * p.x_m + 0.05 * std::sin(p.y_m); }
PoseGradient BaseGradient(const Pose& p) { return {0.1, 0.05 * std::cos(p.y_m), 0.0}; }

FormulaField Exact() { return FormulaField("exact", ExactPhi, ExactGradient); }
FormulaField Base() { return FormulaField("base", BasePhi, BaseGradient); }

FieldGradient ExactAnswer(const Pose& p) {
  FieldGradient g;
  g.phi = ExactPhi(p);
  g.gradient = ExactGradient(p);
  g.cost.evaluations = 1;
  return g;
}

TEST(AnchoredSource, IsExactInValueAndSlopeAtTheAnchor) {
  const FormulaField base = Base();
  const Pose anchor{0.7, -0.3, 40.0};
  const AnchoredSource s(base, anchor, ExactAnswer(anchor), 0.3);
  const FieldGradient g = s.Gradient(anchor);
  EXPECT_NEAR(g.phi, ExactPhi(anchor), 1e-12);
  EXPECT_NEAR(s.Value(anchor).phi, ExactPhi(anchor), 1e-12);
  const PoseGradient e = ExactGradient(anchor);
  EXPECT_NEAR(g.gradient.d_dx, e.d_dx, 1e-12);
  EXPECT_NEAR(g.gradient.d_dy, e.d_dy, 1e-12);
  EXPECT_NEAR(g.gradient.d_dtheta, e.d_dtheta, 1e-12);
  EXPECT_EQ(s.AnchorCost().evaluations, 1u);
  EXPECT_EQ(s.Name(), "base+anchored");
}

TEST(AnchoredSource, BeyondTheRadiusIsTheBaseShiftedToTheAnchorsValue) {
  const FormulaField base = Base();
  const Pose anchor{0.7, -0.3, 40.0};
  const AnchoredSource s(base, anchor, ExactAnswer(anchor), 0.3);
  const double shift = ExactPhi(anchor) - BasePhi(anchor);
  // 0.25 m and 20° away: d² = 0.0625 + 0.04 > 0.09.
  const Pose far{0.95, -0.3, 60.0};
  EXPECT_NEAR(s.Value(far).phi, BasePhi(far) + shift, 1e-12);
  const FieldGradient g = s.Gradient(far);
  EXPECT_NEAR(g.gradient.d_dx, 0.1, 1e-12);
  EXPECT_NEAR(g.gradient.d_dy, 0.05 * std::cos(-0.3), 1e-12);
  EXPECT_NEAR(g.gradient.d_dtheta, 0.0, 1e-12);
}

TEST(AnchoredSource, GradientIsTheDerivativeOfItsValueEverywhere) {
  const FormulaField base = Base();
  const Pose anchor{0.2, 0.1, 355.0};  // θ across 0°/360°
  const AnchoredSource s(base, anchor, ExactAnswer(anchor), 0.3);
  const double h[3] = {1e-6, 1e-6, 1e-4};
  int inside = 0;
  for (int i = 1; i <= 200; ++i) {
    // A deterministic spread of poses within and beyond the radius (i = 0
    // would sit on the radius itself, where w is C¹ only and a central
    // difference is O(h) off).
    const Pose p{anchor.x_m + 0.3 * std::sin(1.3 * i), anchor.y_m + 0.3 * std::cos(0.7 * i),
                 WrapDegrees(anchor.theta_deg + 20.0 * std::sin(2.1 * i))};
    const double dx = p.x_m - anchor.x_m, dy = p.y_m - anchor.y_m,
                 dth = AngleDifferenceDegrees(p.theta_deg, anchor.theta_deg) / kPoseMetricDegreesPerMetre;
    inside += dx * dx + dy * dy + dth * dth < 0.09 ? 1 : 0;
    const FieldGradient g = s.Gradient(p);
    const double analytic[3] = {g.gradient.d_dx, g.gradient.d_dy, g.gradient.d_dtheta};
    for (int c = 0; c < 3; ++c) {
      Pose lo = p, hi = p;
      if (c == 0) { lo.x_m -= h[0]; hi.x_m += h[0]; }
      if (c == 1) { lo.y_m -= h[1]; hi.y_m += h[1]; }
      if (c == 2) { lo.theta_deg = WrapDegrees(p.theta_deg - h[2]); hi.theta_deg = WrapDegrees(p.theta_deg + h[2]); }
      const double numeric = (s.Value(hi).phi - s.Value(lo).phi) / (2.0 * h[c]);
      EXPECT_NEAR(analytic[c], numeric, 1e-6) << "pose " << i << " component " << c;
    }
    EXPECT_NEAR(g.phi, s.Value(p).phi, 1e-12);
  }
  EXPECT_GT(inside, 40);  // the correction was exercised, not only the base
  EXPECT_LT(inside, 190);
}

TEST(AnchoredSource, AnExactBaseIsLeftAsItIs) {
  const FormulaField exact = Exact();
  const Pose anchor{0.5, 0.5, 10.0};
  const AnchoredSource s(exact, anchor, ExactAnswer(anchor), 0.5);
  for (const Pose& p : {Pose{0.6, 0.4, 20.0}, Pose{1.5, 0.0, 200.0}, Pose{0.5, 0.52, 9.0}}) {
    EXPECT_NEAR(s.Value(p).phi, ExactPhi(p), 1e-12);
    EXPECT_NEAR(s.Gradient(p).gradient.d_dx, ExactGradient(p).d_dx, 1e-12);
  }
}

TEST(AnchoredSource, RejectsANonFiniteAnchorOrABadRadius) {
  const FormulaField base = Base();
  const Pose anchor{0.0, 0.0, 0.0};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(AnchoredSource(base, Pose{nan, 0.0, 0.0}, ExactAnswer(anchor), 0.3), InputError);
  FieldGradient bad = ExactAnswer(anchor);
  bad.gradient.d_dy = std::numeric_limits<double>::infinity();
  EXPECT_THROW(AnchoredSource(base, anchor, bad, 0.3), InputError);
  EXPECT_THROW(AnchoredSource(base, anchor, ExactAnswer(anchor), 0.0), InputError);
  EXPECT_THROW(AnchoredSource(base, anchor, ExactAnswer(anchor), nan), InputError);
  EXPECT_THROW(AnchoredSource(base, anchor, ExactAnswer(anchor), 1.8), InputError);  // 180° reaches the wrap
}

}  // namespace
}  // namespace gf
