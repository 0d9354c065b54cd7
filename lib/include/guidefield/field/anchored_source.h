// guidefield — a fast source made exact to first order at one pose.
//
// A planner queries Φ and ∇Φ hundreds of times a step, so it needs a fast
// source such as surrogate G (GlobalSurrogate: 0.26 µs, but its gradient is
// 63 % off on the reference scene, docs/gradients.md); it is judged on the
// ray-cast field, whose exact gradient (AnalyticField) costs one cast
// (~1.3 ms at 160 × 120). AnchoredSource joins the two as first-order model
// management does (Alexandrov, Dennis, Lewis & Torczon 1998, "A trust-region
// framework for managing the use of approximation models in optimization"):
// given the exact answer at an anchor pose a,
//
//   Φ̂(s) = B(s) + δ + w(s)·⟨Δg, s − a⟩
//   δ = Φ(a) − B(a),   Δg = ∇Φ(a) − ∇B(a),
//   w(s) = (1 − d²/r²)² for d < r, 0 beyond,
//
// with B the base source, d the pose-metric distance |s − a| (θ wrapped, in
// metres through kPoseMetricDegreesPerMetre) and r the radius. So Φ̂(a) =
// Φ(a) and ∇Φ̂(a) = ∇Φ(a) exactly; within r the base's slope is corrected
// by what it gets wrong at a, fading smoothly (w and ∇w are continuous) to
// the base's own shape, shifted by δ, beyond r — the exact slope at a says
// little about Φ further than a base cell away.
//
// Immutable once made, so const and thread-safe like every source; a
// planner makes one per step (cheap: one base gradient).
#pragma once

#include <string>

#include "guidefield/field/field_source.h"

namespace gf {

class AnchoredSource final : public FieldSource {
 public:
  // `base` must outlive this source. `exact_at_anchor` is the exact answer at
  // `anchor` (e.g. AnalyticField::Gradient(anchor)); `radius_m` the
  // pose-metric radius of the correction, in (0, 1.8) m (below half a turn
  // at kPoseMetricDegreesPerMetre, so that the heading's wrap lies outside). Throws InputError for
  // a non-finite anchor or answer, or a bad radius.
  AnchoredSource(const FieldSource& base, const Pose& anchor, const FieldGradient& exact_at_anchor, double radius_m);
  std::string Name() const override;  // the base's name + "+anchored"
  // The base's cost and confidence (the anchor's own evaluation is not
  // counted again: AnchorCost says what it cost).
  FieldValue Value(const Pose& pose) const override;
  FieldGradient Gradient(const Pose& pose) const override;
  const Pose& Anchor() const { return anchor_; }
  const FieldCost& AnchorCost() const { return anchor_cost_; }

 private:
  // w(s) and ∂w/∂(x, y, θ) at the offset (dx, dy, dθ) from the anchor.
  double Weight(const double offset[3], double d_weight[3]) const;
  void Offset(const Pose& pose, double offset[3]) const;
  // δ + w·⟨Δg, s − a⟩ at `pose`, and its slope.
  double Correction(const Pose& pose, double slope[3]) const;

  const FieldSource& base_;
  Pose anchor_;
  double offset_phi_ = 0.0;    // δ
  double slope_fix_[3] = {};   // Δg: per metre, per metre, per degree
  double radius_m_ = 0.0;
  FieldCost anchor_cost_;
};

}  // namespace gf
