#include "guidefield/planners/guidance.h"

#include <algorithm>

#include <cmath>

#include "guidefield/core/error.h"
#include "internal/json_util.h"

namespace gf {

PlannerOutput NoGuidance::Step(const PlannerState& state, const Velocity& input) {
  PlannerOutput out;
  out.output = input;
  const FieldValue v = field_.Value(state.pose);
  out.phi = v.phi;
  out.confidence = v.confidence;
  out.cost = v.cost;
  return out;
}

void GuidanceOptions::Validate(const std::string& context) const {
  const double values[] = {alpha, gain_x, gain_y, gain_theta, max_correction_mps, max_correction_dps};
  for (double v : values) {
    if (!std::isfinite(v)) throw InputError(context + ": guidance constants must be finite numbers");
  }
  if (alpha < 0.0 || gain_x < 0.0 || gain_y < 0.0 || gain_theta < 0.0) {
    throw InputError(context + ": alpha and the gains must be >= 0");
  }
}

GuidanceOptions GuidanceOptions::LoadJson(const std::string& path) {
  const auto root = json_util::ParseFile(path);
  json_util::RequireOnlyKeys(root, {"alpha", "gain_x", "gain_y", "gain_theta", "max_correction_mps", "max_correction_dps"},
                             path);
  GuidanceOptions o;
  o.alpha = json_util::FiniteNumberOr(root, "alpha", o.alpha, path);
  o.gain_x = json_util::FiniteNumberOr(root, "gain_x", o.gain_x, path);
  o.gain_y = json_util::FiniteNumberOr(root, "gain_y", o.gain_y, path);
  o.gain_theta = json_util::FiniteNumberOr(root, "gain_theta", o.gain_theta, path);
  o.max_correction_mps = json_util::FiniteNumberOr(root, "max_correction_mps", o.max_correction_mps, path);
  o.max_correction_dps = json_util::FiniteNumberOr(root, "max_correction_dps", o.max_correction_dps, path);
  o.Validate(path);
  return o;
}

GuidanceOptions GuidanceOptions::Paper() {
  GuidanceOptions o;
  o.alpha = 4.8e3;
  o.gain_x = o.gain_y = 1.0;
  o.gain_theta = 25.0;
  o.max_correction_mps = 0.0;
  o.max_correction_dps = 0.0;
  return o;
}

double FieldScaledAlpha(const FieldSource& field, const std::vector<Pose>& poses, const GuidanceOptions& options,
                        double typical_correction_mps, std::size_t* sloped_poses) {
  if (poses.empty()) throw InputError("field-scaled alpha: no poses to sample the field at");
  if (!(typical_correction_mps > 0.0) || !std::isfinite(typical_correction_mps)) {
    throw InputError("field-scaled alpha: the typical correction must be a finite number > 0");
  }
  std::vector<double> strength;  // |Φ|·|G ∇Φ| per pose: the correction for α = 1
  strength.reserve(poses.size());
  for (const Pose& pose : poses) {
    const FieldGradient g = field.Gradient(pose);
    const double s = std::fabs(g.phi) * std::hypot(options.gain_x * g.gradient.d_dx, options.gain_y * g.gradient.d_dy);
    if (s > 0.0) strength.push_back(s);
  }
  if (sloped_poses) *sloped_poses = strength.size();
  if (strength.empty()) return options.alpha;
  std::sort(strength.begin(), strength.end());
  return typical_correction_mps / strength[strength.size() / 2];
}

GreedyGuidance::GreedyGuidance(const FieldSource& field, const GuidanceOptions& options)
    : field_(field), options_(options) {
  options_.Validate("guidance");
}

PlannerOutput GreedyGuidance::Step(const PlannerState& state, const Velocity& input) {
  const FieldGradient g = field_.Gradient(state.pose);
  PlannerOutput out;
  out.phi = g.phi;
  out.gradient = g.gradient;
  out.confidence = g.confidence;
  out.cost = g.cost;
  const double strength = options_.alpha * std::fabs(g.phi);  // g(Φ) = α|Φ|
  // g(Φ)·G·v_guide with v_guide = −∇Φ (Eq. 4–5).
  const CappedCorrection capped = CapCorrection(
      {-strength * options_.gain_x * g.gradient.d_dx, -strength * options_.gain_y * g.gradient.d_dy,
       -strength * options_.gain_theta * g.gradient.d_dtheta},
      options_.max_correction_mps, options_.max_correction_dps);
  const Velocity& correction = capped.correction;
  out.capped = capped.reached;
  out.correction = correction;
  out.output = {input.vx_mps + correction.vx_mps, input.vy_mps + correction.vy_mps,
                input.omega_dps + correction.omega_dps};
  return out;
}

}  // namespace gf
