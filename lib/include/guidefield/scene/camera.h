// guidefield — the cameras whose photographs texture the model.
//
// The paper uses omnidirectional photographs (a Ladybug3), which see every
// direction; a reconstruction from ordinary photos has pinhole cameras that
// see only what projects into their image. Both are described here; the
// quality metrics only need the centre and, for a pinhole, the projection.
#pragma once

#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

namespace gf {

enum class CameraModel { kOmnidirectional, kPinhole };

// Pinhole intrinsics in pixels (OpenCV / COLMAP convention: x right, y down,
// the camera looks along +z of its own frame, pixel centres at integer + 0.5
// measured from the image corner).
struct PinholeIntrinsics {
  double fx = 0.0, fy = 0.0;  // focal lengths, pixels
  double cx = 0.0, cy = 0.0;  // principal point, pixels
  int width = 0, height = 0;  // image size, pixels
};

struct Camera {
  std::string name;
  glm::dvec3 position{0.0};  // camera centre, metres
  CameraModel model = CameraModel::kOmnidirectional;
  // Pinhole only: rotation from world to camera frame (x_cam = R (x − position)).
  glm::dmat3 world_to_camera{1.0};
  PinholeIntrinsics intrinsics;  // pinhole only

  // True if the world point projects inside the image: always for an
  // omnidirectional camera; for a pinhole, in front of it and within
  // [0, width) × [0, height). Lens distortion is not modelled.
  bool ProjectsInside(const glm::dvec3& world_point) const;
};

// Reads {"cameras": [{"name": ..., "position": [x, y, z], "model":
// "omnidirectional"}, {"name": ..., "position": [...], "model": "pinhole",
// "rotation": [[r00, r01, r02], [r10, ...], [...]] (world to camera),
// "intrinsics": {"fx": ..., "fy": ..., "cx": ..., "cy": ..., "width": ...,
// "height": ...}}]}. "model" defaults to "omnidirectional". Unknown keys,
// missing positions, non-finite numbers, a rotation that is not orthonormal
// with determinant +1, non-positive focal lengths or image sizes, and an
// empty list are InputErrors naming the file and the camera.
std::vector<Camera> LoadCamerasJson(const std::string& path);

// Writes the format LoadCamerasJson reads.
void WriteCamerasJson(const std::string& path, const std::vector<Camera>& cameras);

// Imports a COLMAP text model: `directory`/cameras.txt and
// `directory`/images.txt. Each image becomes a pinhole camera with centre
// C = −Rᵀ t (R from the world-to-camera quaternion QW QX QY QZ, t = TX TY TZ).
// Camera models SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL, OPENCV are
// accepted; distortion parameters are read and ignored. Images are returned
// in the order of their IMAGE_ID. Malformed lines are InputErrors naming the
// file and line number.
std::vector<Camera> LoadColmapText(const std::string& directory);

}  // namespace gf
