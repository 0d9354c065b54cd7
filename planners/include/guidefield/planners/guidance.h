// guidefield — greedy guidance, the paper's Eq. 4–5 (Sect. 3.4):
//   v_guide  = −∇Φ                                         (Eq. 4)
//   v_output = v_input + g(Φ) · G · v_guide                 (Eq. 5)
// with g(Φ) = α·|Φ| and G = diag(G_x, G_y, G_θ); the state is (x, y, θ) in
// metres and degrees, velocities in m/s and °/s, ∇Φ per metre and per
// degree. Defaults are the paper's (Sect. 4.2): α = 4.8×10³, G = diag(1, 1, 25).
#pragma once

#include <string>

#include "guidefield/planners/planner.h"

namespace gf {

struct GuidanceOptions {
  double alpha = 4.8e3;   // g(Φ) = alpha·|Φ|
  double gain_x = 1.0;    // G = diag(gain_x, gain_y, gain_theta)
  double gain_y = 1.0;
  double gain_theta = 25.0;
  // Optional cap on the correction (off by default, as in the paper): its
  // translation is at most max_correction_mps and its rotation at most
  // max_correction_dps (each scaled down as a whole vector); ≤ 0 = no cap.
  double max_correction_mps = 0.0;
  double max_correction_dps = 0.0;
  // Throws InputError naming `context` for a non-finite value or a negative gain.
  void Validate(const std::string& context) const;
  // Reads {"alpha": ..., "gain_x": ..., "gain_y": ..., "gain_theta": ...,
  // "max_correction_mps": ..., "max_correction_dps": ...} (any subset;
  // unknown keys are errors) over the defaults.
  static GuidanceOptions LoadJson(const std::string& path);
};

class GreedyGuidance final : public Planner {
 public:
  // `field` (any gradient source) must outlive the planner.
  GreedyGuidance(const FieldSource& field, const GuidanceOptions& options = {});
  std::string Name() const override { return "greedy"; }
  PlannerOutput Step(const PlannerState& state, const Velocity& input) override;
  const GuidanceOptions& Options() const { return options_; }

 private:
  const FieldSource& field_;
  GuidanceOptions options_;
};

}  // namespace gf
