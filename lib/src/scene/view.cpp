#include "guidefield/scene/view.h"

#include <cmath>

#include <glm/trigonometric.hpp>

#include "guidefield/core/error.h"

namespace gf {

void ViewSettings::Validate(const std::string& context) const {
  constexpr int kMaxPixels = 16384;
  if (width < 1 || width > kMaxPixels) {
    throw InputError(context + ": view width must be in [1, 16384], got " + std::to_string(width));
  }
  if (height < 1 || height > kMaxPixels) {
    throw InputError(context + ": view height must be in [1, 16384], got " + std::to_string(height));
  }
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

}  // namespace gf
