// guidefield — surrogate L: a quadratic in (x, y, θ) fitted with Ceres to
// the cached samples around the query, with a robust loss so that a
// visibility jump inside the neighbourhood does not wreck the fit. Its
// gradient is the fit's linear term at the query.
#pragma once

#include <cstddef>
#include <string>

#include "guidefield/field/field_source.h"
#include "guidefield/sources/cache.h"

namespace gf {

enum class RobustLoss { kNone, kHuber, kCauchy };

struct LocalSurrogateOptions {
  std::size_t neighbours = 20;   // k nearest cached samples used in the fit (≥ 10: the quadratic has 10 terms)
  double radius_m = 0.06;        // neighbourhood in the cache's embedding, metres (0.06 m ≙ 6°)
  // Where fewer than `neighbours` samples lie within radius_m, a stencil of
  // poses at radius_m/2 is evaluated on demand (through the cache).
  RobustLoss loss = RobustLoss::kHuber;
  double loss_scale = 0.002;     // residual scale of the robust loss, units of Φ
  void Validate(const std::string& context) const;
};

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
