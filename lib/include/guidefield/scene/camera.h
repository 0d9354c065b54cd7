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
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace gf {

enum class CameraModel { kOmnidirectional, kPinhole };

// Lens distortion of a pinhole camera, in COLMAP's conventions (its
// SIMPLE_RADIAL, RADIAL and OPENCV models), on normalised image coordinates
// (x, y) = (X/Z, Y/Z) of the camera frame:
//   r² = x² + y²,  radial = k1·r² + k2·r⁴ + k3·r⁶
//   x_d = x + x·radial + 2·p1·x·y + p2·(r² + 2x²)
//   y_d = y + y·radial + 2·p2·x·y + p1·(r² + 2y²)
// SIMPLE_RADIAL is k1 alone (COLMAP's k), RADIAL k1 and k2, OPENCV k1, k2,
// p1, p2 and, from Metashape's Brown model, k3 (COLMAP's OPENCV has none).
enum class DistortionModel { kNone, kSimpleRadial, kRadial, kOpenCv };

struct LensDistortion {
  DistortionModel model = DistortionModel::kNone;
  double k1 = 0.0, k2 = 0.0;  // radial coefficients (unitless)
  double p1 = 0.0, p2 = 0.0;  // tangential coefficients (OPENCV only)
  double k3 = 0.0;            // sixth-order radial (OPENCV only; 0 in COLMAP models)

  // (x, y) → (x_d, y_d) by the formula above.
  glm::dvec2 Distort(const glm::dvec2& undistorted) const;
  // The inverse, by Newton's method on the 2 × 2 Jacobian (as COLMAP's
  // IterativeUndistortion). Returns false if it does not converge to 1e−10
  // within 100 steps (far outside the lens's valid field).
  bool Undistort(const glm::dvec2& distorted, glm::dvec2* undistorted) const;
  // True where the radial mapping r → r·(1 + k1 r² + k2 r⁴ + k3 r⁶) still increases,
  // i.e. the lens model is one-to-one out to radius² = r2. A polynomial lens
  // folds back beyond that radius, so points there are not in the photo even
  // if the polynomial maps them inside it.
  bool Monotonic(double r2) const;
};

// Equirectangular images of an omnidirectional camera (the paper's Ladybug3
// panoramas), in the world's axes: the image's horizontal centre looks along
// +x, u grows clockwise seen from above (toward −y, so the image is not
// mirrored seen from inside), the top row looks up (+z):
//   u = (π − atan2(d_y, d_x)) / (2π) · W,  v = (π/2 − asin(d_z)) / π · H
// for a unit direction d, in pixels with (0, 0) the top-left image corner
// (pixel centres at integer + ½). u wraps at W.
glm::dvec2 EquirectangularPixel(const glm::dvec3& unit_direction, int width, int height);
// The inverse: the unit direction through image point (u, v).
glm::dvec3 EquirectangularDirection(double u, double v, int width, int height);

// Pinhole intrinsics in pixels (OpenCV / COLMAP convention: x right, y down,
// the camera looks along +z of its own frame, pixel centres at integer + 0.5
// measured from the image corner).
struct PinholeIntrinsics {
  double fx = 0.0, fy = 0.0;  // focal lengths, pixels
  double cx = 0.0, cy = 0.0;  // principal point, pixels
  int width = 0, height = 0;  // image size, pixels
  LensDistortion distortion;
};

struct Camera {
  std::string name;
  glm::dvec3 position{0.0};  // camera centre, metres
  CameraModel model = CameraModel::kOmnidirectional;
  // Pinhole only: rotation from world to camera frame (x_cam = R (x − position)).
  glm::dmat3 world_to_camera{1.0};
  PinholeIntrinsics intrinsics;  // pinhole only
  // The photograph's file name, relative to the scene's photo folder (a
  // COLMAP image NAME, or cameras.json's "photo"); empty if none is known.
  std::string photo;

  // True if the world point projects inside the image: always for an
  // omnidirectional camera; for a pinhole, in front of it, within the lens
  // model's one-to-one radius, and inside [0, width) × [0, height) after
  // distortion.
  bool ProjectsInside(const glm::dvec3& world_point) const;

  // Where the world point appears in an image of this camera that is
  // image_width × image_height pixels. A pinhole camera's intrinsics are
  // scaled to that size (a photo resampled by s has f·s and c·s: pixel
  // corners scale, with (0, 0) the image corner); an omnidirectional camera's
  // image is equirectangular. Returns false (pixel untouched) if the point is
  // not in the image: behind the camera, past the lens's one-to-one radius,
  // or outside [0, W) × [0, H). Pixel centres are at integer + ½.
  bool Project(const glm::dvec3& world_point, int image_width, int image_height, glm::dvec2* pixel) const;

  // The unit world direction of the ray through image point (u, v) of an
  // image_width × image_height image (the inverse of Project). Returns false
  // if the lens model cannot be inverted there.
  bool PixelRay(double u, double v, int image_width, int image_height, glm::dvec3* unit_direction) const;
};

// Reads {"cameras": [{"name": ..., "position": [x, y, z], "model":
// "omnidirectional"}, {"name": ..., "position": [...], "model": "pinhole",
// "rotation": [[r00, r01, r02], [r10, ...], [...]] (world to camera),
// "intrinsics": {"fx": ..., "fy": ..., "cx": ..., "cy": ..., "width": ...,
// "height": ..., "distortion": {"model": "simple_radial" | "radial" |
// "opencv", "k1": ..., "k2": ..., "p1": ..., "p2": ...}}}]}; any camera may
// name its "photo" (a file name). "model" defaults to "omnidirectional";
// "distortion" to none. Unknown keys,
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
// accepted, with their distortion. Each camera's `photo` is the image NAME.
// Images are returned in the order of their IMAGE_ID. Malformed lines are
// InputErrors naming the file and line number.
std::vector<Camera> LoadColmapText(const std::string& directory);

// Imports a COLMAP binary model: `directory`/cameras.bin and images.bin
// (COLMAP's own layout), with the same cameras, order and checks as the text
// reader; a truncated or corrupt file is an InputError naming it.
std::vector<Camera> LoadColmapBinary(const std::string& directory);

// A COLMAP model folder, text (cameras.txt, images.txt; preferred when both
// are there) or binary (cameras.bin, images.bin). Throws InputError if
// `directory` is one of those files rather than their folder, or holds none.
std::vector<Camera> LoadColmapModel(const std::string& directory);

// Imports an Agisoft Metashape cameras.xml (File > Export > Cameras): its
// one chunk's aligned cameras (those with a <transform>, in file order), in
// the chunk's world frame (its <transform>: rotation, translation, scale).
// Frame sensors become pinhole cameras (f or fx, fy; cx, cy offsets from the
// image centre; k1, k2, k3, p1, p2), spherical sensors omnidirectional ones
// (omnidirectional cameras here are world-aligned: a spherical camera turned
// in the world is an error). Cameras in <group> folders are read too.
// Each camera's name and photo are its label. Other sensor types, other
// calibration terms (k4, p3, p4, b1, b2), malformed XML and non-rotations
// are InputErrors naming the file and line.
std::vector<Camera> LoadMetashapeXml(const std::string& path);

// Writes a COLMAP text model (cameras.txt, images.txt with empty POINTS2D
// lines, an empty points3D.txt) of pinhole cameras: one COLMAP camera per
// image (PINHOLE, or SIMPLE_RADIAL / RADIAL / OPENCV with their distortion),
// IMAGE_ID and CAMERA_ID 1, 2, … in list order, NAME the camera's photo (its
// name if it has none). Throws InputError for an omnidirectional camera (COLMAP
// has no such model), RuntimeFailure if a file cannot be written.
void WriteColmapText(const std::string& directory, const std::vector<Camera>& cameras);

}  // namespace gf
