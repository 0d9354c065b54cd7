// The reference's judgement of a gradient (ReferenceError, ReferenceUncertainty),
// its one-sided fits and kink test, and the JSON keys that carry them.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "guidefield/field/field_source.h"
#include "guidefield/study/reference.h"
#include "test_util.h"

namespace gf {
namespace {

// A pose with central gradient (0.3, −0.4, 0) and nothing kinked.
ReferencePose Smooth() {
  ReferencePose r;
  r.gradient = {0.3, -0.4, 0.0};
  r.gradient_forward = r.gradient_backward = r.gradient;
  r.uncertainty = {0.003, 0.004, 0.0};
  return r;
}

TEST(ReferenceError, CentralValueWhereNothingIsKinked) {
  const ReferencePose r = Smooth();
  EXPECT_EQ(ReferenceError(r, r.gradient), 0.0);
  // |(0.03, 0, 0)| / |(0.3, −0.4, 0)| = 0.03 / 0.5.
  EXPECT_NEAR(ReferenceError(r, {0.33, -0.4, 0.0}), 0.06, 1e-12);
  // θ per degree counts × 100: 0.0005 /deg is 0.05 in metre units.
  EXPECT_NEAR(ReferenceError(r, {0.3, -0.4, 0.0005}), 0.1, 1e-12);
  EXPECT_NEAR(ReferenceUncertainty(r), 0.01, 1e-12);
}

TEST(ReferenceError, AKinkedComponentTakesTheNearerOneSidedSlope) {
  ReferencePose r = Smooth();
  // θ kinked: −0.0038 /deg on one side, −0.00028 /deg on the other; the
  // central value is near their average, which is neither.
  r.kink = {false, false, true};
  r.gradient = {0.3, -0.4, -0.0020};
  r.gradient_forward = {0.3, -0.4, -0.00028};
  r.gradient_backward = {0.3, -0.4, -0.0038};
  r.uncertainty = {0.0, 0.0, 0.00001};
  // Either one-sided slope is a correct answer.
  EXPECT_NEAR(ReferenceError(r, {0.3, -0.4, -0.00028}), 0.0, 1e-15);
  EXPECT_NEAR(ReferenceError(r, {0.3, -0.4, -0.0038}), 0.0, 1e-15);
  // The central value is judged against the nearer side (forward here, by
  // 0.00172 /deg = 0.172): |(0, 0, 0.172)| / |(0.3, −0.4, −0.028)|.
  EXPECT_NEAR(ReferenceError(r, r.gradient), 0.172 / std::sqrt(0.25 + 0.028 * 0.028), 1e-9);
  // Near the backward side: judged against it.
  EXPECT_NEAR(ReferenceError(r, {0.3, -0.4, -0.0037}), 0.01 / std::sqrt(0.25 + 0.38 * 0.38), 1e-9);
  // A non-kinked component is still judged by its central value.
  EXPECT_NEAR(ReferenceError(r, {0.35, -0.4, -0.00028}), 0.05 / std::sqrt(0.25 + 0.028 * 0.028), 1e-9);
  // The uncertainty is relative to the smaller one-sided slope.
  EXPECT_NEAR(ReferenceUncertainty(r), 0.001 / std::sqrt(0.25 + 0.028 * 0.028), 1e-9);
}

TEST(ReferenceError, ZeroReference) {
  ReferencePose r;
  EXPECT_EQ(ReferenceError(r, {}), 0.0);
  EXPECT_NEAR(ReferenceError(r, {0.0, 0.0, 0.001}), 0.1, 1e-12);  // |g| when the reference is 0
  EXPECT_EQ(ReferenceUncertainty(r), 0.0);
}

TEST(OneSidedFit, LineAndParabolaRecoverTheSlope) {
  std::vector<double> offsets, line, parabola, noisy;
  for (int k = 1; k <= 6; ++k) {
    const double t = -0.015 * k / 6.0;  // the backward side
    offsets.push_back(t);
    line.push_back(1.0 + 2.0 * t);
    parabola.push_back(1.0 + 2.0 * t + 40.0 * t * t);
    noisy.push_back(1.0 + 2.0 * t + (k % 2 ? 1e-4 : -1e-4));
  }
  double noise = -1.0;
  EXPECT_NEAR(FitOneSidedSlope(offsets, line, 1.0, OneSidedFit::kLine, &noise), 2.0, 1e-9);
  EXPECT_NEAR(noise, 0.0, 1e-9);
  EXPECT_NEAR(FitOneSidedSlope(offsets, parabola, 1.0, OneSidedFit::kQuadratic, &noise), 2.0, 1e-7);
  EXPECT_NEAR(noise, 0.0, 1e-6);
  // A line through a parabola: the slope at the middle of the samples, and
  // residuals that say the fit is off.
  EXPECT_NEAR(FitOneSidedSlope(offsets, parabola, 1.0, OneSidedFit::kLine, &noise), 2.0 - 80.0 * 0.0075, 1e-9);
  EXPECT_GT(noise, 0.0);
  const double slope = FitOneSidedSlope(offsets, noisy, 1.0, OneSidedFit::kLine, &noise);
  EXPECT_GT(noise, 0.0);
  EXPECT_LT(std::fabs(slope - 2.0), 4.0 * noise);
  EXPECT_THROW(FitOneSidedSlope({0.01, 0.02}, {1.0, 1.0}, 1.0, OneSidedFit::kQuadratic, &noise), InputError);
}

TEST(OneSidedFit, KinkTest) {
  EXPECT_FALSE(SlopesDisagree(1.0, 0.0, 1.04, 0.0));   // within 5 %
  EXPECT_TRUE(SlopesDisagree(1.0, 0.0, 1.06, 0.0));
  EXPECT_FALSE(SlopesDisagree(1.0, 0.1, 1.3, 0.1));    // 0.3 < 3·0.141 + 0.065
  EXPECT_TRUE(SlopesDisagree(-0.0038, 1e-5, -0.00028, 1e-5));
}

ReferenceSet OneKinkedPose() {
  ReferenceSet set;
  set.fingerprint = 0x0123456789abcdefULL;
  set.width = 1280;
  set.height = 960;
  set.command = "guidefield reference --scene s.json --seed 1 --width 1280 --height 960 --out r.json";
  ReferencePose r = Smooth();
  r.pose = {1.0, 2.0, 30.0};
  r.kind = PoseKind::kSilhouette;
  r.phi = 0.125;
  r.error_estimate = 0.002;
  r.gradient_forward = {0.31, -0.41, 0.001};
  r.gradient_backward = {0.29, -0.39, -0.002};
  r.noise_forward = {1e-3, 2e-3, 3e-6};
  r.noise_backward = {4e-3, 5e-3, 6e-6};
  r.kink = {false, true, true};
  r.uncertainty = {0.003, 0.005, 6e-6};
  r.texture = 7;
  set.poses.push_back(r);
  return set;
}

void ExpectSame(const PoseGradient& a, const PoseGradient& b) {
  EXPECT_EQ(a.d_dx, b.d_dx);
  EXPECT_EQ(a.d_dy, b.d_dy);
  EXPECT_EQ(a.d_dtheta, b.d_dtheta);
}

TEST(ReferenceJson, RoundTripsTheOneSidedKeys) {
  const ReferenceSet set = OneKinkedPose();
  const std::string path = test::ScratchDir() + "/r.json";
  SaveReferenceJson(set, path);
  const ReferenceSet back = LoadReferenceJson(path);
  EXPECT_EQ(back.fingerprint, set.fingerprint);
  EXPECT_EQ(back.width, 1280);
  EXPECT_EQ(back.height, 960);
  EXPECT_EQ(back.command, set.command);
  ASSERT_EQ(back.poses.size(), 1u);
  const ReferencePose &a = set.poses[0], &b = back.poses[0];
  EXPECT_EQ(b.kind, PoseKind::kSilhouette);
  EXPECT_EQ(b.phi, a.phi);
  EXPECT_EQ(b.texture, 7);
  EXPECT_EQ(b.error_estimate, a.error_estimate);
  ExpectSame(b.gradient, a.gradient);
  ExpectSame(b.gradient_forward, a.gradient_forward);
  ExpectSame(b.gradient_backward, a.gradient_backward);
  ExpectSame(b.noise_forward, a.noise_forward);
  ExpectSame(b.noise_backward, a.noise_backward);
  ExpectSame(b.uncertainty, a.uncertainty);
  EXPECT_EQ(b.kink, a.kink);
  EXPECT_EQ(ReferenceError(b, {0.3, -0.41, 0.001}), ReferenceError(a, {0.3, -0.41, 0.001}));
}

TEST(ReferenceJson, OldFilesLoadWithDefaults) {
  const std::string dir = test::ScratchDir();
  const std::string path = test::WriteFile(dir, "old.json", R"({
    "command": "guidefield reference --scene out/bathhouse/scene.json --seed 1 --out r.json",
    "fingerprint": "0000000000000001", "width": 640, "height": 480,
    "poses": [{"x_m": 1, "y_m": 2, "theta_deg": 30, "kind": "open", "phi": 0.1,
               "gradient": [0.3, -0.4, 0.001], "error_estimate": 0.03, "outside_fraction": 0, "texture": 2}]})");
  const ReferenceSet set = LoadReferenceJson(path);
  ASSERT_EQ(set.poses.size(), 1u);
  const ReferencePose& r = set.poses[0];
  ExpectSame(r.gradient_forward, r.gradient);
  ExpectSame(r.gradient_backward, r.gradient);
  ExpectSame(r.noise_forward, PoseGradient{});
  EXPECT_EQ(r.kink, (std::array<bool, 3>{false, false, false}));
  // Ridders' norm spread over the components: its pose-metric norm is error_estimate.
  EXPECT_NEAR(PoseMetricNorm(r.uncertainty), 0.03, 1e-12);
  EXPECT_NEAR(r.uncertainty.d_dx, 0.03 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(ReferenceUncertainty(r), 0.03 / std::sqrt(0.09 + 0.16 + 0.01), 1e-12);
  EXPECT_EQ(ReferenceError(r, r.gradient), 0.0);
}

TEST(ReferenceJson, RefusesMalformedOneSidedKeys) {
  const std::string dir = test::ScratchDir();
  auto message = [&](const std::string& extra) {
    const std::string path = test::WriteFile(dir, "r.json", R"({"fingerprint": "0000000000000001", "poses": [
        {"x_m": 1, "y_m": 1, "theta_deg": 0, "kind": "open", "phi": 0.1, "gradient": [0, 0, 0], )" + extra + "}]}");
    try {
      LoadReferenceJson(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(R"("kink": [true, false])").find("kink must be [bool, bool, bool]"), std::string::npos);
  EXPECT_NE(message(R"("kink": [1, 0, 0])").find("kink must be"), std::string::npos);
  EXPECT_NE(message(R"("uncertainty": [0, 0])").find("uncertainty must be [dx, dy, dtheta]"), std::string::npos);
  EXPECT_NE(message(R"("gradient_forward": [0, "a", 0])").find("gradient_forward[1]"), std::string::npos);
  EXPECT_EQ(message(R"("kink": [true, false, false])"), "no error");
}

}  // namespace
}  // namespace gf
