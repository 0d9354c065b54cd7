#include "guidefield/scene/view.h"

#include "guidefield/core/units.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "guidefield/core/error.h"

namespace gf {

void RequireImageSize(long long width, long long height, const std::string& context) {
  if (width < 1 || width > kMaxImageSide) {
    throw InputError(context + ": view width must be in [1, 16384], got " + std::to_string(width));
  }
  if (height < 1 || height > kMaxImageSide) {
    throw InputError(context + ": view height must be in [1, 16384], got " + std::to_string(height));
  }
  if (width * height > kMaxImagePixels) {
    throw InputError(context + ": a view of " + std::to_string(width) + " x " + std::to_string(height) + " is " +
                     std::to_string(width * height) + " pixels, more than the limit of " +
                     std::to_string(kMaxImagePixels) + " (4096 x 4096)");
  }
}

void ViewSettings::Validate(const std::string& context) const {
  RequireImageSize(width, height, context);
  if (!std::isfinite(fov_deg) || fov_deg <= 0.0 || fov_deg > 179.0) {
    throw InputError(context + ": view fov_deg must be in (0, 179] degrees, got " + std::to_string(fov_deg));
  }
}

ViewFrame MakeViewFrame(const Pose& pose, double eye_height_m, const ViewSettings& view) {
  const double theta = glm::radians(WrapDegrees(pose.theta_deg));
  ViewFrame frame;
  frame.eye = glm::dvec3(pose.x_m, pose.y_m, eye_height_m);
  frame.forward = glm::dvec3(std::cos(theta), std::sin(theta), 0.0);
  frame.right = glm::dvec3(std::sin(theta), -std::cos(theta), 0.0);
  frame.up = glm::dvec3(0.0, 0.0, 1.0);
  frame.width = view.width;
  frame.height = view.height;
  const double t = std::tan(glm::radians(view.fov_deg) * 0.5);
  const double aspect = static_cast<double>(view.width) / view.height;
  if (view.fov_axis == FovAxis::kHorizontal) {
    frame.half_extent_x = t;
    frame.half_extent_y = t / aspect;
  } else {
    frame.half_extent_y = t;
    frame.half_extent_x = t * aspect;
  }
  return frame;
}

Camera PoseCamera(const Pose& pose, double eye_height_m, const ViewSettings& view) {
  const ViewFrame frame = MakeViewFrame(pose, eye_height_m, view);
  Camera camera;
  camera.name = "view";
  camera.model = CameraModel::kPinhole;
  camera.position = frame.eye;
  // Rows of R are the camera axes in world coordinates: right, down, forward
  // (glm is column-major: m[col][row]).
  const glm::dvec3 rows[3] = {frame.right, -frame.up, frame.forward};
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) camera.world_to_camera[col][row] = rows[row][col];
  }
  PinholeIntrinsics& k = camera.intrinsics;
  k.width = view.width;
  k.height = view.height;
  k.fx = view.width / (2.0 * frame.half_extent_x);
  k.fy = view.height / (2.0 * frame.half_extent_y);
  k.cx = 0.5 * view.width;
  k.cy = 0.5 * view.height;
  return camera;
}

CameraRays MakeCameraRays(const Camera& camera, int width, int height, const std::string& context) {
  RequireImageSize(width, height, context);
  const glm::dvec3& p = camera.position;
  if (!PointWithinCoordinateLimit(p)) {
    throw InputError(context + ": the camera position is not finite or beyond 1e6 m (the coordinate limit)");
  }
  CameraRays rays;
  rays.eye = camera.position;
  rays.width = width;
  rays.height = height;
  rays.directions.assign(3 * static_cast<std::size_t>(width) * height, 0.0f);
  for (int j = 0; j < height; ++j) {
    for (int i = 0; i < width; ++i) {
      glm::dvec3 d;
      if (!camera.PixelRay(i + 0.5, j + 0.5, width, height, &d)) continue;
      float* out = &rays.directions[3 * (static_cast<std::size_t>(j) * width + i)];
      out[0] = static_cast<float>(d.x);
      out[1] = static_cast<float>(d.y);
      out[2] = static_cast<float>(d.z);
    }
  }
  return rays;
}

}  // namespace gf
