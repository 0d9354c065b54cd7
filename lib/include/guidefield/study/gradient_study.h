// guidefield — speed against accuracy for every way of getting ∇Φ.
//
// Runs each gradient method over its parameter range on a reference set
// (reference.h) and measures, per method and parameters: time per gradient
// (cold: caches empty, models unbuilt — the build is charged to the first
// query; warm: the same pose again), Φ evaluations spent, the value error,
// and the gradient's relative norm error and angle against the reference,
// separately on open and on hard poses.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "guidefield/core/progress.h"
#include "guidefield/field/field.h"
#include "guidefield/study/reference.h"

namespace gf {

struct StudyOptions {
  bool quick = false;      // a small parameter range (for tests and smoke runs)
  ProgressCallback progress;  // how far the work got (core/progress.h); empty: silent
  std::uint64_t seed = 1;  // for the global surrogate's samples and hold-out
  int global_samples = 12000;  // Φ samples the global surrogate is fitted to
};

// One method with one parameter setting, measured on one reference pose.
struct StudyMeasurement {
  std::string method, parameters;
  std::size_t pose_index = 0;
  PoseKind kind = PoseKind::kOpen;
  double cold_us = 0.0, warm_us = 0.0;
  double evaluations = 0.0;  // ray-cast Φ evaluations of the cold query
  double value_error = 0.0;  // |Φ − Φ_ref|
  double gradient_rel_error = 0.0;  // ReferenceError (reference.h): |g − g_ref| / |g_ref| in the pose metric
  double gradient_angle_deg = 0.0;  // angle between g and the same g_ref (ReferenceGradientFor)
  bool finite = true;
  std::string confidence;
};

// The same, aggregated over poses (medians; p90 for the open poses' error).
struct StudyRow {
  std::string method, parameters;
  double build_s = 0.0;                    // one-off model build (grid, global fit), seconds
  double cold_us = 0.0, warm_us = 0.0;     // medians over poses
  double evaluations = 0.0;                // mean per cold gradient
  double value_error = 0.0;                // median, open poses
  double gradient_rel_error = 0.0;         // median, open poses
  double gradient_rel_error_p90 = 0.0;     // 90th percentile, open poses
  double gradient_angle_deg = 0.0;         // median, open poses
  double hard_gradient_rel_error = 0.0;    // median, hard poses
  double low_confidence_share = 0.0;       // share of answers not kExact/kHigh
  // For fitted models (grid, global): stored values and bytes, and the
  // global fit's own held-out RMS value error and median relative gradient
  // error (GlobalFitReport); 0 where the method has no model.
  std::size_t model_values = 0, model_bytes = 0;
  double model_holdout_rms = 0.0, model_holdout_gradient_error = 0.0;
  bool pareto = false;                     // no other row is both faster (warm) and more accurate
};

// Relative norm error (RelativeGradientError, reference.h) and angle between
// two gradients, θ scaled by kPoseMetricDegreesPerMetre (field_source.h). A
// zero reference gives relative error |g| (and angle 0 if g is zero too).
void CompareGradients(const PoseGradient& g, const PoseGradient& reference, double* relative_error,
                      double* angle_deg);

// Measures every method of the one registry (store/gradient_method.h) over
// its parameter range, plus "forward-fd" (direct-fd with forward
// differences). `detail` (if not null) receives every measurement; a setting
// the data cannot support (e.g. more spline control points than samples) is
// left out and described in `skipped` (if not null), not fatal.
std::vector<StudyRow> RunGradientStudy(const FieldEvaluator& field, const ReferenceSet& reference,
                                       const StudyOptions& options, std::vector<StudyMeasurement>* detail,
                                       std::vector<std::string>* skipped = nullptr);

// Marks the rows on the Pareto front of (warm time, open-pose gradient error).
void MarkPareto(std::vector<StudyRow>* rows);

// Writes gradients.csv, gradients_detail.csv, gradients.gp and (with
// gnuplot) gradients.svg and gradients.png into `directory`.
void WriteStudy(const std::string& directory, const std::vector<StudyRow>& rows,
                const std::vector<StudyMeasurement>& detail);

}  // namespace gf
