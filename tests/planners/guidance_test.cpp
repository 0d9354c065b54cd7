#include "guidefield/planners/guidance.h"

#include <cmath>

#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "guidefield/sources/direct_field.h"
#include "test_util.h"

namespace gf {
namespace {

// Φ = 0.02 + 0.01·x − 0.03·y + 0.0004·θ: ∇Φ = (0.01 /m, −0.03 /m, 0.0004 /deg).
FormulaField Plane() {
  return FormulaField(
      "plane", [](const Pose& p) { return 0.02 + 0.01 * p.x_m - 0.03 * p.y_m + 0.0004 * p.theta_deg; },
      [](const Pose&) { return PoseGradient{0.01, -0.03, 0.0004}; });
}

TEST(GreedyGuidance, Eq5ByHandWithThePapersConstants) {
  const FormulaField field = Plane();
  GreedyGuidance guidance(field, GuidanceOptions::Paper());  // α = 4.8e3, G = diag(1, 1, 25), no cap
  const Pose pose{1.0, 0.5, 10.0};
  // Φ = 0.02 + 0.01 − 0.015 + 0.004 = 0.019; g(Φ) = 4.8e3 · 0.019 = 91.2.
  const PlannerOutput out = guidance.Step({pose, 0.0}, {0.5, -0.2, 3.0});
  EXPECT_NEAR(out.phi, 0.019, 1e-15);
  // v_out = v_in + 91.2 · G · (−∇Φ): x 0.5 − 0.912, y −0.2 + 2.736, θ 3 − 91.2·25·0.0004 = 3 − 0.912.
  EXPECT_NEAR(out.output.vx_mps, 0.5 - 0.912, 1e-12);
  EXPECT_NEAR(out.output.vy_mps, -0.2 + 2.736, 1e-12);
  EXPECT_NEAR(out.output.omega_dps, 3.0 - 0.912, 1e-12);
  EXPECT_NEAR(out.correction.vx_mps, -0.912, 1e-12);
  EXPECT_FALSE(out.capped);
}

TEST(GreedyGuidance, ConstantsAreConfigurable) {
  const FormulaField field = Plane();
  GuidanceOptions options;
  options.alpha = 100.0;
  options.gain_x = 2.0;
  options.gain_y = 0.0;
  options.gain_theta = 10.0;
  GreedyGuidance guidance(field, options);
  const PlannerOutput out = guidance.Step({{1.0, 0.5, 10.0}, 0.0}, {});
  // g = 100 · 0.019 = 1.9.
  EXPECT_NEAR(out.output.vx_mps, -1.9 * 2.0 * 0.01, 1e-15);
  EXPECT_EQ(out.output.vy_mps, 0.0);
  EXPECT_NEAR(out.output.omega_dps, -1.9 * 10.0 * 0.0004, 1e-15);
}

TEST(GreedyGuidance, ZeroGradientLeavesTheInputUnchanged) {
  const FormulaField flat("flat", [](const Pose&) { return 0.05; }, [](const Pose&) { return PoseGradient{}; });
  GreedyGuidance guidance(flat);
  const Velocity input{0.3, -0.7, 12.0};
  const PlannerOutput out = guidance.Step({{2.0, 2.0, 45.0}, 1.0}, input);
  EXPECT_EQ(out.output.vx_mps, input.vx_mps);
  EXPECT_EQ(out.output.vy_mps, input.vy_mps);
  EXPECT_EQ(out.output.omega_dps, input.omega_dps);
}

TEST(GreedyGuidance, CapLimitsTheCorrectionAndSaysSo) {
  const FormulaField field = Plane();
  GuidanceOptions options;
  options.max_correction_mps = 0.1;
  options.max_correction_dps = 0.5;
  GreedyGuidance guidance(field, options);
  const PlannerOutput out = guidance.Step({{1.0, 0.5, 10.0}, 0.0}, {});
  EXPECT_TRUE(out.capped);
  EXPECT_NEAR(std::hypot(out.correction.vx_mps, out.correction.vy_mps), 0.1, 1e-12);
  // The direction is kept: (−0.912, 2.736) scaled to length 0.1.
  EXPECT_NEAR(out.correction.vx_mps / out.correction.vy_mps, -0.912 / 2.736, 1e-12);
  EXPECT_NEAR(out.correction.omega_dps, -0.5, 1e-12);
}

TEST(GuidanceOptions, RejectsBadConstantsAndReadsJson) {
  GuidanceOptions options;
  options.alpha = -1.0;
  EXPECT_THROW(options.Validate("test"), InputError);
  options.alpha = std::nan("");
  EXPECT_THROW(options.Validate("test"), InputError);
  const std::string dir = test::ScratchDir();
  const std::string good = test::WriteFile(dir, "g.json", R"({"alpha": 10, "gain_theta": 5})");
  const GuidanceOptions loaded = GuidanceOptions::LoadJson(good);
  EXPECT_EQ(loaded.alpha, 10.0);
  EXPECT_EQ(loaded.gain_theta, 5.0);
  EXPECT_EQ(loaded.gain_x, 1.0);
  const std::string typo = test::WriteFile(dir, "t.json", R"({"alpah": 10})");
  try {
    GuidanceOptions::LoadJson(typo);
    FAIL() << "a typo was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("alpah"), std::string::npos);
  }
}

TEST(GuidanceOptions, DefaultsAreCappedAndThePaperPresetIsNot) {
  const GuidanceOptions defaults;
  EXPECT_EQ(defaults.alpha, 4.8e3);
  EXPECT_EQ(defaults.max_correction_mps, 0.2);
  EXPECT_EQ(defaults.max_correction_dps, 15.0);
  const GuidanceOptions paper = GuidanceOptions::Paper();
  EXPECT_EQ(paper.alpha, 4.8e3);
  EXPECT_EQ(paper.gain_theta, 25.0);
  EXPECT_EQ(paper.max_correction_mps, 0.0);
  EXPECT_EQ(paper.max_correction_dps, 0.0);
}

TEST(FieldScaledAlpha, MedianCorrectionIsTheTypicalOneByHand) {
  const FormulaField field = Plane();  // ∇Φ = (0.01, −0.03, 0.0004): |∇_xy| = √0.001
  // Φ at the three poses: 0.02 + 0.01x − 0.03y (θ = 0): 0.03, 0.01, 0.05; median 0.03.
  const std::vector<Pose> poses = {{1.0, 0.0, 0.0}, {2.0, 1.0, 0.0}, {3.0, 0.0, 0.0}};
  GuidanceOptions options;
  const double alpha = FieldScaledAlpha(field, poses, options, 0.1);
  EXPECT_NEAR(alpha, 0.1 / (0.03 * std::sqrt(0.001)), 1e-9);
  // With that α the median pose's correction is exactly 0.1 m/s.
  options.alpha = alpha;
  options.max_correction_mps = 0.0;
  GreedyGuidance guidance(field, options);
  const PlannerOutput out = guidance.Step({poses[0], 0.0}, {});
  EXPECT_NEAR(std::hypot(out.correction.vx_mps, out.correction.vy_mps), 0.1, 1e-12);
  // A flat field keeps the α it was given.
  const FormulaField flat("flat", [](const Pose&) { return 0.05; }, [](const Pose&) { return PoseGradient{}; });
  std::size_t sloped = 99;
  EXPECT_EQ(FieldScaledAlpha(flat, poses, GuidanceOptions{}, 0.1, &sloped), 4.8e3);
  EXPECT_EQ(sloped, 0u);
  // Poses where the field is flat (here x > 10: a view that sees nothing)
  // do not count, even when they are the majority: of five poses two have a
  // slope, Φ 0.03 and 0.05 there, and the median of the two is the upper one.
  const FormulaField half_flat(
      "half flat", [](const Pose& p) { return p.x_m > 10.0 ? 0.25 : 0.02 + 0.01 * p.x_m - 0.03 * p.y_m; },
      [](const Pose& p) { return p.x_m > 10.0 ? PoseGradient{} : PoseGradient{0.01, -0.03, 0.0004}; });
  const std::vector<Pose> mostly_flat = {{1.0, 0.0, 0.0}, {11.0, 0.0, 0.0}, {3.0, 0.0, 0.0}, {12.0, 0.0, 0.0},
                                         {13.0, 0.0, 0.0}};
  EXPECT_NEAR(FieldScaledAlpha(half_flat, mostly_flat, GuidanceOptions{}, 0.1, &sloped),
              0.1 / (0.05 * std::sqrt(0.001)), 1e-9);
  EXPECT_EQ(sloped, 2u);
  EXPECT_THROW(FieldScaledAlpha(field, {}, GuidanceOptions{}, 0.1), InputError);
}

}  // namespace
}  // namespace gf
