// guidefield — cameras: lens distortion, projection into an image and the ray
// through a pixel (files: scene/io/camera_json.cpp, colmap.cpp).
#include "guidefield/scene/camera.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <glm/vec3.hpp>

#include "guidefield/core/units.h"
#include "internal/check.h"

namespace gf {

glm::dvec2 LensDistortion::Distort(const glm::dvec2& p) const {
  if (model == DistortionModel::kNone) return p;
  const double x2 = p.x * p.x, y2 = p.y * p.y, xy = p.x * p.y, r2 = x2 + y2;
  const double radial = k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2;
  return {p.x + p.x * radial + 2.0 * p1 * xy + p2 * (r2 + 2.0 * x2),
          p.y + p.y * radial + 2.0 * p2 * xy + p1 * (r2 + 2.0 * y2)};
}

bool LensDistortion::Undistort(const glm::dvec2& distorted, glm::dvec2* undistorted) const {
  GF_CHECK(undistorted != nullptr);
  if (model == DistortionModel::kNone) {
    *undistorted = distorted;
    return true;
  }
  glm::dvec2 p = distorted;
  for (int step = 0; step < 100; ++step) {
    const glm::dvec2 residual = Distort(p) - distorted;
    if (std::abs(residual.x) < 1e-10 && std::abs(residual.y) < 1e-10) {
      if (!Monotonic(p.x * p.x + p.y * p.y)) return false;
      *undistorted = p;
      return true;
    }
    // Jacobian of Distort at p, by central differences (the formula is a
    // low-order polynomial; COLMAP does the same).
    constexpr double kStep = 1e-7;
    const glm::dvec2 dx = (Distort(p + glm::dvec2(kStep, 0.0)) - Distort(p - glm::dvec2(kStep, 0.0))) / (2 * kStep);
    const glm::dvec2 dy = (Distort(p + glm::dvec2(0.0, kStep)) - Distort(p - glm::dvec2(0.0, kStep))) / (2 * kStep);
    const double det = dx.x * dy.y - dy.x * dx.y;
    if (!(std::abs(det) > 1e-12)) return false;
    p -= glm::dvec2((dy.y * residual.x - dy.x * residual.y) / det, (-dx.y * residual.x + dx.x * residual.y) / det);
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return false;
  }
  return false;
}

bool LensDistortion::Monotonic(double r2) const {
  if (model == DistortionModel::kNone) return true;
  if (!(r2 >= 0.0) || !std::isfinite(r2)) return false;
  // d/dr [r (1 + k1 r² + k2 r⁴ + k3 r⁶)] = f(s) = 1 + 3 k1 s + 5 k2 s² + 7 k3 s³
  // with s = r². The mapping is one-to-one out to r² only if f > 0 on all of
  // [0, r²] (a lens with k1 < 0 < k2 folds back and unfolds again): f(0) = 1,
  // so check f at r² and at its interior extrema, the roots of
  // f'(s) = 3 k1 + 10 k2 s + 21 k3 s².
  const auto f = [&](double s) { return 1.0 + 3.0 * k1 * s + 5.0 * k2 * s * s + 7.0 * k3 * s * s * s; };
  if (!(f(r2) > 0.0)) return false;
  const double a = 21.0 * k3, b = 10.0 * k2, c = 3.0 * k1;
  std::vector<double> extrema;
  if (std::abs(a) < 1e-300) {
    if (std::abs(b) > 1e-300) extrema.push_back(-c / b);
  } else {
    const double disc = b * b - 4.0 * a * c;
    if (disc >= 0.0) {
      const double q = std::sqrt(disc);
      extrema.push_back((-b + q) / (2.0 * a));
      extrema.push_back((-b - q) / (2.0 * a));
    }
  }
  for (double s : extrema) {
    if (s > 0.0 && s < r2 && !(f(s) > 0.0)) return false;
  }
  return true;
}

glm::dvec2 EquirectangularPixel(const glm::dvec3& d, int width, int height) {
  const double azimuth = std::atan2(d.y, d.x);                         // (−π, π], 0 along +x
  const double elevation = std::atan2(d.z, std::hypot(d.x, d.y));      // [−π/2, π/2]
  double u = (kPi - azimuth) / (2.0 * kPi) * width;
  if (u >= width) u -= width;  // azimuth −π: the seam, column 0
  // Straight down is v = H, the bottom edge: kept inside [0, H).
  const double v = std::min((0.5 * kPi - elevation) / kPi * height, std::nextafter(static_cast<double>(height), 0.0));
  return {u, v};
}

glm::dvec3 EquirectangularDirection(double u, double v, int width, int height) {
  const double azimuth = kPi - u / width * 2.0 * kPi;
  const double elevation = 0.5 * kPi - v / height * kPi;
  const double c = std::cos(elevation);
  return {c * std::cos(azimuth), c * std::sin(azimuth), std::sin(elevation)};
}

bool Camera::Project(const glm::dvec3& world_point, int image_width, int image_height, glm::dvec2* pixel) const {
  GF_CHECK(pixel != nullptr);
  GF_CHECK(image_width > 0 && image_height > 0);
  const glm::dvec3 d = world_point - position;
  if (model == CameraModel::kOmnidirectional) {
    const double length = glm::length(d);
    if (!(length > 0.0) || !std::isfinite(length)) return false;
    *pixel = EquirectangularPixel(d / length, image_width, image_height);
    return true;
  }
  // glm is column-major, so this is the ordinary matrix-vector product R·d.
  const glm::dvec3 x_cam = world_to_camera * d;
  if (!(x_cam.z > 0.0)) return false;  // behind (or in the plane of) the camera, or NaN
  const glm::dvec2 normalised(x_cam.x / x_cam.z, x_cam.y / x_cam.z);
  const LensDistortion& lens = intrinsics.distortion;
  if (!lens.Monotonic(normalised.x * normalised.x + normalised.y * normalised.y)) return false;
  const glm::dvec2 distorted = lens.Distort(normalised);
  const double sx = static_cast<double>(image_width) / intrinsics.width;
  const double sy = static_cast<double>(image_height) / intrinsics.height;
  const double u = (intrinsics.fx * distorted.x + intrinsics.cx) * sx;
  const double v = (intrinsics.fy * distorted.y + intrinsics.cy) * sy;
  // Written so that a NaN coordinate is outside.
  if (!(u >= 0.0 && u < image_width && v >= 0.0 && v < image_height)) return false;
  *pixel = {u, v};
  return true;
}

bool Camera::ProjectsInside(const glm::dvec3& world_point) const {
  if (model == CameraModel::kOmnidirectional) return true;
  glm::dvec2 pixel;
  return Project(world_point, intrinsics.width, intrinsics.height, &pixel);
}

bool Camera::PixelRay(double u, double v, int image_width, int image_height, glm::dvec3* unit_direction) const {
  GF_CHECK(unit_direction != nullptr);
  GF_CHECK(image_width > 0 && image_height > 0);
  if (model == CameraModel::kOmnidirectional) {
    *unit_direction = EquirectangularDirection(u, v, image_width, image_height);
    return true;
  }
  const double sx = static_cast<double>(image_width) / intrinsics.width;
  const double sy = static_cast<double>(image_height) / intrinsics.height;
  const glm::dvec2 distorted((u / sx - intrinsics.cx) / intrinsics.fx, (v / sy - intrinsics.cy) / intrinsics.fy);
  glm::dvec2 normalised;
  if (!intrinsics.distortion.Undistort(distorted, &normalised)) return false;
  // x_world = Rᵀ x_cam for a direction.
  *unit_direction = glm::normalize(glm::transpose(world_to_camera) * glm::dvec3(normalised, 1.0));
  return true;
}

}  // namespace gf
