// guidefield — surrogate G: a multilevel tensor-product cubic B-spline over
// the walkable box × periodic θ (Lee, Wolberg & Shin 1997, "Scattered data
// interpolation with multilevel B-splines", with the refinement made
// adaptive): a coarse level over the whole box, then levels of half the knot
// spacing fitted to what the levels before them leave, each with control
// values only around the cells whose held-out error is over tolerance. Each
// level's control values are fitted with Ceres (sparse) to the samples'
// values and, where samples carry them, gradients, with a smoothness
// penalty; evaluation has analytic gradients. A flat room keeps the coarse
// level alone; refinement goes where the field is busy ("model no more than
// a scene needs").
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "guidefield/field/field_source.h"
#include "guidefield/scene/scene.h"
#include "guidefield/sources/cache.h"

namespace gf {

struct SplineGrid {
  double spacing_m = 0.3;      // knot spacing in x and y, metres
  double spacing_deg = 30.0;   // knot spacing in θ, degrees (360 must be a multiple)
};

struct GlobalSurrogateOptions {
  // Weight of the second-difference penalty on each level's control values
  // (on a refinement level, a control value next to an inactive one is
  // penalised against 0, so each correction fades out at its edge).
  double smoothness = 1e-3;
  // Knot spacing of level 0, which covers the whole box; level ℓ has
  // coarse / 2^ℓ. 360 / spacing_deg must be an integer ≥ 4.
  SplineGrid coarse = {0.6, 60.0};
  // Levels at most (1 = the coarse level alone): 0.6 m / 60°, 0.3 m / 30°,
  // 0.15 m / 15° with the defaults.
  int max_levels = 3;
  // A knot cell of a level is refined by the next when its held-out samples
  // (those in the cell) have an RMS value error above `tolerance` (units of
  // Φ) or an RMS gradient error above the gradient threshold:
  //   max(gradient_tolerance · RMS |∇Φ| over the held-out samples,
  //       tolerance / coarse.spacing_m),
  // norms over (x, y, θ) with θ scaled by kPoseMetricDegreesPerMetre, so
  // gradient_tolerance is relative to the scene's typical gradient and the
  // floor ignores gradient errors that move Φ by less than the tolerance
  // across a coarse cell. Only held-out samples with gradients count for it.
  double tolerance = 0.004;
  double gradient_tolerance = 0.15;
  // Weight of the gradient equations, metres: a sample with a gradient adds
  //   gradient_weight · (∂G/∂x − g_x), gradient_weight · (∂G/∂y − g_y),
  //   gradient_weight · kPoseMetricDegreesPerMetre · (∂G/∂θ − g_θ)
  // (Φ per metre × metres: units of Φ, like the value residual G − φ), so a
  // gradient error over gradient_weight metres of walking (or its equivalent
  // in turning) counts as much as the same change of Φ in value. 0 fits
  // values only.
  double gradient_weight = 0.1;
  double holdout_fraction = 0.2;  // share of samples held out to decide refinement (seeded)
  std::uint64_t seed = 1;
  // Throws InputError naming `context` for smoothness ≤ 0, a negative
  // tolerance or gradient_tolerance, a negative gradient_weight,
  // holdout_fraction outside (0, 1), max_levels outside [1, 8], or a coarse
  // grid with a non-positive spacing or a 360 / spacing_deg that is not an
  // integer ≥ 4.
  void Validate(const std::string& context) const;
};

// What the fit did, for reports. Errors are those of the model fitted to the
// training split (the returned model is then refitted to all samples with
// the same active control points).
struct GlobalFitReport {
  struct Level {
    SplineGrid grid;
    std::size_t refined_cells = 0;   // cells of the level before over tolerance (0 for level 0)
    std::size_t active_cells = 0;    // knot cells of this level that all its control values shape
    std::size_t control_values = 0;  // active (stored) control values
    std::size_t bytes = 0;           // their share of the file
    // Of the model through this level: RMS value error on the training and
    // held-out samples, and the held-out median relative gradient error
    // |∇G − ∇Φ| / |∇Φ| (θ scaled by the pose metric) over held-out samples
    // with a gradient above 1e-3 × their RMS |∇Φ| (where ∇Φ vanishes the
    // ratio means nothing); NaN if there are none.
    double train_rms = 0.0;
    double holdout_rms = 0.0;
    double holdout_gradient_error = 0.0;
  };
  std::vector<Level> levels;
  std::size_t control_values = 0;  // over all levels
  std::size_t bytes = 0;           // the file's size
  std::size_t samples = 0;         // samples used (those inside the box)
  std::size_t samples_with_gradient = 0;
  double holdout_rms = 0.0;             // of the last level
  double holdout_gradient_error = 0.0;  // of the last level (NaN: no held-out gradients)
  double fit_seconds = 0.0;
};

// The four uniform cubic B-spline weights at t ∈ [0, 1] within a knot
// interval, and their derivatives with respect to t (exposed for tests).
void CubicBSplineBasis(double t, double weights[4], double derivatives[4]);

// The coarse level's knot spacing that suits `bounds` and `samples`
// samples (x–y, metres): the default 0.6 m where the box is small, and
// coarser (in 0.1 m steps) so that the coarse level has at most one control
// value per sample — a fifth of the four equations a sample with a gradient
// gives — so that a 70 × 60 m site is fitted, not refused. `spacing_deg` is
// the coarse level's θ spacing.
double GlobalCoarseSpacingFor(const Bounds& bounds, std::size_t samples, double spacing_deg);

class GlobalSurrogate final : public FieldSource {
 public:
  // Fits to `samples` (poses with Φ, and ∇Φ where has_gradient) over
  // `bounds` (x–y; θ is periodic). Samples outside the box are not used.
  // Throws InputError for invalid options or bounds, a non-finite sample
  // (value, or gradient where has_gradient), or fewer equations from the
  // samples inside the box (1 each, 4 with a gradient) than the coarse
  // level's control points; RuntimeFailure if Ceres fails.
  static GlobalSurrogate Fit(const std::vector<CachedSample>& samples, const Bounds& bounds,
                             const GlobalSurrogateOptions& options, std::uint64_t fingerprint,
                             GlobalFitReport* report = nullptr);
  // Versioned binary file (version 2: multilevel); InputError naming the
  // file if it is not one, is of another version (a version-1 single-level
  // file included: refit), is corrupt, or was made for another fingerprint.
  static GlobalSurrogate Load(const std::string& path, std::uint64_t fingerprint);
  void Save(const std::string& path) const;

  std::string Name() const override { return "global"; }
  // Spline value (the sum over levels); no evaluations. Outside the fitted
  // box the pose is clamped to its edge and confidence is kOutsideData (no
  // silent extrapolation); non-finite coordinates count as outside too.
  // Never NaN.
  FieldValue Value(const Pose& pose) const override;
  // Analytic gradient of the spline (per metre, per degree). Outside the box
  // it is the gradient at the clamped pose with the components along clamped
  // axes set to 0; confidence kOutsideData. No allocation.
  FieldGradient Gradient(const Pose& pose) const override;

  const Bounds& FittedBounds() const { return bounds_; }
  std::size_t LevelCount() const;
  SplineGrid LevelGrid(std::size_t level) const;
  // Active (stored) control values, of one level or of all.
  std::size_t ControlValues(std::size_t level) const;
  std::size_t ControlValues() const;
  // The pose where each active control value's basis function peaks, in
  // key order (for tests and reports; θ in [0, 360)).
  std::vector<Pose> ActiveControlPoses(std::size_t level) const;

  struct Model;  // the levels (global_surrogate.cpp)

 private:
  GlobalSurrogate() = default;
  Bounds bounds_;
  std::uint64_t fingerprint_ = 0;
  std::shared_ptr<const Model> model_;  // immutable once built: copies share it
};

}  // namespace gf
