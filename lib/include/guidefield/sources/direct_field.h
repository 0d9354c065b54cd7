// guidefield — field sources that compute Φ from its definition.
#pragma once

#include <functional>
#include <string>
#include <utility>

#include "guidefield/field/field.h"
#include "guidefield/field/field_source.h"
#include "guidefield/sources/finite_difference.h"

namespace gf {

// Φ by ray casting on every call (Eq. 3 through FieldEvaluator). Its
// gradient is the central difference with kDefaultStepM / kDefaultStepDeg
// (six evaluations): the method "direct-fd".
class DirectField final : public FieldSource {
 public:
  // `field` must outlive this source.
  explicit DirectField(const FieldEvaluator& field) : field_(field) {}
  std::string Name() const override { return "direct"; }
  FieldValue Value(const Pose& pose) const override;
  FieldGradient Gradient(const Pose& pose) const override;
  const FieldEvaluator& Evaluator() const { return field_; }

 private:
  const FieldEvaluator& field_;
};

// A field given by formulas: for tests, and for trying planners on fields
// whose gradient is known. Each Value counts as one evaluation.
class FormulaField final : public FieldSource {
 public:
  using ValueFunction = std::function<double(const Pose&)>;
  using GradientFunction = std::function<PoseGradient(const Pose&)>;
  FormulaField(std::string name, ValueFunction value, GradientFunction gradient)
      : name_(std::move(name)), value_(std::move(value)), gradient_(std::move(gradient)) {}
  std::string Name() const override { return name_; }
  FieldValue Value(const Pose& pose) const override;
  FieldGradient Gradient(const Pose& pose) const override;

 private:
  std::string name_;
  ValueFunction value_;
  GradientFunction gradient_;
};

}  // namespace gf
