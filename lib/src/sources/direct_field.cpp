#include "guidefield/sources/direct_field.h"

#include "guidefield/sources/finite_difference.h"

namespace gf {

FieldValue DirectField::Value(const Pose& pose) const {
  FieldValue value;
  value.phi = field_.Evaluate(pose).phi;
  value.cost.evaluations = 1;
  value.confidence = Confidence::kExact;
  return value;
}

FieldGradient DirectField::Gradient(const Pose& pose) const {
  FdOptions options;
  options.scheme = FdScheme::kCentral;
  return FiniteDifference(*this, options).Gradient(pose);
}

FieldValue FormulaField::Value(const Pose& pose) const {
  FieldValue value;
  value.phi = value_(pose);
  value.cost.evaluations = 1;
  value.confidence = Confidence::kExact;
  return value;
}

FieldGradient FormulaField::Gradient(const Pose& pose) const {
  FieldGradient gradient;
  gradient.phi = value_(pose);
  gradient.gradient = gradient_(pose);
  gradient.cost.evaluations = 1;
  gradient.confidence = Confidence::kExact;
  return gradient;
}

}  // namespace gf
