#include "guidefield/field/anchored_source.h"

#include <cmath>

#include "guidefield/core/error.h"

namespace gf {

namespace {
// ∂d²/∂offset_c / (2·offset_c): the pose metric's weight per component.
constexpr double kMetric[3] = {1.0, 1.0, 1.0 / (kPoseMetricDegreesPerMetre * kPoseMetricDegreesPerMetre)};
}  // namespace

AnchoredSource::AnchoredSource(const FieldSource& base, const Pose& anchor, const FieldGradient& exact_at_anchor,
                               double radius_m)
    : base_(base), anchor_(anchor), radius_m_(radius_m), anchor_cost_(exact_at_anchor.cost) {
  const double given[] = {anchor.x_m, anchor.y_m, anchor.theta_deg, exact_at_anchor.phi,
                          exact_at_anchor.gradient.d_dx, exact_at_anchor.gradient.d_dy,
                          exact_at_anchor.gradient.d_dtheta};
  for (double v : given) {
    if (!std::isfinite(v)) throw InputError("anchored source: the anchor pose and its exact answer must be finite");
  }
  // Below half a turn in the pose metric, so that the heading's wrap (180°
  // from the anchor) lies outside the correction and w stays smooth.
  if (!std::isfinite(radius_m) || radius_m <= 0.0 || radius_m >= 180.0 / kPoseMetricDegreesPerMetre) {
    throw InputError("anchored source: the radius must be a number in (0, 1.8) m");
  }
  anchor_.theta_deg = WrapDegrees(anchor_.theta_deg);
  const FieldGradient b = base_.Gradient(anchor_);
  offset_phi_ = exact_at_anchor.phi - b.phi;
  slope_fix_[0] = exact_at_anchor.gradient.d_dx - b.gradient.d_dx;
  slope_fix_[1] = exact_at_anchor.gradient.d_dy - b.gradient.d_dy;
  slope_fix_[2] = exact_at_anchor.gradient.d_dtheta - b.gradient.d_dtheta;
}

std::string AnchoredSource::Name() const { return base_.Name() + "+anchored"; }

void AnchoredSource::Offset(const Pose& pose, double offset[3]) const {
  offset[0] = pose.x_m - anchor_.x_m;
  offset[1] = pose.y_m - anchor_.y_m;
  offset[2] = AngleDifferenceDegrees(pose.theta_deg, anchor_.theta_deg);
}

double AnchoredSource::Weight(const double offset[3], double d_weight[3]) const {
  double d2 = 0.0;
  for (int c = 0; c < 3; ++c) d2 += kMetric[c] * offset[c] * offset[c];
  const double r2 = radius_m_ * radius_m_;
  if (d2 >= r2) {
    d_weight[0] = d_weight[1] = d_weight[2] = 0.0;
    return 0.0;
  }
  const double q = 1.0 - d2 / r2;
  // w = q², ∂w/∂o_c = 2q·(−2·m_c·o_c / r²).
  for (int c = 0; c < 3; ++c) d_weight[c] = -4.0 * q * kMetric[c] * offset[c] / r2;
  return q * q;
}

double AnchoredSource::Correction(const Pose& pose, double slope[3]) const {
  double offset[3], d_weight[3];
  Offset(pose, offset);
  const double w = Weight(offset, d_weight);
  double along = 0.0;
  for (int c = 0; c < 3; ++c) along += slope_fix_[c] * offset[c];
  for (int c = 0; c < 3; ++c) slope[c] = w * slope_fix_[c] + along * d_weight[c];
  return offset_phi_ + w * along;
}

FieldValue AnchoredSource::Value(const Pose& pose) const {
  FieldValue v = base_.Value(pose);
  double slope[3];
  v.phi += Correction(pose, slope);
  return v;
}

FieldGradient AnchoredSource::Gradient(const Pose& pose) const {
  FieldGradient g = base_.Gradient(pose);
  double slope[3];
  g.phi += Correction(pose, slope);
  g.gradient.d_dx += slope[0];
  g.gradient.d_dy += slope[1];
  g.gradient.d_dtheta += slope[2];
  return g;
}

}  // namespace gf
