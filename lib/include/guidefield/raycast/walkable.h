// guidefield — where a visitor can stand.
//
// The floor is z = 0 (the eye is at eye_height above it). A position (x, y)
// is walkable when it lies within the scene's bounds, the ground straight
// below the eye is no higher than max_step_m (so not on a bench or a bath
// block), and the eye is not inside a solid: of the rays cast from the eye
// up, down and in eight horizontal directions, fewer than half meet the back
// of a face first (a ray that meets a back face first started inside an
// object; one grazing a corner may do so by accident).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "guidefield/core/pose.h"
#include "guidefield/raycast/raycaster.h"
#include "guidefield/scene/scene.h"

namespace gf {

struct WalkableOptions {
  double max_step_m = 0.3;  // highest ground the visitor may stand on, metres
};

bool IsWalkable(const Scene& scene, const Raycaster& raycaster, double x_m, double y_m,
                const WalkableOptions& options = {});

// `count` poses drawn uniformly over the bounds × [0°, 360°), keeping the
// walkable ones (IsWalkable), in draw order. Fewer if after 50·count draws
// not enough were walkable.
std::vector<Pose> RandomWalkablePoses(const Scene& scene, const Raycaster& raycaster, std::size_t count,
                                      std::uint64_t seed);

// RandomWalkablePoses where at least one pose is needed (walks, fits): throws
// InputError "no walkable pose within the scene's bounds ..." when none of the
// draws is walkable (the ground higher than max_step_m everywhere, or every
// eye inside a solid). `needed_for` names what wanted them ("random walks").
std::vector<Pose> RandomWalkablePosesOrFail(const Scene& scene, const Raycaster& raycaster, std::size_t count,
                                            std::uint64_t seed, const char* needed_for);

}  // namespace gf
