// guidefield — gradients of Φ by finite differences over any value source.
#pragma once

#include <functional>
#include <string>

#include "guidefield/field/field_source.h"

namespace gf {

// The default finite-difference steps, used wherever a central difference
// is taken without other instructions (direct and cached sources).
inline constexpr double kDefaultStepM = 0.02;    // metres
inline constexpr double kDefaultStepDeg = 2.0;   // degrees


enum class FdScheme {
  kForward,  // (Φ(p + h) − Φ(p)) / h: 4 evaluations, error O(h)
  kCentral,  // (Φ(p + h) − Φ(p − h)) / 2h: 6 evaluations, error O(h²)
  kRidders,  // central differences at shrinking h, extrapolated (Ridders
             // 1982, as in Numerical Recipes §5.7); returns its own error
             // estimate; error O(h^{2m}) on smooth fields
};
const char* FdSchemeName(FdScheme scheme);

struct FdOptions {
  FdScheme scheme = FdScheme::kCentral;
  double step_m = kDefaultStepM;      // h for x and y, metres (Ridders: the first, largest step)
  double step_deg = kDefaultStepDeg;  // h for θ, degrees
  int ridders_levels = 5;             // Ridders: steps tried, each 1/1.4 of the last
  // Confidence is kLow when the error estimate exceeds this share of the
  // gradient's norm (Ridders only; other schemes have no estimate).
  double low_confidence_ratio = 0.1;
  // Throws InputError naming `context` for non-positive steps or levels < 2.
  void Validate(const std::string& context) const;
};

// `pose` moved by `step` along axis 0 (x, metres), 1 (y, metres) or 2 (θ,
// degrees, wrapped to [0, 360)).
Pose ShiftedPose(const Pose& pose, int axis, double step);
// Component `axis` of a gradient (0: d_dx, 1: d_dy, 2: d_dtheta).
double& GradientComponent(PoseGradient& g, int axis);
double GradientComponent(const PoseGradient& g, int axis);

// Ridders' method (Numerical Recipes §5.7, dfridr) for one derivative: a
// Neville tableau of `central(h)` (a central difference at step h) at steps
// shrinking by 1.4 from `first_step` over `levels` levels, extrapolated to
// h → 0; stops when the error grows (the field's jumps start to dominate).
// Returns the derivative; `*error` (if not null) receives its own error
// estimate (same units; 0 if the tableau never produced one).
double RiddersDerivative(const std::function<double(double)>& central, double first_step, int levels,
                         double* error);

class FiniteDifference final : public FieldSource {
 public:
  // `values` (direct or cached) must outlive this source.
  FiniteDifference(const FieldSource& values, const FdOptions& options);
  std::string Name() const override;
  FieldValue Value(const Pose& pose) const override { return values_.Value(pose); }
  FieldGradient Gradient(const Pose& pose) const override;

 private:
  const FieldSource& values_;
  FdOptions options_;
};

}  // namespace gf
