// guidefield — surrogate L: a quadratic in (x, y, θ) fitted with Ceres to
// the cached samples around the query, with a robust loss so that a
// visibility jump inside the neighbourhood does not wreck the fit. Its
// gradient is the fit's linear term at the query. Samples that carry a
// gradient (CachedSample::has_gradient) add three gradient equations each.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "guidefield/field/field_source.h"
#include "guidefield/sources/cache.h"

namespace gf {

enum class RobustLoss { kNone, kHuber, kCauchy };

struct LocalSurrogateOptions {
  std::size_t neighbours = 20;   // k nearest cached samples used in the fit (≥ 10: the quadratic has 10 terms)
  // When the nearest samples carry gradients, each gives four equations
  // (value and three gradient components): 4 not in one plane determine the
  // 10 terms (3 give 12 equations, but the curvature across their plane is
  // left open). If the nearest neighbours_with_gradients (≥ 4) of the gathered
  // samples all carry gradients, only they are fitted (the extra equations
  // give the robust loss something to reject with), and a neighbourhood
  // holding that many gradient samples within radius_m is not thin (no
  // stencil is evaluated although fewer than `neighbours` lie there).
  std::size_t neighbours_with_gradients = 6;
  double radius_m = 0.06;        // neighbourhood in the cache's embedding, metres (0.06 m ≙ 6°)
  // Where fewer than `neighbours` samples lie within radius_m, a stencil of
  // poses at radius_m/2 is evaluated on demand (through the cache).
  RobustLoss loss = RobustLoss::kHuber;
  double loss_scale = 0.002;     // residual scale of the robust loss, units of Φ
  // Throws InputError naming `context` for neighbours < 10,
  // neighbours_with_gradients < 4, either above 100000, a non-positive or
  // non-finite radius_m or loss_scale, or an unknown loss.
  void Validate(const std::string& context) const;
};

// The robust quadratic fit on its own, around `at` to the given samples
// (those beyond options.radius_m of `at` or with a non-finite φ are ignored;
// no stencil is evaluated): what LocalSurrogate does after gathering, for
// samples gathered elsewhere. phi and gradient are those of the quadratic at
// `at`; confidence kLow if there are no usable samples (then a zero
// gradient), the fit is ill-conditioned, or the robust loss down-weighted
// more than a quarter of the samples. `equations` counts the residuals used
// (1 per sample, 4 per sample with a gradient).
struct LocalQuadraticFit {
  double phi = 0.0;
  PoseGradient gradient;
  Confidence confidence = Confidence::kLow;
  double error_estimate = 0.0;
  std::size_t samples = 0;
  std::size_t equations = 0;
};
LocalQuadraticFit FitLocalQuadratic(const std::vector<CachedSample>& samples, const Pose& at,
                                    const LocalSurrogateOptions& options);

class LocalSurrogate final : public FieldSource {
 public:
  // `cache` must outlive this source; the surrogate inserts the stencil
  // samples it evaluates.
  LocalSurrogate(const CachedField& cache, const LocalSurrogateOptions& options);
  std::string Name() const override { return "local"; }
  // The fitted quadratic's value at the pose.
  FieldValue Value(const Pose& pose) const override;
  // Confidence kLow when the robust fit down-weighted a large share of the
  // samples (a jump in the neighbourhood) or the fit is ill-conditioned.
  FieldGradient Gradient(const Pose& pose) const override;

 private:
  const CachedField& cache_;
  LocalSurrogateOptions options_;
};

}  // namespace gf
