#include "guidefield/raycast/walkable.h"

#include <cmath>
#include <string>

#include <glm/geometric.hpp>

#include "guidefield/core/error.h"
#include "guidefield/core/random.h"
#include "guidefield/core/units.h"
#include "internal/stringprintf.h"

namespace gf {
namespace {
// True if the first face along the ray is seen from behind.
bool MeetsBackFace(const Scene& scene, const Raycaster& raycaster, const glm::dvec3& origin,
                   const glm::dvec3& direction, RayHit* hit_out = nullptr) {
  const RayHit hit = raycaster.Intersect(origin, direction);
  if (hit_out) *hit_out = hit;
  if (hit.face == kNoHit) return false;
  return glm::dot(scene.GetMesh().FaceNormals()[hit.face], direction) > 0.0;
}
}  // namespace

bool IsWalkable(const Scene& scene, const Raycaster& raycaster, double x_m, double y_m,
                const WalkableOptions& options) {
  const SceneSettings& settings = scene.Settings();
  if (!settings.bounds.Contains(x_m, y_m)) return false;
  const glm::dvec3 eye(x_m, y_m, settings.eye_height_m);
  RayHit ground;
  int back_faces = MeetsBackFace(scene, raycaster, eye, {0.0, 0.0, -1.0}, &ground) ? 1 : 0;
  if (ground.face != kNoHit && ground.distance < settings.eye_height_m - options.max_step_m) return false;
  back_faces += MeetsBackFace(scene, raycaster, eye, {0.0, 0.0, 1.0}) ? 1 : 0;
  // Eight horizontal rays, turned off the axes by an odd angle so that they
  // rarely graze the corners of axis-aligned boxes on a regular grid; a
  // grazing ray may report the far face of a corner, so a single back face
  // is not proof: inside a solid, most rays meet back faces.
  constexpr double kOffsetRad = 0.1234;
  for (int k = 0; k < 8; ++k) {
    const double angle = kOffsetRad + k * kPi / 4.0;
    back_faces += MeetsBackFace(scene, raycaster, eye, {std::cos(angle), std::sin(angle), 0.0}) ? 1 : 0;
  }
  return back_faces < 5;
}

std::vector<Pose> RandomWalkablePoses(const Scene& scene, const Raycaster& raycaster, std::size_t count,
                                      std::uint64_t seed) {
  const Bounds& b = scene.Settings().bounds;
  SeededRandom random(seed);
  std::vector<Pose> poses;
  for (std::size_t draws = 0; poses.size() < count && draws < 50 * count; ++draws) {
    const double x = random.Uniform(b.xmin, b.xmax), y = random.Uniform(b.ymin, b.ymax);
    const double theta = random.Uniform(0.0, 360.0);
    if (IsWalkable(scene, raycaster, x, y)) poses.push_back({x, y, theta});
  }
  return poses;
}

std::vector<Pose> RandomWalkablePosesOrFail(const Scene& scene, const Raycaster& raycaster, std::size_t count,
                                            std::uint64_t seed, const char* needed_for) {
  std::vector<Pose> poses = RandomWalkablePoses(scene, raycaster, count, seed);
  if (poses.empty() && count > 0) {
    const Bounds& b = scene.Settings().bounds;
    throw InputError(needed_for +
                     StringPrintf(": no walkable pose within the scene's bounds [%g, %g] x [%g, %g] m in %zu draws (the "
                                  "ground under the eye is higher than %g m, or the eye is inside a solid, everywhere)",
                                  b.xmin, b.xmax, b.ymin, b.ymax, 50 * count, WalkableOptions{}.max_step_m));
  }
  return poses;
}

}  // namespace gf
