// guidefield — surrogate G: a tensor-product cubic B-spline over the
// walkable box × periodic θ, its control values fitted with Ceres (sparse)
// to samples of Φ with a smoothness penalty, evaluated with analytic
// gradients. Its knot spacing is chosen per scene from held-out error: the
// coarsest spacing that meets a tolerance ("model no more than a scene needs").
#pragma once

#include <cstdint>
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
  double smoothness = 1e-3;    // weight of the second-difference penalty on control values
  // Knot spacings tried, coarsest first; the first whose held-out RMS error is
  // within `tolerance` (units of Φ) is kept (finer ones are then not tried);
  // if none meets it, the one with the lowest held-out RMS error.
  // 360 / spacing_deg must be an integer ≥ 4.
  std::vector<SplineGrid> candidates = {{0.6, 60.0}, {0.4, 40.0}, {0.3, 30.0}, {0.2, 20.0}, {0.15, 15.0}};
  double tolerance = 0.004;
  double holdout_fraction = 0.2;  // share of samples held out to choose the spacing (seeded)
  std::uint64_t seed = 1;
  // Throws InputError naming `context` for smoothness ≤ 0, a negative
  // tolerance, holdout_fraction outside (0, 1), no candidates, or a candidate
  // with a non-positive spacing or a 360 / spacing_deg that is not an integer ≥ 4.
  void Validate(const std::string& context) const;
};

// What the fit did, for reports.
struct GlobalFitReport {
  struct Candidate {
    SplineGrid grid;
    std::size_t control_points = 0;
    double train_rms = 0.0;
    double holdout_rms = 0.0;
  };
  std::vector<Candidate> candidates;
  SplineGrid chosen;
  std::size_t samples = 0;       // samples used (those inside the box)
  double fit_seconds = 0.0;
};

// The four uniform cubic B-spline weights at t ∈ [0, 1] within a knot
// interval, and their derivatives with respect to t (exposed for tests).
void CubicBSplineBasis(double t, double weights[4], double derivatives[4]);

class GlobalSurrogate final : public FieldSource {
 public:
  // Fits to `samples` (poses with Φ) over `bounds` (x–y; θ is periodic).
  // Samples outside the box are not used. Throws InputError for invalid
  // options or bounds, a non-finite sample, or too few samples inside the
  // box for even the coarsest candidate (fewer than its control points);
  // RuntimeFailure if Ceres fails.
  static GlobalSurrogate Fit(const std::vector<CachedSample>& samples, const Bounds& bounds,
                             const GlobalSurrogateOptions& options, std::uint64_t fingerprint,
                             GlobalFitReport* report = nullptr);
  // Versioned binary file; InputError naming the file if it is not one, is
  // corrupt, or was made for another fingerprint.
  static GlobalSurrogate Load(const std::string& path, std::uint64_t fingerprint);
  void Save(const std::string& path) const;

  std::string Name() const override { return "global"; }
  // Spline value; no evaluations. Outside the fitted box the pose is clamped
  // to its edge and confidence is kOutsideData (no silent extrapolation);
  // non-finite coordinates count as outside too. Never NaN.
  FieldValue Value(const Pose& pose) const override;
  // Analytic gradient of the spline (per metre, per degree). Outside the box
  // it is the gradient at the clamped pose with the components along clamped
  // axes set to 0; confidence kOutsideData. No allocation.
  FieldGradient Gradient(const Pose& pose) const override;

  const SplineGrid& Grid() const { return grid_; }
  const Bounds& FittedBounds() const { return bounds_; }

 private:
  GlobalSurrogate() = default;
  SplineGrid grid_;
  Bounds bounds_;
  std::uint64_t fingerprint_ = 0;
  int nx_ = 0, ny_ = 0, ntheta_ = 0;    // control points per axis (θ periodic)
  std::vector<double> control_;         // [t][j][i]
};

}  // namespace gf
