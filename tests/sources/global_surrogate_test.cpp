#include "guidefield/sources/global_surrogate.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "internal/hash.h"
#include "test_util.h"

namespace gf {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Uniform in [lo, hi) from raw generator bits (the same on every machine).
double Uniform(std::mt19937_64& rng, double lo, double hi) {
  const double unit = static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
  return lo + (hi - lo) * unit;
}

template <typename F>
std::vector<CachedSample> Sample(const Bounds& b, std::size_t n, std::uint64_t seed, F phi) {
  std::mt19937_64 rng(seed);
  std::vector<CachedSample> samples;
  samples.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    Pose p;
    p.x_m = Uniform(rng, b.xmin, b.xmax);
    p.y_m = Uniform(rng, b.ymin, b.ymax);
    p.theta_deg = Uniform(rng, 0.0, 360.0);
    samples.push_back({p, phi(p)});
  }
  return samples;
}

Bounds Box(double xmin, double ymin, double xmax, double ymax) {
  Bounds b;
  b.xmin = xmin;
  b.ymin = ymin;
  b.xmax = xmax;
  b.ymax = ymax;
  return b;
}

GlobalSurrogateOptions Single(SplineGrid grid, double smoothness) {
  GlobalSurrogateOptions options;
  options.candidates = {grid};
  options.smoothness = smoothness;
  return options;
}

// The bowl of the exactness tests: a quadratic in x and y, θ irrelevant.
double Bowl(const Pose& p) { return (p.x_m - 2.0) * (p.x_m - 2.0) + 0.5 * (p.y_m - 3.0) * (p.y_m - 3.0) + 0.25; }
const Bounds kBowlBox = Box(0.0, 1.0, 4.0, 5.0);  // 4 m × 4 m

std::string ExpectInputError(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

TEST(SplineBasis, PartitionOfUnityAndDerivativesSumToZero) {
  for (int k = 0; k <= 1000; ++k) {
    const double t = k / 1000.0;
    double w[4], d[4];
    CubicBSplineBasis(t, w, d);
    EXPECT_NEAR(w[0] + w[1] + w[2] + w[3], 1.0, 1e-15) << t;
    EXPECT_NEAR(d[0] + d[1] + d[2] + d[3], 0.0, 1e-15) << t;
    for (int i = 0; i < 4; ++i) EXPECT_GE(w[i], 0.0);
  }
}

TEST(SplineBasis, KnownValuesAndDerivativesMatchFiniteDifferences) {
  double w[4], d[4];
  CubicBSplineBasis(0.0, w, d);
  EXPECT_NEAR(w[0], 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(w[1], 4.0 / 6.0, 1e-15);
  EXPECT_NEAR(w[2], 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(w[3], 0.0, 1e-15);
  CubicBSplineBasis(0.5, w, d);
  EXPECT_NEAR(w[0], 1.0 / 48.0, 1e-15);
  EXPECT_NEAR(w[1], 23.0 / 48.0, 1e-15);
  // Linear precision: Σ (i − 1) w_i(t) = t (control point i sits at i − 1).
  for (int k = 1; k < 100; ++k) {
    const double t = k / 100.0, h = 1e-6;
    CubicBSplineBasis(t, w, d);
    EXPECT_NEAR(-w[0] + w[2] + 2.0 * w[3], t, 1e-14);
    double wp[4], wm[4], unused[4];
    CubicBSplineBasis(t + h, wp, unused);
    CubicBSplineBasis(t - h, wm, unused);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(d[i], (wp[i] - wm[i]) / (2.0 * h), 1e-8) << t << " " << i;
  }
}

TEST(GlobalSurrogate, ReproducesAQuadraticBowlAndItsGradient) {
  const auto samples = Sample(kBowlBox, 4000, 11, Bowl);
  GlobalFitReport report;
  const auto g = GlobalSurrogate::Fit(samples, kBowlBox, Single({0.5, 60.0}, 1e-9), 7, &report);
  EXPECT_EQ(report.samples, samples.size());
  ASSERT_EQ(report.candidates.size(), 1u);
  EXPECT_EQ(report.candidates[0].control_points, 11u * 11u * 6u);  // (8 + 3)² × 6
  EXPECT_LT(report.candidates[0].holdout_rms, 1e-4);
  std::mt19937_64 rng(99);
  for (int k = 0; k < 200; ++k) {
    Pose p{Uniform(rng, 0.3, 3.7), Uniform(rng, 1.3, 4.7), Uniform(rng, -720.0, 720.0)};
    const FieldGradient gr = g.Gradient(p);
    EXPECT_NEAR(g.Value(p).phi, Bowl(p), 1e-3);
    EXPECT_NEAR(gr.phi, Bowl(p), 1e-3);
    EXPECT_NEAR(gr.gradient.d_dx, 2.0 * (p.x_m - 2.0), 1e-2);
    EXPECT_NEAR(gr.gradient.d_dy, 1.0 * (p.y_m - 3.0), 1e-2);
    EXPECT_NEAR(gr.gradient.d_dtheta, 0.0, 1e-4);
    EXPECT_EQ(gr.confidence, Confidence::kHigh);
    EXPECT_EQ(g.Value(p).confidence, Confidence::kHigh);
    EXPECT_EQ(g.Value(p).cost.evaluations, 0u);
  }
}

// Above 2000 control values the fit uses conjugate gradients instead of a
// sparse factorization: it must still find the bowl (to the smoothness
// penalty's small bias: 1e-5 here).
TEST(GlobalSurrogate, LargeGridReproducesTheBowlToo) {
  const auto samples = Sample(kBowlBox, 8000, 12, Bowl);
  GlobalFitReport report;
  const auto g = GlobalSurrogate::Fit(samples, kBowlBox, Single({0.3, 30.0}, 1e-5), 7, &report);
  ASSERT_EQ(report.candidates.size(), 1u);
  EXPECT_EQ(report.candidates[0].control_points, 17u * 17u * 12u);  // (14 + 3)² × 12
  EXPECT_LT(report.candidates[0].holdout_rms, 5e-4);
  std::mt19937_64 rng(98);
  double worst_value = 0.0, worst_gradient = 0.0;
  for (int k = 0; k < 200; ++k) {
    Pose p{Uniform(rng, 0.3, 3.7), Uniform(rng, 1.3, 4.7), Uniform(rng, 0.0, 360.0)};
    const FieldGradient gr = g.Gradient(p);
    worst_value = std::max(worst_value, std::fabs(gr.phi - Bowl(p)));
    worst_gradient = std::max({worst_gradient, std::fabs(gr.gradient.d_dx - 2.0 * (p.x_m - 2.0)),
                               std::fabs(gr.gradient.d_dy - (p.y_m - 3.0)), 100.0 * std::fabs(gr.gradient.d_dtheta)});
  }
  EXPECT_LT(worst_value, 2e-3);
  EXPECT_LT(worst_gradient, 2e-2);
}

TEST(GlobalSurrogate, ConstantFieldIsReproducedEverywhere) {
  const auto samples = Sample(kBowlBox, 1000, 3, [](const Pose&) { return 0.375; });
  const auto g = GlobalSurrogate::Fit(samples, kBowlBox, Single({0.6, 45.0}, 1e-3), 7);
  std::mt19937_64 rng(5);
  for (int k = 0; k < 100; ++k) {
    Pose p{Uniform(rng, 0.0, 4.0), Uniform(rng, 1.0, 5.0), Uniform(rng, 0.0, 360.0)};
    EXPECT_NEAR(g.Value(p).phi, 0.375, 1e-9);
  }
}

double Wave(const Pose& p) { return 0.05 * std::sin(p.theta_deg * kPi / 180.0) + 0.1; }

TEST(GlobalSurrogate, PeriodicInThetaAcrossTheSeam) {
  const Bounds box = Box(-1.0, -1.0, 1.0, 1.0);
  const auto samples = Sample(box, 3000, 21, Wave);
  const auto g = GlobalSurrogate::Fit(samples, box, Single({0.5, 30.0}, 1e-9), 7);
  for (double theta : {0.0, 0.5, 10.0, 95.0, 180.0, 271.0, 359.5, 359.999}) {
    const Pose p{0.1, -0.2, theta};
    const FieldGradient gr = g.Gradient(p);
    EXPECT_NEAR(gr.phi, Wave(p), 1e-4) << theta;
    EXPECT_NEAR(gr.gradient.d_dtheta, 0.05 * std::cos(theta * kPi / 180.0) * kPi / 180.0, 1e-5) << theta;
  }
  // Continuity across 0/360: the value and ∂/∂θ one degree apart across the
  // seam differ as the exact field does; a wrapped angle gives the same answer.
  const FieldGradient below = g.Gradient({0.1, -0.2, 359.5});
  const FieldGradient above = g.Gradient({0.1, -0.2, 0.5});
  EXPECT_NEAR(above.phi - below.phi, 0.05 * (std::sin(0.5 * kPi / 180) - std::sin(-0.5 * kPi / 180)), 2e-5);
  EXPECT_NEAR(above.gradient.d_dtheta, below.gradient.d_dtheta, 1e-6);
  const FieldGradient at0 = g.Gradient({0.1, -0.2, 0.0});
  const FieldGradient at360 = g.Gradient({0.1, -0.2, 360.0});
  const FieldGradient atm = g.Gradient({0.1, -0.2, -1e-12});
  EXPECT_NEAR(at0.phi, at360.phi, 1e-12);
  EXPECT_NEAR(at0.phi, atm.phi, 1e-12);
  EXPECT_NEAR(at0.gradient.d_dtheta, atm.gradient.d_dtheta, 1e-12);
  EXPECT_NEAR(g.Value({0.1, -0.2, 30.0}).phi, g.Value({0.1, -0.2, 390.0}).phi, 1e-12);
}

TEST(GlobalSurrogate, GradientMatchesCentralDifferenceOfValue) {
  const Bounds box = Box(0.0, 0.0, 3.0, 2.0);
  auto phi = [](const Pose& p) {
    const double t = p.theta_deg * kPi / 180.0;
    return 0.3 + 0.1 * std::sin(2.0 * p.x_m) * std::cos(1.5 * p.y_m) + 0.05 * std::cos(t - p.x_m);
  };
  const auto samples = Sample(box, 5000, 31, phi);
  const auto g = GlobalSurrogate::Fit(samples, box, Single({0.4, 40.0}, 1e-3), 7);
  std::mt19937_64 rng(77);
  for (int k = 0; k < 200; ++k) {
    const Pose p{Uniform(rng, 0.01, 2.99), Uniform(rng, 0.01, 1.99), Uniform(rng, 0.0, 360.0)};
    const double hm = 1e-5, hd = 1e-4;
    const FieldGradient gr = g.Gradient(p);
    const double fx = (g.Value({p.x_m + hm, p.y_m, p.theta_deg}).phi - g.Value({p.x_m - hm, p.y_m, p.theta_deg}).phi) / (2 * hm);
    const double fy = (g.Value({p.x_m, p.y_m + hm, p.theta_deg}).phi - g.Value({p.x_m, p.y_m - hm, p.theta_deg}).phi) / (2 * hm);
    const double ft = (g.Value({p.x_m, p.y_m, p.theta_deg + hd}).phi - g.Value({p.x_m, p.y_m, p.theta_deg - hd}).phi) / (2 * hd);
    EXPECT_NEAR(gr.gradient.d_dx, fx, 1e-6 + 1e-5 * std::fabs(fx));
    EXPECT_NEAR(gr.gradient.d_dy, fy, 1e-6 + 1e-5 * std::fabs(fy));
    EXPECT_NEAR(gr.gradient.d_dtheta, ft, 1e-7 + 1e-5 * std::fabs(ft));
    EXPECT_DOUBLE_EQ(gr.phi, g.Value(p).phi);
    // And the fit itself is close to the field it was fitted to.
    EXPECT_NEAR(gr.phi, phi(p), 5e-3);
  }
}

TEST(GlobalSurrogate, SmoothBowlKeepsTheCoarsestSpacing) {
  const auto samples = Sample(kBowlBox, 4000, 41, Bowl);
  GlobalSurrogateOptions options;  // the default candidates
  options.tolerance = 1e-3;
  options.smoothness = 1e-6;  // the default's bias on a quadratic is ≈ 2e-3 at 0.6 m
  GlobalFitReport report;
  const auto g = GlobalSurrogate::Fit(samples, kBowlBox, options, 7, &report);
  EXPECT_DOUBLE_EQ(g.Grid().spacing_m, 0.6);
  EXPECT_DOUBLE_EQ(g.Grid().spacing_deg, 60.0);
  EXPECT_DOUBLE_EQ(report.chosen.spacing_m, 0.6);
  ASSERT_EQ(report.candidates.size(), 1u);  // the finer ones are not tried
  EXPECT_LE(report.candidates[0].holdout_rms, 1e-3);
  EXPECT_EQ(report.samples, samples.size());
  EXPECT_GT(report.fit_seconds, 0.0);
}

TEST(GlobalSurrogate, FineStructureChoosesAFinerSpacing) {
  const Bounds box = Box(0.0, 0.0, 3.0, 3.0);
  auto phi = [](const Pose& p) { return 0.2 + 0.05 * std::sin(2.0 * kPi * p.x_m / 0.5); };
  const auto samples = Sample(box, 6000, 51, phi);
  GlobalSurrogateOptions options;
  options.smoothness = 1e-6;
  options.tolerance = 1e-3;
  options.candidates = {{0.6, 90.0}, {0.4, 90.0}, {0.2, 90.0}, {0.1, 90.0}, {0.075, 90.0}};
  GlobalFitReport report;
  const auto g = GlobalSurrogate::Fit(samples, box, options, 7, &report);
  // A 0.5 m wave needs knots well under its half period: 0.1 m is the first
  // spacing within the tolerance; coarser ones are not, finer ones are not tried.
  EXPECT_DOUBLE_EQ(g.Grid().spacing_m, 0.1);
  EXPECT_DOUBLE_EQ(report.chosen.spacing_m, 0.1);
  ASSERT_EQ(report.candidates.size(), 4u);
  EXPECT_LE(report.candidates[3].holdout_rms, options.tolerance);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_GT(report.candidates[k].holdout_rms, options.tolerance) << k;
    EXPECT_GT(report.candidates[k].holdout_rms, report.candidates[3].holdout_rms) << k;
  }
  EXPECT_LE(report.candidates[3].train_rms, report.candidates[3].holdout_rms);
  std::mt19937_64 rng(6);
  for (int k = 0; k < 50; ++k) {
    const Pose p{Uniform(rng, 0.2, 2.8), Uniform(rng, 0.2, 2.8), Uniform(rng, 0.0, 360.0)};
    EXPECT_NEAR(g.Value(p).phi, phi(p), 5e-3);
  }
}

TEST(GlobalSurrogate, NoCandidateMeetsToleranceTakesLowestHoldoutError) {
  const Bounds box = Box(0.0, 0.0, 3.0, 3.0);
  auto phi = [](const Pose& p) { return 0.2 + 0.05 * std::sin(2.0 * kPi * p.x_m / 0.5); };
  const auto samples = Sample(box, 3000, 52, phi);
  GlobalSurrogateOptions options;
  options.tolerance = 0.0;
  options.candidates = {{0.6, 90.0}, {0.15, 90.0}, {1.0, 90.0}};
  GlobalFitReport report;
  const auto g = GlobalSurrogate::Fit(samples, box, options, 7, &report);
  ASSERT_EQ(report.candidates.size(), 3u);
  EXPECT_DOUBLE_EQ(g.Grid().spacing_m, 0.15);
  EXPECT_LT(report.candidates[1].holdout_rms, report.candidates[0].holdout_rms);
  EXPECT_LT(report.candidates[1].holdout_rms, report.candidates[2].holdout_rms);
}

TEST(GlobalSurrogate, OutsideTheBoxIsClampedAndFlagged) {
  const auto samples = Sample(kBowlBox, 3000, 61, Bowl);
  const auto g = GlobalSurrogate::Fit(samples, kBowlBox, Single({0.5, 60.0}, 1e-9), 7);
  struct Case {
    Pose outside, clamped;
    bool x_clamped, y_clamped;
  };
  const Case cases[] = {
      {{-1.0, 3.0, 10.0}, {0.0, 3.0, 10.0}, true, false},
      {{5.0, 2.0, 100.0}, {4.0, 2.0, 100.0}, true, false},
      {{1.0, 0.0, 200.0}, {1.0, 1.0, 200.0}, false, true},
      {{3.5, 9.0, 300.0}, {3.5, 5.0, 300.0}, false, true},
      {{-7.0, 50.0, 5.0}, {0.0, 5.0, 5.0}, true, true},
  };
  for (const Case& c : cases) {
    const FieldValue v = g.Value(c.outside);
    const FieldGradient gr = g.Gradient(c.outside);
    const FieldGradient inside = g.Gradient(c.clamped);
    EXPECT_EQ(v.confidence, Confidence::kOutsideData);
    EXPECT_EQ(gr.confidence, Confidence::kOutsideData);
    EXPECT_EQ(inside.confidence, Confidence::kHigh);  // the edge itself belongs to the box
    EXPECT_DOUBLE_EQ(v.phi, g.Value(c.clamped).phi);
    EXPECT_DOUBLE_EQ(gr.phi, v.phi);
    EXPECT_NEAR(v.phi, Bowl(c.clamped), 1e-3);
    EXPECT_TRUE(std::isfinite(gr.gradient.d_dx) && std::isfinite(gr.gradient.d_dy) &&
                std::isfinite(gr.gradient.d_dtheta));
    EXPECT_EQ(gr.gradient.d_dx, c.x_clamped ? 0.0 : inside.gradient.d_dx);
    EXPECT_EQ(gr.gradient.d_dy, c.y_clamped ? 0.0 : inside.gradient.d_dy);
    EXPECT_DOUBLE_EQ(gr.gradient.d_dtheta, inside.gradient.d_dtheta);
  }
  // Non-finite poses: outside, and never NaN.
  for (const Pose& p : {Pose{NAN, 2.0, 0.0}, Pose{1.0, INFINITY, 0.0}, Pose{1.0, 2.0, NAN},
                        Pose{-INFINITY, 2.0, INFINITY}}) {
    const FieldGradient gr = g.Gradient(p);
    EXPECT_EQ(gr.confidence, Confidence::kOutsideData);
    EXPECT_EQ(g.Value(p).confidence, Confidence::kOutsideData);
    EXPECT_TRUE(std::isfinite(gr.phi) && std::isfinite(g.Value(p).phi));
    EXPECT_TRUE(std::isfinite(gr.gradient.d_dx) && std::isfinite(gr.gradient.d_dy) &&
                std::isfinite(gr.gradient.d_dtheta));
  }
}

TEST(GlobalSurrogate, SamplesOutsideTheBoxAreNotUsed) {
  auto samples = Sample(kBowlBox, 2000, 62, Bowl);
  // Far-off samples with wild values would wreck the fit if they were used.
  samples.push_back({{-3.0, 3.0, 0.0}, 1000.0});
  samples.push_back({{2.0, 9.0, 0.0}, -1000.0});
  GlobalFitReport report;
  const auto g = GlobalSurrogate::Fit(samples, kBowlBox, Single({0.5, 60.0}, 1e-9), 7, &report);
  EXPECT_EQ(report.samples, samples.size() - 2);
  EXPECT_NEAR(g.Value({0.2, 3.0, 0.0}).phi, Bowl({0.2, 3.0, 0.0}), 1e-3);
  EXPECT_NEAR(g.Value({2.0, 4.8, 0.0}).phi, Bowl({2.0, 4.8, 0.0}), 1e-3);
}

TEST(GlobalSurrogate, FitIsDeterministic) {
  const auto samples = Sample(kBowlBox, 2000, 63, Wave);
  GlobalSurrogateOptions options = Single({0.8, 45.0}, 1e-3);
  options.candidates.push_back({0.5, 30.0});
  options.tolerance = 0.0;
  GlobalFitReport a, b;
  const auto ga = GlobalSurrogate::Fit(samples, kBowlBox, options, 7, &a);
  const auto gb = GlobalSurrogate::Fit(samples, kBowlBox, options, 7, &b);
  ASSERT_EQ(a.candidates.size(), b.candidates.size());
  for (std::size_t k = 0; k < a.candidates.size(); ++k) {
    EXPECT_DOUBLE_EQ(a.candidates[k].holdout_rms, b.candidates[k].holdout_rms);
  }
  EXPECT_DOUBLE_EQ(ga.Value({1.0, 2.0, 3.0}).phi, gb.Value({1.0, 2.0, 3.0}).phi);
  // Another seed holds out other samples.
  options.seed = 2;
  GlobalFitReport c;
  GlobalSurrogate::Fit(samples, kBowlBox, options, 7, &c);
  EXPECT_NE(a.candidates[0].holdout_rms, c.candidates[0].holdout_rms);
}

class GlobalSurrogateFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::ScratchDir();
    path_ = dir_ + "/field.gfspline";
    auto phi = [](const Pose& p) { return Bowl(p) + Wave(p); };
    surrogate_ = std::make_unique<GlobalSurrogate>(
        GlobalSurrogate::Fit(Sample(kBowlBox, 2000, 71, phi), kBowlBox, Single({0.5, 45.0}, 1e-3), kPrint));
    surrogate_->Save(path_);
  }
  void Corrupt(std::size_t offset) {
    std::string bytes = test::ReadFile(path_);
    ASSERT_LT(offset, bytes.size());
    bytes[offset] = static_cast<char>(bytes[offset] ^ 0x5a);
    std::ofstream(path_, std::ios::binary | std::ios::trunc) << bytes;
  }
  static constexpr std::uint64_t kPrint = 0x1234abcd5678ef01ull;
  std::string dir_, path_;
  std::unique_ptr<GlobalSurrogate> surrogate_;
};

TEST_F(GlobalSurrogateFile, RoundTripGivesIdenticalValues) {
  const auto loaded = GlobalSurrogate::Load(path_, kPrint);
  EXPECT_DOUBLE_EQ(loaded.Grid().spacing_m, 0.5);
  EXPECT_DOUBLE_EQ(loaded.Grid().spacing_deg, 45.0);
  EXPECT_DOUBLE_EQ(loaded.FittedBounds().xmax, kBowlBox.xmax);
  std::mt19937_64 rng(8);
  for (int k = 0; k < 100; ++k) {
    const Pose p{Uniform(rng, -0.5, 4.5), Uniform(rng, 0.5, 5.5), Uniform(rng, -360.0, 720.0)};
    EXPECT_EQ(loaded.Value(p).phi, surrogate_->Value(p).phi);
    EXPECT_EQ(loaded.Gradient(p).gradient.d_dtheta, surrogate_->Gradient(p).gradient.d_dtheta);
  }
  // The file layout: magic, then version 1, then 8·n + 88 bytes in all.
  const std::string bytes = test::ReadFile(path_);
  EXPECT_EQ(bytes.substr(0, 8), "GFSPLINE");
  EXPECT_EQ(bytes[8], 1);
  EXPECT_EQ(bytes.size(), 80u + 8u * (11u * 11u * 8u) + 8u);
  std::ifstream tmp(path_ + ".tmp");
  EXPECT_FALSE(tmp.good());
}

TEST_F(GlobalSurrogateFile, CorruptByteIsAChecksumError) {
  Corrupt(200);
  const std::string message = ExpectInputError([&] { GlobalSurrogate::Load(path_, kPrint); });
  EXPECT_EQ(message.rfind(path_, 0), 0u) << message;
  EXPECT_NE(message.find("checksum"), std::string::npos) << message;
}

TEST_F(GlobalSurrogateFile, AnotherFingerprintIsRejected) {
  const std::string message = ExpectInputError([&] { GlobalSurrogate::Load(path_, kPrint + 1); });
  EXPECT_EQ(message.rfind(path_, 0), 0u) << message;
  EXPECT_NE(message.find("another scene"), std::string::npos) << message;
}

TEST_F(GlobalSurrogateFile, BadFilesAreInputErrorsNamingThePath) {
  const std::string bytes = test::ReadFile(path_);
  struct Case {
    std::string content, expected;
  };
  std::string version2 = bytes;
  version2[8] = 2;
  const Case cases[] = {
      {"", "not a guidefield spline"},
      {"GFCACHE1 and more bytes here", "not a guidefield spline"},
      {bytes.substr(0, 50), "truncated"},
      {bytes.substr(0, bytes.size() - 16), "truncated"},
      {version2, "version 2"},
  };
  for (const Case& c : cases) {
    const std::string path = test::WriteFile(dir_, "bad.gfspline", c.content);
    const std::string message = ExpectInputError([&] { GlobalSurrogate::Load(path, kPrint); });
    EXPECT_EQ(message.rfind(path, 0), 0u) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  }
  const std::string missing = dir_ + "/missing.gfspline";
  EXPECT_EQ(ExpectInputError([&] { GlobalSurrogate::Load(missing, kPrint); }).rfind(missing, 0), 0u);
}

TEST_F(GlobalSurrogateFile, NonFiniteControlValueIsRejected) {
  // A NaN with a valid checksum: rewrite one control value and the checksum.
  std::string bytes = test::ReadFile(path_);
  const double nan = std::nan("");
  std::uint64_t bits;
  std::memcpy(&bits, &nan, sizeof bits);
  for (int b = 0; b < 8; ++b) bytes[120 + b] = static_cast<char>((bits >> (8 * b)) & 0xff);
  const std::uint64_t hash = Fnv1a64(bytes.data(), bytes.size() - 8);
  for (int b = 0; b < 8; ++b) bytes[bytes.size() - 8 + b] = static_cast<char>((hash >> (8 * b)) & 0xff);
  const std::string path = test::WriteFile(dir_, "nan.gfspline", bytes);
  const std::string message = ExpectInputError([&] { GlobalSurrogate::Load(path, kPrint); });
  EXPECT_NE(message.find("non-finite"), std::string::npos) << message;
}

TEST_F(GlobalSurrogateFile, SaveToAMissingFolderIsARuntimeFailure) {
  EXPECT_THROW(surrogate_->Save(dir_ + "/no/such/folder/field.gfspline"), RuntimeFailure);
}

TEST(GlobalSurrogate, TooFewSamplesIsAnInputError) {
  // The coarsest candidate on a 4 m box: (7 + 3)² × 6 = 600 control points.
  const auto samples = Sample(kBowlBox, 599, 81, Bowl);
  GlobalSurrogateOptions options;
  const std::string message =
      ExpectInputError([&] { GlobalSurrogate::Fit(samples, kBowlBox, options, 7); });
  EXPECT_NE(message.find("600 control points"), std::string::npos) << message;
  // Exactly enough fits.
  const auto enough = Sample(kBowlBox, 600, 81, Bowl);
  EXPECT_NO_THROW(GlobalSurrogate::Fit(enough, kBowlBox, Single({0.6, 60.0}, 1e-3), 7));
}

TEST(GlobalSurrogate, InvalidOptionsAndInputsAreInputErrors) {
  const auto samples = Sample(kBowlBox, 1000, 91, Bowl);
  auto expect_bad = [&](GlobalSurrogateOptions options, const std::string& expected) {
    const std::string message =
        ExpectInputError([&] { GlobalSurrogate::Fit(samples, kBowlBox, options, 7); });
    EXPECT_NE(message.find(expected), std::string::npos) << message;
  };
  GlobalSurrogateOptions o;
  o.candidates = {{0.5, 35.0}};
  expect_bad(o, "not an integer");
  o.candidates = {{0.5, 120.0}};
  expect_bad(o, "at least 4");
  o.candidates = {{0.0, 30.0}};
  expect_bad(o, "spacing_m");
  o.candidates = {{0.5, -30.0}};
  expect_bad(o, "spacing_deg");
  o.candidates = {};
  expect_bad(o, "candidates");
  o = {};
  o.smoothness = 0.0;
  expect_bad(o, "smoothness");
  o = {};
  o.holdout_fraction = 1.0;
  expect_bad(o, "holdout_fraction");
  o = {};
  o.tolerance = -1.0;
  expect_bad(o, "tolerance");
  EXPECT_NO_THROW(GlobalSurrogateOptions{}.Validate("ctx"));
  EXPECT_THROW(GlobalSurrogate::Fit(samples, Box(0, 0, 0, 1), Single({0.5, 60.0}, 1e-3), 7), InputError);
  auto bad = samples;
  bad[3].phi = NAN;
  EXPECT_THROW(GlobalSurrogate::Fit(bad, kBowlBox, Single({0.5, 60.0}, 1e-3), 7), InputError);
}

}  // namespace
}  // namespace gf
