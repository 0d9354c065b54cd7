#include "guidefield/sources/finite_difference.h"

#include <algorithm>
#include <cmath>

#include "guidefield/core/error.h"

namespace gf {
namespace {

// Weight that makes a per-degree component commensurable with per-metre
// ones in a norm (field_source.h): ∂Φ/∂θ per degree × degrees per metre.
double AxisScale(int axis) { return axis == 2 ? kPoseMetricDegreesPerMetre : 1.0; }

}  // namespace

Pose ShiftedPose(const Pose& pose, int axis, double step) {
  Pose shifted = pose;
  if (axis == 0) shifted.x_m += step;
  if (axis == 1) shifted.y_m += step;
  if (axis == 2) shifted.theta_deg = WrapDegrees(pose.theta_deg + step);
  return shifted;
}

double& GradientComponent(PoseGradient& g, int axis) { return axis == 0 ? g.d_dx : axis == 1 ? g.d_dy : g.d_dtheta; }
double GradientComponent(const PoseGradient& g, int axis) {
  return axis == 0 ? g.d_dx : axis == 1 ? g.d_dy : g.d_dtheta;
}

double RiddersDerivative(const std::function<double(double)>& central, double first_step, int levels,
                         double* error_out) {
  constexpr double kShrink = 1.4, kShrink2 = kShrink * kShrink;
  constexpr int kMaxLevels = 20;
  levels = std::clamp(levels, 2, kMaxLevels);
  double tableau[kMaxLevels][kMaxLevels];
  double h = first_step;
  tableau[0][0] = central(h);
  double best = tableau[0][0];
  double error = INFINITY;
  for (int i = 1; i < levels; ++i) {
    h /= kShrink;
    tableau[0][i] = central(h);
    double factor = kShrink2;
    for (int j = 1; j <= i; ++j) {
      tableau[j][i] = (tableau[j - 1][i] * factor - tableau[j - 1][i - 1]) / (factor - 1.0);
      factor *= kShrink2;
      const double change = std::fmax(std::fabs(tableau[j][i] - tableau[j - 1][i]),
                                      std::fabs(tableau[j][i] - tableau[j - 1][i - 1]));
      if (change <= error) {
        error = change;
        best = tableau[j][i];
      }
    }
    if (std::fabs(tableau[i][i] - tableau[i - 1][i - 1]) >= 2.0 * error) break;
  }
  if (error_out) *error_out = std::isfinite(error) ? error : 0.0;
  return best;
}

const char* FdSchemeName(FdScheme scheme) {
  switch (scheme) {
    case FdScheme::kForward: return "forward";
    case FdScheme::kCentral: return "central";
    case FdScheme::kRidders: return "ridders";
  }
  return "unknown";
}

void FdOptions::Validate(const std::string& context) const {
  if (!(std::isfinite(step_m) && step_m > 0.0)) throw InputError(context + ": step_m must be a positive number of metres");
  if (!(std::isfinite(step_deg) && step_deg > 0.0)) {
    throw InputError(context + ": step_deg must be a positive number of degrees");
  }
  if (ridders_levels < 2 || ridders_levels > 20) throw InputError(context + ": ridders_levels must be in [2, 20]");
  if (!(std::isfinite(low_confidence_ratio) && low_confidence_ratio > 0.0)) {
    throw InputError(context + ": low_confidence_ratio must be positive");
  }
}

FiniteDifference::FiniteDifference(const FieldSource& values, const FdOptions& options)
    : values_(values), options_(options) {
  options_.Validate("finite differences");
}

std::string FiniteDifference::Name() const { return std::string(FdSchemeName(options_.scheme)) + "-fd/" + values_.Name(); }

FieldGradient FiniteDifference::Gradient(const Pose& pose) const {
  FieldGradient result;
  auto value = [&](const Pose& p) {
    const FieldValue v = values_.Value(p);
    result.cost += v.cost;
    return v.phi;
  };
  const double steps[3] = {options_.step_m, options_.step_m, options_.step_deg};
  result.phi = value(pose);
  result.confidence = Confidence::kHigh;
  if (options_.scheme == FdScheme::kForward) {
    for (int axis = 0; axis < 3; ++axis) {
      GradientComponent(result.gradient, axis) = (value(ShiftedPose(pose, axis, steps[axis])) - result.phi) / steps[axis];
    }
    return result;
  }
  auto central = [&](int axis, double h) {
    return (value(ShiftedPose(pose, axis, h)) - value(ShiftedPose(pose, axis, -h))) / (2.0 * h);
  };
  if (options_.scheme == FdScheme::kCentral) {
    for (int axis = 0; axis < 3; ++axis) GradientComponent(result.gradient, axis) = central(axis, steps[axis]);
    return result;
  }
  // Ridders' method, per axis (RiddersDerivative).
  double error_norm2 = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    double error = 0.0;
    GradientComponent(result.gradient, axis) =
        RiddersDerivative([&](double h) { return central(axis, h); }, steps[axis], options_.ridders_levels, &error);
    const double scaled = error * AxisScale(axis);
    error_norm2 += scaled * scaled;
  }
  result.error_estimate = std::sqrt(error_norm2);
  const double norm = PoseMetricNorm(result.gradient);
  if (result.error_estimate > options_.low_confidence_ratio * norm) result.confidence = Confidence::kLow;
  return result;
}

}  // namespace gf
