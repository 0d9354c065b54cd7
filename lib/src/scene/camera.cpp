// guidefield — cameras: the projection test (files: scene/io/camera_json.cpp, colmap.cpp).
#include "guidefield/scene/camera.h"

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

namespace gf {

bool Camera::ProjectsInside(const glm::dvec3& world_point) const {
  if (model == CameraModel::kOmnidirectional) return true;
  // glm is column-major, so this is the ordinary matrix-vector product R·d.
  const glm::dvec3 x_cam = world_to_camera * (world_point - position);
  if (!(x_cam.z > 0.0)) return false;  // behind (or in the plane of) the camera, or NaN
  const double u = intrinsics.fx * x_cam.x / x_cam.z + intrinsics.cx;
  const double v = intrinsics.fy * x_cam.y / x_cam.z + intrinsics.cy;
  // Written so that a NaN coordinate is outside.
  return u >= 0.0 && u < static_cast<double>(intrinsics.width) && v >= 0.0 &&
         v < static_cast<double>(intrinsics.height);
}

}  // namespace gf
