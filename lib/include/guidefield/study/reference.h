// guidefield — the accuracy reference for gradients of Φ: a fixed, seeded
// set of poses over a scene, with Φ at 1280 × 960 (the older file in
// tests/data is at 640 × 480) and, per pose, the derivatives of Φ_c* for
// the texture c* = argmin_c Φ_c at the pose: a central Ridders gradient and
// one-sided derivatives per component, which tell the field's kinks apart.
// Every gradient method is judged against it (docs/gradients.md).
//
// Why one-sided derivatives. Φ_c(x, y, θ) is continuous but has kinks
// (one-sided derivatives differ) wherever a strong jump in per-face quality
// crosses the image border or a silhouette; there a central difference
// returns the average of the two slopes, which is neither. At a kink a
// one-sided derivative is a correct directional derivative, and so is an
// analytic gradient that takes either side; ReferenceError accepts either.
// Why Φ_c* and not Φ: at a texture switch min_c Φ_c has a kink of its own
// that no single texture's gradient has; a method's gradient is that of the
// argmin texture, so the reference differentiates that texture throughout.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "guidefield/core/progress.h"
#include "guidefield/field/field.h"

namespace gf {

// Where a pose sits, for the stability study: open floor, or a hard case.
enum class PoseKind {
  kOpen,           // walkable, at least 0.5 m from walls and 0.2 m from cameras
  kWall,           // 0.2–0.3 m from a wall
  kSilhouette,     // an occluder's edge at the centre of the view
  kCamera,         // exactly on a camera centre: the cusp of Eq. 1 and 2
  kTextureSwitch,  // where argmin_c Φ_c changes (found by bisection, to 1 mm)
  kOutside,        // where the view starts to see outside the model
};
const char* PoseKindName(PoseKind kind);
bool IsHard(PoseKind kind);

// All derivatives are of Φ_c for c = `texture` (the argmin at the pose at
// the reference resolution), in field_source.h units: per metre, per metre,
// per degree.
struct ReferencePose {
  Pose pose;
  PoseKind kind = PoseKind::kOpen;
  double phi = 0.0;               // Φ at the reference resolution (= Φ_c* at the pose)
  PoseGradient gradient;          // central Ridders of Φ_c*
  double error_estimate = 0.0;    // Ridders' own estimate, a pose-metric norm (field_source.h)
  // One-sided derivatives per component: the slope at the pose of a least-
  // squares fit through the pose's value and samples on that side only
  // (ReferenceOptions::one_sided_*), and each slope's standard error from
  // the fit's residuals.
  PoseGradient gradient_forward, gradient_backward;
  PoseGradient noise_forward, noise_backward;
  // Per component (x, y, θ): the one-sided slopes disagree (SlopesDisagree).
  std::array<bool, 3> kink = {false, false, false};
  // Per component, the reference's own uncertainty (absolute, same units):
  //   kinked:     max(noise_forward, noise_backward): the reference there is
  //               a one-sided slope, known to its standard error;
  //   not kinked: max(Ridders' estimate for the component,
  //                   |central − mean of the one-sided slopes|,
  //                   the standard error of that mean): two independent
  //               estimates of the same derivative (a Neville tableau of
  //               central differences and two fits to disjoint samples,
  //               whose first-order biases cancel in the mean) disagree by
  //               about their errors, so their difference bounds the
  //               central value's error unless both err alike.
  PoseGradient uncertainty;
  double outside_fraction = 0.0;
  int texture = -1;
};

enum class OneSidedFit {
  kLine,       // slope of a straight line (bias ≈ Φ'' · step / 2, least noise)
  kQuadratic,  // slope at the pose of a parabola (no curvature bias, ≈ 3.5 × the noise)
};

struct ReferenceOptions {
  std::uint64_t seed = 1;
  int open_poses = 24;        // poses of kind kOpen
  int per_hard_kind = 4;      // poses of each hard kind (fewer if the scene has none)
  int width = 1280, height = 960;
  double ridders_step_m = 0.03;     // first Ridders step, metres
  double ridders_step_deg = 3.0;    // first Ridders step, degrees
  int ridders_levels = 5;
  // One-sided fits: `one_sided_samples` samples at steps s/n, 2s/n, …, s on
  // each side (plus the pose's own value), s = one_sided_step_*. Chosen by
  // measurement at 1280 × 960 on the bathhouse (open and hard poses, s =
  // 0.75 … 3 cm / °, n = 6 … 24): a parabola's slope came with 3–4 × the
  // line's standard error (x at an open pose: ±0.009 against ±0.002–0.005
  // per metre), s halved to 0.75 doubled the line's, and s doubled to 3 cm /
  // 3° more often reached past the next kink (one backward θ slope read
  // −0.0025, −0.00086, −0.00017 per degree for s = 3°, 1.5°, 0.75°). The
  // line's price: its slope is that at s/2, biased by Φ''·s/2, which the
  // residuals under-report (≈ 1/12 of it), so strong curvature alone can be
  // flagged as a kink; the nearer one-sided value is then still within
  // Φ''·s/2 of the truth.
  int one_sided_samples = 6;
  double one_sided_step_m = 0.015;
  double one_sided_step_deg = 1.5;
  OneSidedFit one_sided_fit = OneSidedFit::kLine;
  ProgressCallback progress;  // how far the work got (core/progress.h); empty: silent
};

struct ReferenceSet {
  std::uint64_t fingerprint = 0;  // FieldFingerprint of the scene at the reference resolution
  int width = 0, height = 0;
  std::string command;            // how to regenerate the file
  std::vector<ReferencePose> poses;
};

// Chooses the poses (deterministic for a seed): kOpen at random over the
// walkable region, and each hard kind by construction or search.
std::vector<std::pair<Pose, PoseKind>> ChooseReferencePoses(const FieldEvaluator& field,
                                                            const ReferenceOptions& options);

// Φ, the Ridders gradient and the one-sided derivatives of Φ_c* at every
// chosen pose, at options.width × options.height (an evaluator sharing
// `field`'s BVH and visibility). The poses are chosen at that resolution.
ReferenceSet ComputeReference(const FieldEvaluator& field, const ReferenceOptions& options);

// A one-sided slope: `offsets` (signed steps from the pose, all on one side)
// with `values` Φ(pose + offset), and `value0` = Φ(pose). `noise` receives
// the slope's standard error from the residuals (0 for an exact fit).
// Throws InputError if there are too few samples for the fit.
double FitOneSidedSlope(const std::vector<double>& offsets, const std::vector<double>& values, double value0,
                        OneSidedFit fit, double* noise);

// Whether two one-sided slopes are a kink: they differ by more than three
// times their combined standard error plus 5 % of the larger magnitude.
bool SlopesDisagree(double forward, double noise_forward, double backward, double noise_backward);

// The per-component reference a gradient `g` is judged against: the central
// value where not kinked; at a kinked component whichever one-sided slope
// is nearer to g's (either is a correct directional derivative there).
PoseGradient ReferenceGradientFor(const ReferencePose& r, const PoseGradient& g);

// |g − ref| / |ref| in the pose metric (PoseMetricNorm, θ per degree × kPoseMetricDegreesPerMetre),
// ref = ReferenceGradientFor(r, g). The one measure of a gradient's error
// against the reference (the gradient study uses it too).
double ReferenceError(const ReferencePose& r, const PoseGradient& g);

// The reference's own relative uncertainty: |uncertainty| / |ref| in the
// same metric, with ref the central value where not kinked and, at a kinked
// component, the one-sided slope of smaller magnitude (the larger ratio).
double ReferenceUncertainty(const ReferencePose& r);

// |g − reference| / |reference| in the pose metric; |g| if the reference is 0.
double RelativeGradientError(const PoseGradient& g, const PoseGradient& reference);

void SaveReferenceJson(const ReferenceSet& reference, const std::string& path);
// InputError naming the file if it is malformed. The one-sided keys are
// optional (files from before them load): missing, gradient_forward =
// gradient_backward = gradient, noise 0, kink false, and uncertainty
// error_estimate / √3 in every component (÷ kPoseMetricDegreesPerMetre for
// θ), so that its pose-metric norm is Ridders' error_estimate.
ReferenceSet LoadReferenceJson(const std::string& path);

}  // namespace gf
