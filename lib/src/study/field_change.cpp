#include "guidefield/study/field_change.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "internal/check.h"
#include "internal/statistics.h"

namespace gf {
namespace {

// Seconds of one Evaluate, the first sample kept.
double TimedEvaluate(const FieldEvaluator& field, const Pose& pose, FieldEvaluator::Workspace& workspace,
                     FieldSample* sample) {
  const auto start = std::chrono::steady_clock::now();
  field.Evaluate(pose, workspace, sample);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

FieldChange MeasureFieldChange(const FieldEvaluator& original, const FieldEvaluator& changed,
                               const std::vector<Pose>& poses, int repeats) {
  GF_CHECK_GE(repeats, 1);
  FieldChange change;
  change.poses = poses.size();
  FieldEvaluator::Workspace workspace_original, workspace_changed;
  FieldSample a, b, scratch;
  std::vector<double> differences, seconds_original, seconds_changed;
  for (const Pose& pose : poses) {
    // Warm each workspace once so that the times exclude its first allocation.
    original.Evaluate(pose, workspace_original, &a);
    changed.Evaluate(pose, workspace_changed, &b);
    for (int r = 0; r < repeats; ++r) {
      seconds_original.push_back(TimedEvaluate(original, pose, workspace_original, &scratch));
      seconds_changed.push_back(TimedEvaluate(changed, pose, workspace_changed, &scratch));
    }
    const double difference = std::fabs(b.phi - a.phi);
    differences.push_back(difference);
    change.max_abs_phi_change = std::max(change.max_abs_phi_change, difference);
    change.max_abs_phi_nearest_change =
        std::max(change.max_abs_phi_nearest_change, std::fabs(b.phi_nearest - a.phi_nearest));
    if (a.texture != b.texture) ++change.texture_changes;
  }
  if (!differences.empty()) {
    double sum = 0.0;
    for (double d : differences) sum += d;
    change.mean_abs_phi_change = sum / static_cast<double>(differences.size());
    change.p95_abs_phi_change = stats::Percentile(differences, 0.95, 0.0);
  }
  change.median_seconds_original = stats::Median(seconds_original, 0.0);
  change.median_seconds_changed = stats::Median(seconds_changed, 0.0);
  return change;
}

}  // namespace gf
