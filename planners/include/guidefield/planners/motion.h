// guidefield — the visitor's motion: velocities, and moving through the
// scene without passing through geometry or leaving the walkable bounds.
#pragma once

#include <string>

#include "guidefield/core/pose.h"
#include "guidefield/core/velocity.h"
#include "guidefield/raycast/raycaster.h"
#include "guidefield/scene/scene.h"

namespace gf {

struct MotionOptions {
  double body_radius_m = 0.2;  // the visitor keeps this far from walls and furniture
  double skin_m = 1e-3;        // extra margin so that rounding never puts the body inside
  // Throws InputError naming `context` for a negative or non-finite value.
  void Validate(const std::string& context) const;
};

// What one step of motion did.
struct MotionResult {
  Pose pose;              // where the visitor ends up (θ wrapped)
  bool blocked = false;   // geometry or the bounds shortened or deflected the step
  double travelled_m = 0.0;
};

// Moves bodies of radius body_radius_m, centred at eye height, through the
// scene: the translation of a step is tested against the mesh with
// horizontal rays (the centre and the two sides of the body); on a hit the
// motion stops at the contact and the remainder slides along the surface
// met (projected onto its tangent), at most twice per step. The result is
// then clamped to the scene's bounds. Rotation is never blocked.
//
// Contact: the centre ray allows its hit distance − r − skin; a side ray
// allows the travel that leaves the centre r + skin from the plane of the
// face it met (so a flat wall met at any angle stops the body exactly
// r + skin away), bounded to [hit − r − skin, hit − skin]. As the three
// rays can pass on either side of a convex corner, the end of the step is
// then checked with 64 horizontal rays: if a surface is closer than r (or,
// for a body that started too close, closer than at the start), the body is
// moved back along its path to the last clear point. Step throws
// InputError for a non-finite pose or velocity or a negative or non-finite
// dt; a step without translation leaves x, y exactly as they were.
class MotionModel {
 public:
  // `scene` and `raycaster` must outlive the model.
  MotionModel(const Scene& scene, const Raycaster& raycaster, const MotionOptions& options = {});
  MotionResult Step(const Pose& from, const Velocity& velocity, double dt_s) const;
  const MotionOptions& Options() const { return options_; }
  // The scene and ray caster the visitor moves through (walls, bounds).
  const Scene& GetScene() const { return scene_; }
  const Raycaster& GetRaycaster() const { return raycaster_; }
  // Whether a visitor may stand at (x, y): inside the bounds and not inside
  // geometry (raycast/walkable.h).
  bool IsWalkable(double x_m, double y_m) const;
  // The distance from (x, y) at eye height to the nearest surface along the
  // 64 horizontal directions the end-of-step check uses (metres; +inf if
  // none is met): the body may stand where it is ≥ body_radius_m + skin_m.
  // Negative (minus that distance) when most of those rays meet the back of
  // a face first: (x, y) is inside a solid, that far from leaving it.
  double SignedClearance(double x_m, double y_m) const;

 private:
  const Scene& scene_;
  const Raycaster& raycaster_;
  MotionOptions options_;
};

}  // namespace gf
