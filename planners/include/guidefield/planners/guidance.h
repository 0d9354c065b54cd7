// guidefield — greedy guidance, the paper's Eq. 4–5 (Sect. 3.4):
//   v_guide  = −∇Φ                                         (Eq. 4)
//   v_output = v_input + g(Φ) · G · v_guide                 (Eq. 5)
// with g(Φ) = α·|Φ| and G = diag(G_x, G_y, G_θ); the state is (x, y, θ) in
// metres and degrees, velocities in m/s and °/s, ∇Φ per metre and per
// degree. The paper's constants (Sect. 4.2) are α = 4.8×10³, G = diag(1, 1, 25)
// with no cap (GuidanceOptions::Paper()); the defaults keep its α and G and
// cap the correction at perceptual limits, so that no step throws the
// visitor (docs/guidance.md, "Stable by default").
#pragma once

#include <string>
#include <vector>

#include "guidefield/planners/planner.h"

namespace gf {

struct GuidanceOptions {
  double alpha = 4.8e3;   // g(Φ) = alpha·|Φ|
  double gain_x = 1.0;    // G = diag(gain_x, gain_y, gain_theta)
  double gain_y = 1.0;
  double gain_theta = 25.0;
  // Cap on the correction: its translation is at most max_correction_mps and
  // its rotation at most max_correction_dps (each scaled down as a whole
  // vector); ≤ 0 = no cap. The defaults are perceptual limits from the
  // redirected-walking literature: Steinicke et al. (IEEE TVCG 16(1), 2010)
  // found translation gains between 0.86 and 1.26 go unnoticed, so a
  // correction of 0.2 m/s stays within 14 % of a 1.4 m/s walk; and 15 °/s,
  // the low end of the rotation the issue asks for (~15–30 °/s), for turning.
  double max_correction_mps = kPerceptualCapMps;
  double max_correction_dps = kPerceptualCapDps;
  // The paper's constants exactly: α = 4.8×10³, G = diag(1, 1, 25), no cap.
  static GuidanceOptions Paper();
  // Throws InputError naming `context` for a non-finite value or a negative gain.
  void Validate(const std::string& context) const;
  // Reads {"alpha": ..., "gain_x": ..., "gain_y": ..., "gain_theta": ...,
  // "max_correction_mps": ..., "max_correction_dps": ...} (any subset;
  // unknown keys are errors) over the defaults.
  static GuidanceOptions LoadJson(const std::string& path);
};

// The α for which the median over `poses` of the translation of g(Φ)·G·v_guide
// (before any cap) is `typical_correction_mps`: α = typical / median(|Φ|·
// |(G_x ∂Φ/∂x, G_y ∂Φ/∂y)|). A gain scaled to the field, so that the same
// default suits a scene whose Φ is near 0 on the cameras (omnidirectional)
// and one where it never is (pinhole: pixels outside every photo count
// C_invisible). The median is over the poses where that correction is not
// 0: a pose whose view sees nothing, or a flat stretch, says nothing about
// the field's scale, and where more than half are such (an object scanned
// from one side, seen from the other) they would make the median 0. Returns
// `options.alpha` if the correction is 0 at every pose (a flat field). If
// `sloped_poses` is given it receives the number of poses the median was
// taken over. Throws InputError for no poses or a typical correction that is
// not > 0.
double FieldScaledAlpha(const FieldSource& field, const std::vector<Pose>& poses, const GuidanceOptions& options,
                        double typical_correction_mps, std::size_t* sloped_poses = nullptr);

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
