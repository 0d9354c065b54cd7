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
#include "internal/binary_io.h"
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

// One level (no refinement) at `grid`.
GlobalSurrogateOptions Single(SplineGrid grid, double smoothness) {
  GlobalSurrogateOptions options;
  options.coarse = grid;
  options.max_levels = 1;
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
  ASSERT_EQ(report.levels.size(), 1u);
  EXPECT_EQ(report.levels[0].control_values, 11u * 11u * 6u);  // (8 + 3)² × 6
  EXPECT_EQ(report.levels[0].active_cells, 8u * 8u * 6u);
  EXPECT_EQ(report.control_values, 11u * 11u * 6u);
  EXPECT_LT(report.levels[0].holdout_rms, 1e-4);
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
  ASSERT_EQ(report.levels.size(), 1u);
  EXPECT_EQ(report.levels[0].control_values, 17u * 17u * 12u);  // (14 + 3)² × 12
  EXPECT_LT(report.levels[0].holdout_rms, 5e-4);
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

TEST(GlobalSurrogate, SmoothBowlKeepsTheCoarseLevelAlone) {
  const auto samples = Sample(kBowlBox, 4000, 41, Bowl);
  // The default levels and tolerance (0.004): a quadratic is in the coarse
  // spline's space, and its only error, the smoothness bias, is ≈ 2e-3 at
  // 0.6 m with the default smoothness, so that is lowered.
  GlobalSurrogateOptions options;
  options.smoothness = 1e-6;
  GlobalFitReport report;
  const auto g = GlobalSurrogate::Fit(samples, kBowlBox, options, 7, &report);
  ASSERT_EQ(g.LevelCount(), 1u);
  EXPECT_DOUBLE_EQ(g.LevelGrid(0).spacing_m, 0.6);
  EXPECT_DOUBLE_EQ(g.LevelGrid(0).spacing_deg, 60.0);
  ASSERT_EQ(report.levels.size(), 1u);  // no cell over tolerance: no finer level
  EXPECT_LE(report.levels[0].holdout_rms, 1e-3);
  EXPECT_EQ(report.samples, samples.size());
  EXPECT_GT(report.fit_seconds, 0.0);
}

TEST(GlobalSurrogate, FineStructureIsRefinedUntilWithinTolerance) {
  const Bounds box = Box(0.0, 0.0, 3.0, 1.0);
  auto phi = [](const Pose& p) { return 0.2 + 0.05 * std::sin(2.0 * kPi * p.x_m / 0.5); };
  const auto samples = Sample(box, 8000, 51, phi);
  GlobalSurrogateOptions options;
  options.smoothness = 1e-6;
  options.tolerance = 1e-3;
  options.coarse = {0.4, 90.0};
  options.max_levels = 3;  // 0.4, 0.2, 0.1 m
  GlobalFitReport report;
  const auto g = GlobalSurrogate::Fit(samples, box, options, 7, &report);
  // A 0.5 m wave everywhere: 0.4 m and 0.2 m knots miss it in every cell,
  // so both are refined everywhere; 0.1 m knots (five per period) are
  // within 1e-3 (the spline's interpolation error is ~h⁴ f⁗ / 384 ≈ 2e-4).
  ASSERT_EQ(report.levels.size(), 3u);
  EXPECT_GT(report.levels[0].holdout_rms, options.tolerance);
  EXPECT_GT(report.levels[1].holdout_rms, options.tolerance);
  EXPECT_LE(report.levels[2].holdout_rms, options.tolerance);
  EXPECT_EQ(report.levels[1].refined_cells, 8u * 3u * 4u);  // every coarse cell (⌈3 / 0.4⌉ × ⌈1 / 0.4⌉ × 4)
  EXPECT_LT(report.levels[2].holdout_rms, report.levels[1].holdout_rms);
  EXPECT_LT(report.levels[1].holdout_rms, report.levels[0].holdout_rms);
  EXPECT_LE(report.levels[2].train_rms, report.levels[2].holdout_rms);
  std::mt19937_64 rng(6);
  for (int k = 0; k < 50; ++k) {
    const Pose p{Uniform(rng, 0.2, 2.8), Uniform(rng, 0.2, 0.8), Uniform(rng, 0.0, 360.0)};
    EXPECT_NEAR(g.Value(p).phi, phi(p), 5e-3);
  }
}

// Samples with gradients: `phi` and its gradient `grad` at seeded uniform poses.
template <typename F, typename G>
std::vector<CachedSample> SampleWithGradients(const Bounds& b, std::size_t n, std::uint64_t seed, F phi, G grad) {
  std::vector<CachedSample> samples = Sample(b, n, seed, phi);
  for (CachedSample& s : samples) s = CachedSample(s.pose, s.phi, grad(s.pose));
  return samples;
}

// |a − b| over (x, y, θ), θ per degree scaled by the pose metric.
double GradientDistance(const PoseGradient& a, const PoseGradient& b) {
  const double dx = a.d_dx - b.d_dx, dy = a.d_dy - b.d_dy;
  const double dt = (a.d_dtheta - b.d_dtheta) * kPoseMetricDegreesPerMetre;
  return std::sqrt(dx * dx + dy * dy + dt * dt);
}

// Control values of a uniform tensor spline at `grid` over `b` (the old
// single-spacing fit's size).
std::size_t UniformControlValues(const Bounds& b, SplineGrid grid) {
  const auto intervals = [](double span, double h) { return static_cast<std::size_t>(std::ceil(span / h - 1e-9)); };
  return (intervals(b.xmax - b.xmin, grid.spacing_m) + 3) * (intervals(b.ymax - b.ymin, grid.spacing_m) + 3) *
         static_cast<std::size_t>(std::lround(360.0 / grid.spacing_deg));
}

TEST(GlobalSurrogate, FlatFieldGetsOnlyTheCoarseLevel) {
  // A constant and a linear field (a cubic B-spline reproduces both exactly,
  // so no held-out cell can be over tolerance), with gradients: the default
  // options keep level 0 alone, fewer control values than a uniform
  // 0.3 m / 30° spline.
  const Bounds box = Box(0.0, 0.0, 6.0, 4.0);
  const auto constant = [](const Pose&) { return 0.4; };
  const auto linear = [](const Pose& p) { return 0.3 + 0.05 * p.x_m - 0.02 * p.y_m; };
  const auto zero = [](const Pose&) { return PoseGradient{}; };
  const auto slope = [](const Pose&) { return PoseGradient{0.05, -0.02, 0.0}; };
  const std::vector<std::vector<CachedSample>> cases = {SampleWithGradients(box, 3000, 5, constant, zero),
                                                        SampleWithGradients(box, 3000, 6, linear, slope)};
  for (const auto& samples : cases) {
    GlobalFitReport report;
    const auto g = GlobalSurrogate::Fit(samples, box, GlobalSurrogateOptions{}, 7, &report);
    ASSERT_EQ(g.LevelCount(), 1u);
    ASSERT_EQ(report.levels.size(), 1u);
    EXPECT_EQ(report.samples_with_gradient, samples.size());
    EXPECT_EQ(g.ControlValues(), UniformControlValues(box, {0.6, 60.0}));  // (10 + 3) × (7 + 3) × 6
    EXPECT_EQ(g.ControlValues(), 13u * 10u * 6u);
    EXPECT_LT(g.ControlValues(), UniformControlValues(box, {0.3, 30.0}));
    EXPECT_LT(report.holdout_rms, 1e-6);
    for (const CachedSample& s : {samples[0], samples[1], samples[2]}) {
      EXPECT_NEAR(g.Value(s.pose).phi, s.phi, 1e-6);
      EXPECT_LT(GradientDistance(g.Gradient(s.pose).gradient, s.gradient), 1e-5);
    }
  }
}

// A sharp θ-independent bump at (0.5, 0.5) in a 6 m × 6 m room that is
// otherwise flat.
constexpr double kBumpX = 0.5, kBumpY = 0.5, kBumpSigma = 0.15, kBumpHeight = 0.1;
double Bump(const Pose& p) {
  const double r2 = (p.x_m - kBumpX) * (p.x_m - kBumpX) + (p.y_m - kBumpY) * (p.y_m - kBumpY);
  return 0.2 + kBumpHeight * std::exp(-r2 / (2.0 * kBumpSigma * kBumpSigma));
}
PoseGradient BumpGradient(const Pose& p) {
  const double e = Bump(p) - 0.2;
  const double s2 = kBumpSigma * kBumpSigma;
  return PoseGradient{-e * (p.x_m - kBumpX) / s2, -e * (p.y_m - kBumpY) / s2, 0.0};
}
const Bounds kRoom = Box(0.0, 0.0, 6.0, 6.0);

TEST(GlobalSurrogate, SharpBumpRefinesOnlyNearIt) {
  const auto samples = SampleWithGradients(kRoom, 12000, 21, Bump, BumpGradient);
  GlobalFitReport report;
  const auto g = GlobalSurrogate::Fit(samples, kRoom, GlobalSurrogateOptions{}, 7, &report);
  ASSERT_GE(g.LevelCount(), 2u);
  ASSERT_EQ(report.levels.size(), g.LevelCount());
  EXPECT_GT(report.levels[1].refined_cells, 0u);
  // Where the refinement may reach: the bump exceeds the tolerance (0.004)
  // within r = σ √(2 ln(0.1 / 0.004)) ≈ 0.38 m; the coarse fit's misfit
  // beyond it decays like a cubic spline's influence, by 2 − √3 ≈ 0.27 per
  // 0.6 m knot, so from ~0.05 at the bump it is under the tolerance two
  // knots (1.2 m) further; a refined cell reaches 0.85 m (its diagonal)
  // beyond a sample in it, and its control points peak up to 1.5 finer
  // spacings (0.45 m) outside it: ≈ 2.9 m, 3.5 m with a margin. Beyond it
  // the room is flat, and nothing may be active.
  std::size_t near = 0, far = 0;
  for (std::size_t level = 1; level < g.LevelCount(); ++level) {
    for (const Pose& c : g.ActiveControlPoses(level)) {
      const double d = std::hypot(c.x_m - kBumpX, c.y_m - kBumpY);
      (d <= 3.5 ? near : far) += 1;
    }
  }
  EXPECT_GT(near, 0u);
  EXPECT_EQ(far, 0u);
  // Far fewer control values than a uniform spline at the finest spacing.
  const SplineGrid finest = g.LevelGrid(g.LevelCount() - 1);
  EXPECT_LT(g.ControlValues(), UniformControlValues(kRoom, finest) / 4);
  EXPECT_LT(g.ControlValues(), UniformControlValues(kRoom, {0.3, 30.0}));
  // The refinement helped where it went.
  EXPECT_LT(report.levels.back().holdout_rms, report.levels[0].holdout_rms);
  EXPECT_LT(report.levels.back().holdout_gradient_error, report.levels[0].holdout_gradient_error);
  std::size_t bytes = report.bytes;
  EXPECT_EQ(report.control_values, g.ControlValues());
  const std::string path = test::ScratchDir() + "/bump.gfspline";
  g.Save(path);
  EXPECT_EQ(test::ReadFile(path).size(), bytes);
  // Near the bump the refined model follows it (within a few tolerances).
  std::mt19937_64 rng(3);
  for (int k = 0; k < 100; ++k) {
    const Pose p{Uniform(rng, 0.2, 0.8), Uniform(rng, 0.2, 0.8), Uniform(rng, 0.0, 360.0)};
    EXPECT_NEAR(g.Value(p).phi, Bump(p), 0.02);
  }
  EXPECT_EQ(g.Value({-1.0, 0.5, 0.0}).confidence, Confidence::kOutsideData);
  EXPECT_EQ(g.Gradient({0.5, 0.5, 0.0}).confidence, Confidence::kHigh);
}

TEST(GlobalSurrogate, GradientSamplesReduceHeldOutGradientError) {
  // A smooth field the 0.5 m / 45° spline cannot reproduce exactly; the same
  // samples fitted with and without their gradients, the gradient error
  // measured against the formula at independent poses.
  const Bounds box = Box(0.0, 0.0, 3.0, 3.0);
  const auto phi = [](const Pose& p) {
    return 0.3 + 0.1 * std::sin(2.0 * kPi * p.x_m / 2.4) * std::cos(2.0 * kPi * p.y_m / 3.0) +
           0.05 * std::cos(p.theta_deg * kPi / 180.0);
  };
  const auto grad = [](const Pose& p) {
    const double ax = 2.0 * kPi / 2.4, ay = 2.0 * kPi / 3.0;
    return PoseGradient{0.1 * ax * std::cos(ax * p.x_m) * std::cos(ay * p.y_m),
                        -0.1 * ay * std::sin(ax * p.x_m) * std::sin(ay * p.y_m),
                        -0.05 * (kPi / 180.0) * std::sin(p.theta_deg * kPi / 180.0)};
  };
  const auto with = SampleWithGradients(box, 1500, 31, phi, grad);
  auto without = with;
  for (CachedSample& s : without) s.has_gradient = false;
  const GlobalSurrogateOptions options = Single({0.5, 45.0}, 1e-3);
  GlobalFitReport report_with, report_without;
  const auto g_with = GlobalSurrogate::Fit(with, box, options, 7, &report_with);
  const auto g_without = GlobalSurrogate::Fit(without, box, options, 7, &report_without);
  EXPECT_TRUE(std::isfinite(report_with.holdout_gradient_error));
  EXPECT_TRUE(std::isnan(report_without.holdout_gradient_error));  // no held-out gradients to compare
  std::mt19937_64 rng(32);
  double sum_with = 0.0, sum_without = 0.0;
  for (int k = 0; k < 500; ++k) {
    const Pose p{Uniform(rng, 0.1, 2.9), Uniform(rng, 0.1, 2.9), Uniform(rng, 0.0, 360.0)};
    const double a = GradientDistance(g_with.Gradient(p).gradient, grad(p));
    const double b = GradientDistance(g_without.Gradient(p).gradient, grad(p));
    sum_with += a * a;
    sum_without += b * b;
  }
  EXPECT_LT(sum_with, sum_without);
}

TEST(GlobalSurrogate, MultilevelSaveLoadRoundTripIsBitExact) {
  const auto samples = SampleWithGradients(kRoom, 6000, 22, Bump, BumpGradient);
  const auto g = GlobalSurrogate::Fit(samples, kRoom, GlobalSurrogateOptions{}, 0xfeedull);
  ASSERT_GE(g.LevelCount(), 2u);
  const std::string dir = test::ScratchDir();
  const std::string path = dir + "/multi.gfspline";
  g.Save(path);
  const auto loaded = GlobalSurrogate::Load(path, 0xfeedull);
  ASSERT_EQ(loaded.LevelCount(), g.LevelCount());
  for (std::size_t l = 0; l < g.LevelCount(); ++l) {
    EXPECT_EQ(loaded.ControlValues(l), g.ControlValues(l));
    EXPECT_EQ(loaded.LevelGrid(l).spacing_m, g.LevelGrid(l).spacing_m);
  }
  std::mt19937_64 rng(9);
  for (int k = 0; k < 300; ++k) {
    const Pose p{Uniform(rng, -0.5, 6.5), Uniform(rng, -0.5, 6.5), Uniform(rng, -360.0, 720.0)};
    const FieldGradient a = g.Gradient(p), b = loaded.Gradient(p);
    EXPECT_EQ(a.phi, b.phi);
    EXPECT_EQ(a.gradient.d_dx, b.gradient.d_dx);
    EXPECT_EQ(a.gradient.d_dy, b.gradient.d_dy);
    EXPECT_EQ(a.gradient.d_dtheta, b.gradient.d_dtheta);
    EXPECT_EQ(a.confidence, b.confidence);
    EXPECT_EQ(g.Value(p).phi, loaded.Value(p).phi);
  }
  // Saved again, the same bytes.
  const std::string again = dir + "/multi2.gfspline";
  loaded.Save(again);
  EXPECT_EQ(test::ReadFile(path), test::ReadFile(again));
}

TEST(GlobalSurrogate, VersionOneFileIsRefusedNamingTheFile) {
  // A version-1 (single dense level) file, as the previous release wrote it.
  const std::string path = test::ScratchDir() + "/old.gfspline";
  binary::Writer writer("GFSPLINE", 1, 7);
  for (double v : {0.0, 0.0, 1.0, 1.0, 0.5, 90.0}) writer.Put(v);
  for (std::uint32_t n : {5u, 5u, 4u}) writer.Put(n);
  writer.PutDoubles(std::vector<double>(100, 0.25));
  writer.Commit(path);
  const std::string message = ExpectInputError([&] { GlobalSurrogate::Load(path, 7); });
  EXPECT_EQ(message.rfind(path, 0), 0u) << message;
  EXPECT_NE(message.find("version 1, expected 2"), std::string::npos) << message;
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
  options.max_levels = 2;
  options.tolerance = 0.0;
  GlobalFitReport a, b;
  const auto ga = GlobalSurrogate::Fit(samples, kBowlBox, options, 7, &a);
  const auto gb = GlobalSurrogate::Fit(samples, kBowlBox, options, 7, &b);
  ASSERT_EQ(a.levels.size(), 2u);
  ASSERT_EQ(a.levels.size(), b.levels.size());
  for (std::size_t k = 0; k < a.levels.size(); ++k) {
    EXPECT_DOUBLE_EQ(a.levels[k].holdout_rms, b.levels[k].holdout_rms);
    EXPECT_EQ(a.levels[k].control_values, b.levels[k].control_values);
  }
  EXPECT_DOUBLE_EQ(ga.Value({1.0, 2.0, 3.0}).phi, gb.Value({1.0, 2.0, 3.0}).phi);
  // Another seed holds out other samples.
  options.seed = 2;
  GlobalFitReport c;
  GlobalSurrogate::Fit(samples, kBowlBox, options, 7, &c);
  EXPECT_NE(a.levels[0].holdout_rms, c.levels[0].holdout_rms);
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
  ASSERT_EQ(loaded.LevelCount(), 1u);
  EXPECT_DOUBLE_EQ(loaded.LevelGrid(0).spacing_m, 0.5);
  EXPECT_DOUBLE_EQ(loaded.LevelGrid(0).spacing_deg, 45.0);
  EXPECT_DOUBLE_EQ(loaded.FittedBounds().xmax, kBowlBox.xmax);
  std::mt19937_64 rng(8);
  for (int k = 0; k < 100; ++k) {
    const Pose p{Uniform(rng, -0.5, 4.5), Uniform(rng, 0.5, 5.5), Uniform(rng, -360.0, 720.0)};
    EXPECT_EQ(loaded.Value(p).phi, surrogate_->Value(p).phi);
    EXPECT_EQ(loaded.Gradient(p).gradient.d_dtheta, surrogate_->Gradient(p).gradient.d_dtheta);
  }
  // The file layout: magic, then version 2; 20 header bytes, 52 of bounds,
  // spacing and level count, per level 20 + 12 per control value (u32 key,
  // f64 value), 8 of checksum.
  const std::string bytes = test::ReadFile(path_);
  EXPECT_EQ(bytes.substr(0, 8), "GFSPLINE");
  EXPECT_EQ(bytes[8], 2);
  EXPECT_EQ(bytes.size(), 20u + 52u + 20u + 12u * (11u * 11u * 8u) + 8u);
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
  std::string version3 = bytes;
  version3[8] = 3;
  const Case cases[] = {
      {"", "not a guidefield spline"},
      {"GFCACHE1 and more bytes here", "not a guidefield spline"},
      {bytes.substr(0, 50), "truncated"},
      {bytes.substr(0, bytes.size() - 16), "truncated"},
      {version3, "version 3"},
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
  const std::size_t value0 = 20 + 52 + 20 + 4 * (11 * 11 * 8);  // after level 0's keys
  for (int b = 0; b < 8; ++b) bytes[value0 + 8 + b] = static_cast<char>((bits >> (8 * b)) & 0xff);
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
  // The coarse level on a 4 m box: (7 + 3)² × 6 = 600 control points.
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
  o.coarse = {0.5, 35.0};
  expect_bad(o, "not an integer");
  o.coarse = {0.5, 120.0};
  expect_bad(o, "at least 4");
  o.coarse = {0.0, 30.0};
  expect_bad(o, "spacing_m");
  o.coarse = {0.5, -30.0};
  expect_bad(o, "spacing_deg");
  o = {};
  o.max_levels = 0;
  expect_bad(o, "max_levels");
  o = {};
  o.gradient_weight = -0.1;
  expect_bad(o, "gradient_weight");
  o = {};
  o.gradient_tolerance = NAN;
  expect_bad(o, "gradient_tolerance");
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
  bad = samples;
  bad[4] = CachedSample(bad[4].pose, bad[4].phi, PoseGradient{0.0, INFINITY, 0.0});
  EXPECT_THROW(GlobalSurrogate::Fit(bad, kBowlBox, Single({0.5, 60.0}, 1e-3), 7), InputError);
}

TEST(GlobalCoarseSpacing, SizedToTheSiteByHand) {
  // The reference room, 5.5 m square, 12,000 samples, 60° in θ (6 knots):
  // at 0.6 m, (10 + 3)² · 6 = 1,014 control values: the default stands.
  EXPECT_DOUBLE_EQ(GlobalCoarseSpacingFor(Bounds{0.25, 0.25, 5.75, 5.75}, 12000, 60.0), 0.6);
  // 70 × 60 m: at most 2,000 knots in x–y. 1.5 m gives (47 + 3)(40 + 3) =
  // 2,150, too many; 1.6 m gives (44 + 3)(38 + 3) = 1,927.
  EXPECT_NEAR(GlobalCoarseSpacingFor(Bounds{0.0, 0.0, 70.0, 60.0}, 12000, 60.0), 1.6, 1e-9);
}

}  // namespace
}  // namespace gf
