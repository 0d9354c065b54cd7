// guidefield — Φ and its exact gradient from one cast per call: the method
// "analytic" (FieldEvaluator::EvaluateWithGradient; docs/method.md, "The
// gradient of Φ").
#pragma once

#include <string>

#include "guidefield/field/field.h"
#include "guidefield/field/field_source.h"
#include "guidefield/sources/direct_field.h"

namespace gf {

// Within this share of Φ the runner-up texture is taken to be at a switch:
// Φ = min_c Φ_c has a kink there, and the gradient returned is the argmin's
// side (Confidence::kLow says so).
inline constexpr double kTextureSwitchRelativeMargin = 1e-3;

class AnalyticField final : public FieldSource {
 public:
  // `field` must outlive this source.
  explicit AnalyticField(const FieldEvaluator& field) : field_(field), values_(field) {}
  std::string Name() const override { return "analytic"; }
  // Φ by ray casting (one evaluation, Confidence::kExact): DirectField's.
  FieldValue Value(const Pose& pose) const override { return values_.Value(pose); }
  // Φ and ∇Φ of the argmin texture from the same cast (one evaluation).
  // Confidence kHigh, or kLow at a texture switch (see above); no error
  // estimate of its own (error_estimate 0): docs/gradients.md measures it.
  FieldGradient Gradient(const Pose& pose) const override;
  const FieldEvaluator& Evaluator() const { return field_; }

 private:
  const FieldEvaluator& field_;
  DirectField values_;
};

}  // namespace gf
