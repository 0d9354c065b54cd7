#include "guidefield/sources/analytic_field.h"

namespace gf {

FieldGradient AnalyticField::Gradient(const Pose& pose) const {
  const FieldSample sample = field_.EvaluateWithGradient(pose);
  FieldGradient gradient;
  gradient.phi = sample.phi;
  gradient.gradient = sample.gradient;
  gradient.cost.evaluations = 1;
  const bool at_switch = sample.runner_up_phi - sample.phi <= kTextureSwitchRelativeMargin * sample.phi;
  gradient.confidence = at_switch && sample.per_texture.size() > 1 ? Confidence::kLow : Confidence::kHigh;
  return gradient;
}

}  // namespace gf
