#include "guidefield/sources/local_surrogate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "guidefield/core/error.h"
#include "guidefield/sources/cache.h"
#include "guidefield/sources/direct_field.h"

namespace gf {
namespace {

constexpr double kPi = 3.14159265358979323846;

// ‖a − b‖ over (x, y, θ) with θ per degree weighted by kPoseMetricDegreesPerMetre
// (the norm field_source.h defines for gradients).
double GradientDistance(const PoseGradient& a, const PoseGradient& b) {
  const double dx = a.d_dx - b.d_dx, dy = a.d_dy - b.d_dy;
  const double dt = (a.d_dtheta - b.d_dtheta) * kPoseMetricDegreesPerMetre;
  return std::sqrt(dx * dx + dy * dy + dt * dt);
}
double GradientNorm(const PoseGradient& a) { return GradientDistance(a, PoseGradient{}); }

bool Finite(const FieldGradient& g) {
  return std::isfinite(g.phi) && std::isfinite(g.gradient.d_dx) && std::isfinite(g.gradient.d_dy) &&
         std::isfinite(g.gradient.d_dtheta) && std::isfinite(g.error_estimate);
}

LocalSurrogateOptions WithLoss(RobustLoss loss) {
  LocalSurrogateOptions options;
  options.loss = loss;
  return options;
}

// An exact quadratic in (x, y, θ), smooth across θ = 0/360 (its θ term is in
// the angle difference to 5°; its only kink is at 185°, far from the poses
// tested).
double QuadT(const Pose& p) { return AngleDifferenceDegrees(p.theta_deg, 5.0) / 100.0; }
double QuadValue(const Pose& p) {
  const double x = p.x_m, y = p.y_m, t = QuadT(p);
  return 0.3 + 0.1 * x - 0.2 * y + 0.5 * x * y + 0.8 * x * x - 0.4 * y * y + t * t + 0.5 * t * x - 0.3 * t * y;
}
PoseGradient QuadGradient(const Pose& p) {
  const double x = p.x_m, y = p.y_m, t = QuadT(p);
  PoseGradient g;
  g.d_dx = 0.1 + 0.5 * y + 1.6 * x + 0.5 * t;
  g.d_dy = -0.2 + 0.5 * x - 0.8 * y - 0.3 * t;
  g.d_dtheta = (2.0 * t + 0.5 * x - 0.3 * y) / 100.0;  // per degree
  return g;
}

TEST(LocalSurrogate, ReproducesAQuadraticExactlyIncludingAcrossTheSeam) {
  const FormulaField field("quadratic", QuadValue, QuadGradient);
  const Pose poses[] = {{1.0, 2.0, 40.0}, {0.3, -0.5, 0.0},   {0.3, -0.5, 359.5}, {-1.2, 0.7, 2.0},
                        {2.0, 1.0, 358.0}, {0.0, 0.0, 359.99}, {0.5, 0.5, 0.01},   {-0.4, 1.1, 725.0}};
  for (RobustLoss loss : {RobustLoss::kNone, RobustLoss::kHuber, RobustLoss::kCauchy}) {
    CachedField cache(field, 1);
    const LocalSurrogate surrogate(cache, WithLoss(loss));
    for (const Pose& pose : poses) {
      SCOPED_TRACE(testing::Message() << "loss " << static_cast<int>(loss) << " pose (" << pose.x_m << ", "
                                      << pose.y_m << ", " << pose.theta_deg << ")");
      const FieldGradient g = surrogate.Gradient(pose);
      const PoseGradient exact = QuadGradient(pose);
      ASSERT_TRUE(Finite(g));
      EXPECT_LE(GradientDistance(g.gradient, exact), 1e-6 * GradientNorm(exact));
      EXPECT_NEAR(g.gradient.d_dtheta, exact.d_dtheta, 1e-6 * std::fabs(exact.d_dtheta) + 1e-12);
      EXPECT_NEAR(g.phi, QuadValue(pose), 1e-9);
      EXPECT_EQ(g.confidence, Confidence::kHigh);
      EXPECT_LT(g.error_estimate, 1e-6);
      EXPECT_NEAR(surrogate.Value(pose).phi, QuadValue(pose), 1e-9);
    }
  }
}

TEST(LocalSurrogate, PeriodicSinusoidInThetaWithinTwoPercent) {
  // Φ = 0.5 + 0.2 sin(4θ) + 0.05 x: four periods per turn, continuous at 0/360.
  const double k = 4.0 * kPi / 180.0;  // radians per degree
  const FormulaField field(
      "sinusoid", [&](const Pose& p) { return 0.5 + 0.2 * std::sin(k * p.theta_deg) + 0.05 * p.x_m; },
      [&](const Pose& p) { return PoseGradient{0.05, 0.0, 0.2 * k * std::cos(k * p.theta_deg)}; });
  CachedField cache(field, 2);
  const LocalSurrogate surrogate(cache, LocalSurrogateOptions{});
  // Poses where |cos 4θ| ≥ 0.7, so that 2 % of the derivative is a real bound.
  for (double theta : {0.0, 1.0, 359.0, 45.0, 100.0, 270.0, 182.0}) {
    SCOPED_TRACE(testing::Message() << "theta " << theta);
    const Pose pose{0.4, -0.3, theta};
    const double exact = 0.2 * k * std::cos(k * theta);
    ASSERT_GE(std::fabs(std::cos(k * theta)), 0.7);
    const FieldGradient g = surrogate.Gradient(pose);
    ASSERT_TRUE(Finite(g));
    EXPECT_NEAR(g.gradient.d_dtheta, exact, 0.02 * std::fabs(exact));
    EXPECT_NEAR(g.gradient.d_dx, 0.05, 0.02 * 0.05);
    EXPECT_NEAR(g.gradient.d_dy, 0.0, 0.02 * 0.05);
    EXPECT_EQ(g.confidence, Confidence::kHigh);
  }
}

// Φ = 0.01 x + a step of 0.05 beyond y = p.y + offset (a visibility jump on
// one side of the neighbourhood; the query itself is on the smooth side).
FormulaField StepField(const Pose& p, double offset) {
  return FormulaField(
      "step", [p, offset](const Pose& q) { return 0.01 * q.x_m + (q.y_m > p.y_m + offset ? 0.05 : 0.0); },
      [](const Pose&) { return PoseGradient{0.01, 0.0, 0.0}; });
}

FieldGradient GradientOnFreshCache(const FieldSource& field, const Pose& p, RobustLoss loss) {
  CachedField cache(field, 3);
  return LocalSurrogate(cache, WithLoss(loss)).Gradient(p);
}

TEST(LocalSurrogate, RobustLossResistsAStepInTheNeighbourhood) {
  const Pose p{1.0, 2.0, 40.0};
  const FormulaField step = StepField(p, 0.02);
  const PoseGradient truth{0.01, 0.0, 0.0};
  const FieldGradient plain = GradientOnFreshCache(step, p, RobustLoss::kNone);
  ASSERT_TRUE(Finite(plain));
  const double plain_error = GradientDistance(plain.gradient, truth);
  for (RobustLoss loss : {RobustLoss::kHuber, RobustLoss::kCauchy}) {
    SCOPED_TRACE(testing::Message() << "loss " << static_cast<int>(loss));
    const FieldGradient robust = GradientOnFreshCache(step, p, loss);
    ASSERT_TRUE(Finite(robust));
    EXPECT_NEAR(robust.gradient.d_dx, 0.01, 0.1 * 0.01);
    EXPECT_LT(std::fabs(robust.gradient.d_dy), 0.5);
    const double robust_error = GradientDistance(robust.gradient, truth);
    EXPECT_LT(robust_error, plain_error);
    EXPECT_LT(3.0 * robust_error, plain_error) << "the plain fit should be visibly worse";
  }
  // The plain fit cannot down-weight anything; its residuals show the jump.
  EXPECT_EQ(plain.confidence, Confidence::kLow);
}

TEST(LocalSurrogate, ConfidenceIsLowOnAStepCoveringMuchOfTheNeighbourhoodAndHighWhenSmooth) {
  const Pose p{1.0, 2.0, 40.0};
  // A step closer to the query: a third of the neighbourhood lies beyond it.
  const FormulaField step = StepField(p, 0.01);
  const FormulaField plane("plane", [](const Pose& q) { return 0.01 * q.x_m; },
                            [](const Pose&) { return PoseGradient{0.01, 0.0, 0.0}; });
  for (RobustLoss loss : {RobustLoss::kNone, RobustLoss::kHuber, RobustLoss::kCauchy}) {
    SCOPED_TRACE(testing::Message() << "loss " << static_cast<int>(loss));
    const FieldGradient jumped = GradientOnFreshCache(step, p, loss);
    EXPECT_TRUE(Finite(jumped));
    EXPECT_EQ(jumped.confidence, Confidence::kLow);
    const FieldGradient smooth = GradientOnFreshCache(plane, p, loss);
    EXPECT_TRUE(Finite(smooth));
    EXPECT_EQ(smooth.confidence, Confidence::kHigh);
    EXPECT_NEAR(smooth.gradient.d_dx, 0.01, 1e-9);
    EXPECT_NEAR(smooth.gradient.d_dy, 0.0, 1e-9);
    EXPECT_NEAR(smooth.gradient.d_dtheta, 0.0, 1e-11);
  }
}

TEST(LocalSurrogate, ColdQueryEvaluatesTheStencilAndARepeatCostsNothing) {
  const FormulaField field("quadratic", QuadValue, QuadGradient);
  CachedField cache(field, 4);
  const LocalSurrogate surrogate(cache, LocalSurrogateOptions{});
  const Pose p{0.2, 0.3, 10.0};
  const FieldGradient cold = surrogate.Gradient(p);
  EXPECT_GT(cold.cost.evaluations, 0u);
  EXPECT_LE(cold.cost.evaluations, 15u);  // centre, 6 axis points, 8 corners
  EXPECT_EQ(cache.Size(), cold.cost.evaluations);
  const FieldGradient warm = surrogate.Gradient(p);
  EXPECT_EQ(warm.cost.evaluations, 0u);
  EXPECT_GT(warm.cost.cache_hits, 0u);
  EXPECT_EQ(warm.gradient.d_dx, cold.gradient.d_dx);
  EXPECT_EQ(warm.gradient.d_dy, cold.gradient.d_dy);
  EXPECT_EQ(warm.gradient.d_dtheta, cold.gradient.d_dtheta);
  // A query 1 mm away finds every stencil pose within the cache's tolerance.
  const FieldGradient near = surrogate.Gradient(Pose{0.201, 0.3, 10.0});
  EXPECT_EQ(near.cost.evaluations, 0u);
  EXPECT_EQ(surrogate.Value(p).cost.evaluations, 0u);
}

TEST(LocalSurrogate, ConstantFieldGivesAZeroGradient) {
  const FormulaField field("constant", [](const Pose&) { return 0.42; },
                            [](const Pose&) { return PoseGradient{}; });
  for (RobustLoss loss : {RobustLoss::kNone, RobustLoss::kHuber, RobustLoss::kCauchy}) {
    CachedField cache(field, 5);
    const LocalSurrogate surrogate(cache, WithLoss(loss));
    for (const Pose& pose : {Pose{0.0, 0.0, 0.0}, Pose{3.0, -2.0, 359.9}, Pose{1.0, 1.0, 180.0}}) {
      const FieldGradient g = surrogate.Gradient(pose);
      ASSERT_TRUE(Finite(g));
      EXPECT_NEAR(g.gradient.d_dx, 0.0, 1e-12);
      EXPECT_NEAR(g.gradient.d_dy, 0.0, 1e-12);
      EXPECT_NEAR(g.gradient.d_dtheta, 0.0, 1e-12);
      EXPECT_NEAR(g.phi, 0.42, 1e-12);
      EXPECT_EQ(g.confidence, Confidence::kHigh);
    }
  }
}

TEST(LocalSurrogate, AllSamplesAtOnePoseGiveAFiniteLowConfidenceAnswer) {
  const FormulaField field("plane", [](const Pose& q) { return 0.1 * q.x_m; },
                            [](const Pose&) { return PoseGradient{0.1, 0.0, 0.0}; });
  for (RobustLoss loss : {RobustLoss::kNone, RobustLoss::kHuber, RobustLoss::kCauchy}) {
    CachedField cache(field, 6);
    const Pose p{0.5, 0.5, 90.0};
    for (int i = 0; i < 30; ++i) cache.Insert(p, 0.05);
    LocalSurrogateOptions options = WithLoss(loss);
    options.radius_m = 1e-9;  // the stencil collapses onto the stored pose
    const LocalSurrogate surrogate(cache, options);
    const FieldGradient g = surrogate.Gradient(p);
    EXPECT_TRUE(Finite(g));
    EXPECT_EQ(g.confidence, Confidence::kLow);
    EXPECT_NEAR(g.phi, 0.05, 1e-12);
    const FieldValue v = surrogate.Value(p);
    EXPECT_TRUE(std::isfinite(v.phi));
    EXPECT_EQ(v.confidence, Confidence::kLow);
  }
}

TEST(LocalSurrogate, SamplesOnALineAreIllConditionedButKeepTheirSlope) {
  const FormulaField field("plane", [](const Pose& q) { return 0.3 + 0.1 * q.x_m; },
                            [](const Pose&) { return PoseGradient{0.1, 0.0, 0.0}; });
  CachedField cache(field, 7);
  const Pose p{0.5, 0.5, 90.0};
  for (int i = -15; i <= 15; ++i) {
    const Pose q{p.x_m + 0.002 * i, p.y_m, p.theta_deg};
    cache.Insert(q, field.Value(q).phi);
  }
  const LocalSurrogate surrogate(cache, LocalSurrogateOptions{});  // 20 neighbours: no stencil
  const FieldGradient g = surrogate.Gradient(p);
  ASSERT_TRUE(Finite(g));
  EXPECT_EQ(g.cost.evaluations, 0u);
  EXPECT_EQ(g.confidence, Confidence::kLow);
  EXPECT_NEAR(g.gradient.d_dx, 0.1, 1e-9);
  EXPECT_NEAR(g.gradient.d_dy, 0.0, 1e-9);
  EXPECT_NEAR(g.gradient.d_dtheta, 0.0, 1e-9);
}

TEST(LocalSurrogate, NonFinitePoseGivesAFiniteAnswer) {
  const FormulaField field("quadratic", QuadValue, QuadGradient);
  CachedField cache(field, 8);
  const LocalSurrogate surrogate(cache, LocalSurrogateOptions{});
  const FieldGradient g = surrogate.Gradient(Pose{NAN, 0.0, 0.0});
  EXPECT_TRUE(Finite(g));
  EXPECT_EQ(g.confidence, Confidence::kLow);
}

TEST(LocalSurrogate, ConcurrentQueriesAgreeWithSerialOnes) {
  const FormulaField field("quadratic", QuadValue, QuadGradient);
  CachedField cache(field, 9);
  const LocalSurrogate surrogate(cache, WithLoss(RobustLoss::kCauchy));
  std::vector<Pose> poses;
  for (int i = 0; i < 64; ++i) poses.push_back(Pose{0.05 * i, -0.03 * i, 5.0 + 8.0 * (i % 20) - 80.0});
  std::vector<PoseGradient> results(poses.size());
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (std::size_t i = static_cast<std::size_t>(t); i < poses.size(); i += 4) {
        results[i] = surrogate.Gradient(poses[i]).gradient;
      }
    });
  }
  for (auto& thread : threads) thread.join();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const PoseGradient exact = QuadGradient(poses[i]);
    EXPECT_LE(GradientDistance(results[i], exact), 1e-6 * GradientNorm(exact)) << "pose " << i;
  }
}

// Samples of `field` (value and gradient) at `poses`.
std::vector<CachedSample> WithGradients(const FieldSource& field, const std::vector<Pose>& poses) {
  std::vector<CachedSample> samples;
  for (const Pose& pose : poses) {
    const FieldGradient g = field.Gradient(pose);
    samples.emplace_back(pose, g.phi, g.gradient);
  }
  return samples;
}

// Four poses around p, not in one plane of (x, y, θ / kPoseMetricDegreesPerMetre).
std::vector<Pose> Tetrahedron(const Pose& p, double h) {
  return {{p.x_m + h, p.y_m, p.theta_deg},
          {p.x_m - 0.5 * h, p.y_m + 0.8 * h, p.theta_deg - 30.0 * h},
          {p.x_m - 0.4 * h, p.y_m - 0.7 * h, p.theta_deg + 50.0 * h},
          {p.x_m + 0.1 * h, p.y_m + 0.2 * h, p.theta_deg + 90.0 * h}};
}

TEST(LocalSurrogate, FourGradientSamplesReproduceAQuadraticExactly) {
  const FormulaField field("quadratic", QuadValue, QuadGradient);
  for (const Pose& p : {Pose{1.0, 2.0, 40.0}, Pose{0.3, -0.5, 359.5}, Pose{-1.2, 0.7, 2.0}}) {
    SCOPED_TRACE(testing::Message() << "pose (" << p.x_m << ", " << p.y_m << ", " << p.theta_deg << ")");
    for (RobustLoss loss : {RobustLoss::kNone, RobustLoss::kHuber, RobustLoss::kCauchy}) {
      const LocalQuadraticFit fit = FitLocalQuadratic(WithGradients(field, Tetrahedron(p, 0.02)), p, WithLoss(loss));
      EXPECT_EQ(fit.samples, 4u);
      EXPECT_EQ(fit.equations, 16u);  // 4 × (value + 3 gradient components) for 10 terms
      EXPECT_EQ(fit.confidence, Confidence::kHigh);
      const PoseGradient exact = QuadGradient(p);
      EXPECT_LE(GradientDistance(fit.gradient, exact), 1e-6 * GradientNorm(exact));
      EXPECT_NEAR(fit.phi, QuadValue(p), 1e-9);
    }
  }
}

TEST(LocalSurrogate, GradientSamplesNeedFewerSamplesThanValues) {
  // Six samples: 6 value equations cannot determine the quadratic's 10 terms
  // (ill-conditioned: kLow, and the gradient is off); with gradients they
  // give 24 equations and reproduce it.
  const FormulaField field("quadratic", QuadValue, QuadGradient);
  const Pose p{0.4, 0.6, 120.0};
  std::vector<Pose> poses = Tetrahedron(p, 0.02);
  poses.push_back({p.x_m, p.y_m - 0.015, p.theta_deg + 1.0});
  poses.push_back({p.x_m - 0.01, p.y_m + 0.01, p.theta_deg - 1.5});
  std::vector<CachedSample> values = WithGradients(field, poses);
  for (CachedSample& s : values) s.has_gradient = false;
  const LocalQuadraticFit without = FitLocalQuadratic(values, p, LocalSurrogateOptions{});
  const LocalQuadraticFit with = FitLocalQuadratic(WithGradients(field, poses), p, LocalSurrogateOptions{});
  const PoseGradient exact = QuadGradient(p);
  EXPECT_EQ(without.equations, 6u);
  EXPECT_EQ(without.confidence, Confidence::kLow);
  EXPECT_EQ(with.equations, 24u);
  EXPECT_EQ(with.confidence, Confidence::kHigh);
  EXPECT_LE(GradientDistance(with.gradient, exact), 1e-6 * GradientNorm(exact));
  EXPECT_GT(GradientDistance(without.gradient, exact), 1e3 * GradientDistance(with.gradient, exact));
}

TEST(LocalSurrogate, GradientOfASmoothFieldWithinItsTaylorBound) {
  // Φ = A sin(k·x) + B cos(k·y) + C sin(m·θ): its third derivatives (per
  // metre of the local coordinates, θ through kPoseMetricDegreesPerMetre)
  // are bounded by M3 = A k³ + B k³ + C (m · 100 · π / 180)³. On samples
  // within r of the query the quadratic's data misfit is the Taylor
  // remainder: at most M3 r³ / 6 in value and M3 r² / 2 in gradient; a
  // least-squares fit on a well-spread neighbourhood passes that to its
  // gradient at the centre at most doubled, so |Δ∇Φ| ≤ M3 r² (the
  // remainder's value misfit, weighted into the gradient by 1/r, adds
  // M3 r² / 6 · 2 at most and is within the same bound's slack).
  constexpr double A = 0.1, B = 0.08, C = 0.05, k = 3.0, m = 2.0;
  constexpr double kThetaPerMetre = kPoseMetricDegreesPerMetre * kPi / 180.0;  // radians of θ per metre of u
  const FormulaField field(
      "smooth",
      [](const Pose& q) {
        return A * std::sin(k * q.x_m) + B * std::cos(k * q.y_m) + C * std::sin(m * q.theta_deg * kPi / 180.0);
      },
      [](const Pose& q) {
        return PoseGradient{A * k * std::cos(k * q.x_m), -B * k * std::sin(k * q.y_m),
                            C * m * (kPi / 180.0) * std::cos(m * q.theta_deg * kPi / 180.0)};
      });
  const double m3 = A * k * k * k + B * k * k * k + C * std::pow(m * kThetaPerMetre, 3.0);
  const double r = 0.05;
  LocalSurrogateOptions options;
  options.radius_m = r;
  options.loss = RobustLoss::kNone;
  for (const Pose& p : {Pose{0.2, 0.3, 10.0}, Pose{1.1, -0.4, 200.0}, Pose{-0.7, 0.9, 300.0}}) {
    std::vector<Pose> poses = Tetrahedron(p, 0.6 * r);
    for (const Pose& q : Tetrahedron(p, -0.7 * r)) poses.push_back(q);
    const LocalQuadraticFit fit = FitLocalQuadratic(WithGradients(field, poses), p, options);
    ASSERT_EQ(fit.samples, 8u);
    const PoseGradient exact = field.Gradient(p).gradient;
    EXPECT_LE(GradientDistance(fit.gradient, exact), m3 * r * r) << p.x_m;
  }
}

TEST(LocalSurrogateOptions, ValidateRejectsBadSettings) {
  EXPECT_NO_THROW(LocalSurrogateOptions{}.Validate("test"));
  auto rejects = [](const LocalSurrogateOptions& options) {
    try {
      options.Validate("local options");
    } catch (const InputError& error) {
      return std::string(error.what()).rfind("local options:", 0) == 0;
    }
    return false;
  };
  LocalSurrogateOptions options;
  options.neighbours = 9;
  EXPECT_TRUE(rejects(options));
  options.neighbours = 10;
  EXPECT_NO_THROW(options.Validate("test"));
  options.neighbours_with_gradients = 3;
  EXPECT_TRUE(rejects(options));
  options.neighbours_with_gradients = 4;
  EXPECT_NO_THROW(options.Validate("test"));
  for (double radius : {0.0, -0.01, static_cast<double>(NAN), static_cast<double>(INFINITY)}) {
    options = LocalSurrogateOptions{};
    options.radius_m = radius;
    EXPECT_TRUE(rejects(options)) << "radius " << radius;
  }
  for (double scale : {0.0, -1.0, static_cast<double>(NAN)}) {
    options = LocalSurrogateOptions{};
    options.loss_scale = scale;
    EXPECT_TRUE(rejects(options)) << "loss_scale " << scale;
  }
  const FormulaField field("constant", [](const Pose&) { return 0.0; }, [](const Pose&) { return PoseGradient{}; });
  CachedField cache(field, 10);
  options = LocalSurrogateOptions{};
  options.neighbours = 3;
  EXPECT_THROW(LocalSurrogate(cache, options), InputError);
}

}  // namespace
}  // namespace gf
