// guidefield — the one interface planners see: Φ and its gradient at a pose.
//
// Eq. 4 steers the visitor along v_guide = −∇Φ. How ∇Φ is obtained is a
// trade of speed against accuracy, so every source also says what its
// answer cost and how far it can be trusted:
//   DirectField       ray casting on every call (field.h);
//   CachedField       every evaluated pose kept in a FLANN kd-tree (cache.h);
//   SampledGrid       the paper's 40 × 40 × 36 grid, trilinear (grid.h);
//   FiniteDifference  forward, central, Ridders over any value source;
//   LocalSurrogate    a robust quadratic fitted to nearby samples (Ceres);
//   GlobalSurrogate   a periodic cubic B-spline fitted to samples (Ceres).
// All methods are const and thread-safe.
#pragma once

#include <cstddef>
#include <string>

#include "guidefield/core/pose.h"

namespace gf {

// What an answer cost.
struct FieldCost {
  std::size_t evaluations = 0;  // ray-cast Φ evaluations spent on it
  std::size_t cache_hits = 0;   // stored values reused instead
  FieldCost& operator+=(const FieldCost& other) {
    evaluations += other.evaluations;
    cache_hits += other.cache_hits;
    return *this;
  }
};

// How far an answer can be trusted.
enum class Confidence {
  kExact,        // the definition itself (ray casting at the source's resolution)
  kHigh,         // an approximation within its stated accuracy
  kLow,          // an approximation whose own error estimate is large
                 // (e.g. a visibility jump inside the stencil)
  kOutsideData,  // a surrogate asked outside the region it was fitted to;
                 // the answer is clamped to the region's edge, not extrapolated
};
const char* ConfidenceName(Confidence confidence);

struct FieldValue {
  double phi = 0.0;
  FieldCost cost;
  Confidence confidence = Confidence::kExact;
};

struct FieldGradient {
  double phi = 0.0;        // Φ at the pose, as the source sees it
  PoseGradient gradient;   // ∂Φ/∂x, ∂Φ/∂y per metre, ∂Φ/∂θ per degree; always finite
  FieldCost cost;
  Confidence confidence = Confidence::kHigh;
  // The source's own estimate of the gradient's error (same units, as a
  // norm over (x, y, θ) with θ scaled by 1 m per kPoseMetricDegreesPerMetre degrees);
  // 0 if it has none.
  double error_estimate = 0.0;
};

// The pose metric: the scale that makes metres and degrees commensurable
// wherever a distance over (x, y, θ) is measured (cache look-ups, gradient
// error norms, neighbourhoods): one metre of walking counts as much as
// turning this many degrees. 100°/m: a 0.15 m grid step (the paper's) weighs
// as much as 15°, close to its 10°. It is not the look-ahead planner's
// LookaheadOptions::degrees_per_metre (300), which prices turning against
// walking in that planner's cost, a choice of behaviour rather than of
// measurement.
inline constexpr double kPoseMetricDegreesPerMetre = 100.0;

// The norm of a gradient in the pose metric: ∂Φ/∂θ (per degree) × degrees
// per metre makes it commensurable with the per-metre components.
double PoseMetricNorm(const PoseGradient& g);

class FieldSource {
 public:
  virtual ~FieldSource() = default;
  // A short name for reports ("direct", "cached", "grid", "central", ...).
  virtual std::string Name() const = 0;
  virtual FieldValue Value(const Pose& pose) const = 0;
  virtual FieldGradient Gradient(const Pose& pose) const = 0;
};

}  // namespace gf
