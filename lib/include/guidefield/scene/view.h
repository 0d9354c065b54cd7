// guidefield — the visitor's virtual camera: resolution, field of view, and
// the ray through each pixel.
//
// A pose (x, y, θ) puts the eye at (x, y, eye_height) looking along
// f = (cos θ, sin θ, 0), with r = (sin θ, −cos θ, 0) to the right and
// u = (0, 0, 1) up: no roll, no pitch (Sect. 4.1). Pixel (i, j) of W × H, with
// j = 0 the top row, looks along
//   f + ((i + ½)/W·2 − 1)·t_x·r + (1 − (j + ½)/H·2)·t_y·u,
// with t = tan(fov/2) on the fov axis and the other half-extent scaled by the
// aspect W/H.
#pragma once

#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "guidefield/core/pose.h"
#include "guidefield/scene/camera.h"

namespace gf {

enum class FovAxis { kHorizontal, kVertical };

// The largest image guidefield casts: each side at most kMaxImageSide
// pixels and at most kMaxImagePixels in all (4096 × 4096; a view holds about
// 60 bytes per pixel in rays, hits and qualities, so this is ~1 GB, where the
// 16384 × 16384 the sides allow would be 16 GB).
inline constexpr int kMaxImageSide = 16384;
inline constexpr long long kMaxImagePixels = 4096LL * 4096LL;

// Throws InputError naming `context` ("view", "--width/--height") unless
// width and height are in [1, kMaxImageSide] and width × height ≤
// kMaxImagePixels.
void RequireImageSize(long long width, long long height, const std::string& context);

struct ViewSettings {
  int width = 160;            // pixels
  int height = 120;           // pixels
  double fov_deg = 70.0;      // degrees, along fov_axis; the paper's 70°
  FovAxis fov_axis = FovAxis::kHorizontal;

  // Throws InputError naming `context` if the size is refused by
  // RequireImageSize or the field of view is not in (0, 179] degrees.
  void Validate(const std::string& context) const;
};

// The eye and the (unnormalised) direction of every pixel's ray.
struct ViewFrame {
  glm::dvec3 eye{0.0};      // metres
  glm::dvec3 forward{0.0};  // unit
  glm::dvec3 right{0.0};    // unit
  glm::dvec3 up{0.0};       // unit
  double half_extent_x = 0.0;  // tan of the horizontal half angle
  double half_extent_y = 0.0;  // tan of the vertical half angle
  int width = 0;
  int height = 0;

  // Direction of pixel (i, j); not normalised (|d| ≥ 1).
  glm::dvec3 PixelDirection(int i, int j) const {
    const double a = ((i + 0.5) / width * 2.0 - 1.0) * half_extent_x;
    const double b = (1.0 - (j + 0.5) / height * 2.0) * half_extent_y;
    return forward + a * right + b * up;
  }
};

ViewFrame MakeViewFrame(const Pose& pose, double eye_height_m, const ViewSettings& view);

// The visitor's view at `pose` as a pinhole camera: x right, y down, z along
// the view direction, the principal point at the image centre and the focal
// lengths W/(2·half_extent_x), H/(2·half_extent_y), so that pixel (i, j)'s
// ray is ViewFrame::PixelDirection(i, j) (to rounding). Its name is "view".
Camera PoseCamera(const Pose& pose, double eye_height_m, const ViewSettings& view);

// A general view: the ray through the centre of every pixel of a
// width × height image of `camera` (any position and rotation, pinhole with
// its lens distortion, or equirectangular), for views that are not a
// visitor's (x, y, θ) — a held-out photograph, a panorama.
struct CameraRays {
  glm::dvec3 eye{0.0};  // metres
  int width = 0;
  int height = 0;
  // Unit direction of pixel (i, j) at 3·(j·width + i), row 0 at the top;
  // (0, 0, 0) where the lens model has no ray (such a pixel is never cast
  // and counts as seeing nothing).
  std::vector<float> directions;
};

// Throws InputError naming `context` if the size is refused by
// RequireImageSize or the camera position is not finite.
CameraRays MakeCameraRays(const Camera& camera, int width, int height, const std::string& context = "view");

}  // namespace gf
