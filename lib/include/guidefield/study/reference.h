// guidefield — the accuracy reference for gradients of Φ: a fixed, seeded
// set of poses over a scene, with Φ at 640 × 480 and its gradient by Ridders
// extrapolation at that resolution. Every gradient method is judged against
// it (docs/gradients.md).
#pragma once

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

struct ReferencePose {
  Pose pose;
  PoseKind kind = PoseKind::kOpen;
  double phi = 0.0;               // Φ at the reference resolution
  PoseGradient gradient;          // Ridders, at the reference resolution
  double error_estimate = 0.0;    // Ridders' own estimate (field_source.h units)
  double outside_fraction = 0.0;
  int texture = -1;
};

struct ReferenceOptions {
  std::uint64_t seed = 1;
  int open_poses = 24;        // poses of kind kOpen
  int per_hard_kind = 4;      // poses of each hard kind (fewer if the scene has none)
  int width = 640, height = 480;
  double ridders_step_m = 0.03;     // first Ridders step, metres (smaller than the distance between argmin switches)
  double ridders_step_deg = 3.0;    // first Ridders step, degrees
  int ridders_levels = 5;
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

// Φ and the Ridders gradient at every chosen pose, at options.width ×
// options.height (an evaluator sharing `field`'s BVH and visibility).
ReferenceSet ComputeReference(const FieldEvaluator& field, const ReferenceOptions& options);

void SaveReferenceJson(const ReferenceSet& reference, const std::string& path);
// InputError naming the file if it is malformed.
ReferenceSet LoadReferenceJson(const std::string& path);

}  // namespace gf
