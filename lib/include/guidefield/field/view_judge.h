// guidefield — judging what the visitor sees, as distinct from steering.
//
// Planners steer by a FieldSource (field_source.h), which may be a fitted
// surrogate. A walk is judged by the view the visitor is actually shown:
// Φ_c of the texture the renderer picks at each pose (the paper's Sect. 4.1,
// "Texture Mapping"). FieldEvaluator (field.h) is the judge guidefield
// ships; simulations (planners/simulation.h) take this interface only.
#pragma once

#include "guidefield/core/pose.h"

namespace gf {

// Which texture the view is rendered with.
enum class TextureSelection {
  kBest,     // smallest Φ_c at the current pose: the with-guidance condition
  kNearest,  // the camera nearest the eye: the without-guidance condition
};

struct ViewScore {
  double phi = 0.0;      // Φ_c of the selected texture (the view's distortion, Eq. 3)
  int texture = -1;      // the selected texture (camera index)
  double phi_min = 0.0;  // Φ = min over textures, for reference
};

class ViewJudge {
 public:
  virtual ~ViewJudge() = default;
  // Thread-safe: walks are judged in parallel.
  virtual ViewScore JudgeView(const Pose& pose, TextureSelection selection) const = 0;
};

}  // namespace gf
