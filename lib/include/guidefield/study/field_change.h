// guidefield — how much Φ changes when the scene is modelled more coarsely
// (a simplified mesh), measured at seeded poses, and what it saves.
#pragma once

#include <cstddef>
#include <vector>

#include "guidefield/core/pose.h"
#include "guidefield/field/field.h"

namespace gf {

struct FieldChange {
  std::size_t poses = 0;
  // |Φ_changed − Φ_original| over the poses (radians² for Eq. 2).
  double max_abs_phi_change = 0.0;
  double mean_abs_phi_change = 0.0;
  double p95_abs_phi_change = 0.0;
  // The same for Φ_c of the nearest camera's texture.
  double max_abs_phi_nearest_change = 0.0;
  // Poses whose argmin texture is another one.
  std::size_t texture_changes = 0;
  // Median wall time of one evaluation on each, seconds (measured
  // alternately, pose by pose, on the caller's thread settings).
  double median_seconds_original = 0.0;
  double median_seconds_changed = 0.0;
};

// Evaluates both fields at every pose (same view settings expected) and
// compares them. `repeats` evaluations per pose and field are timed; the
// first value is the one compared.
FieldChange MeasureFieldChange(const FieldEvaluator& original, const FieldEvaluator& changed,
                               const std::vector<Pose>& poses, int repeats = 3);

}  // namespace gf
