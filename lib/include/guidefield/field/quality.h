// guidefield — the rendering quality of one face seen from one viewpoint with
// one camera's texture (Sect. 3.3). Smaller is better; angles in radians.
//
//   v̂_v = normalize(c_k − p_v),   v̂_c = normalize(c_k − p_c)
//   Eq. 1 (ULR, Buehler et al.):  φ = acos(v̂_c·v̂_v)
//   Eq. 2 (proposed):             φ = acos(v̂_c·v̂_v) · acos(−n·v̂_c)
// A face the camera does not see gets C_invisible.
//
// FaceQuality is the plain double-precision definition (the reference). The
// QualityTable holds what does not depend on the viewpoint — one weight per
// (face, camera): the factor acos(−n·v̂_c) and visibility — and the kernel
// recomputes v̂_c from the face and camera centres, so that a view's
// evaluation costs one normalisation, one dot product and one acos per
// (face, camera).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "guidefield/raycast/visibility.h"
#include "guidefield/scene/scene.h"

namespace gf {

// acos with its argument clamped to [−1, 1], so rounding never makes a NaN.
double ClampedAcos(double cosine);

// The angle between unit vectors a and b, acos(a·b), computed as
// atan2(|a × b|, a·b) so that it stays accurate near 0 and π.
double AngleBetween(const glm::dvec3& a, const glm::dvec3& b);

// The reference definition of Eq. 1 / Eq. 2 for one face (centre, unit
// normal), one camera centre and one viewpoint. If `visible` is false the
// result is c_invisible. A viewpoint or camera exactly on the face centre
// gives angle 0 for the undefined direction (never a NaN).
double FaceQuality(Metric metric, const glm::dvec3& face_centre, const glm::dvec3& face_normal,
                   const glm::dvec3& camera_position, const glm::dvec3& viewpoint, bool visible,
                   double c_invisible);

// Per-(face, camera) constants for the vectorised kernel. What depends only
// on the face and the camera — visibility and, for Eq. 2, the factor
// acos(−n·v̂_c) — is precomputed: one float per pair, the weight w
// (acos(−n·v̂_c) for Eq. 2, 1 for Eq. 1, −1 marking an invisible pair whose
// quality is C_invisible). v̂_c itself is recomputed in the kernel from the
// face centre and the camera centres (which stay in L1): a view touches
// thousands of faces, and 4 bytes per pair instead of 16 is what keeps the
// kernel from waiting on memory.
//
// Cameras are taken in blocks of kLanes (the AVX-512 width); a face stores
// the blocks in which some camera sees it and nothing for the others, whose
// cameras all score C_invisible. On a room whose cameras see most of it that
// is the dense faces × cameras table; on a large site, where a face is seen by
// a few cameras taken one after another, it is a small part of it.
class QualityTable {
 public:
  // Cameras are padded to a multiple of this (the AVX-512 width).
  static constexpr int kLanes = 16;

  // `scene` must outlive the table (its face centres and normals are read,
  // not copied).
  QualityTable(const Scene& scene, const VisibilityTable& visibility, Metric metric, double c_invisible);

  std::size_t FaceCount() const { return face_count_; }
  std::size_t CameraCount() const { return camera_count_; }
  std::size_t PaddedCameraCount() const { return padded_cameras_; }
  double CInvisible() const { return c_invisible_; }
  Metric GetMetric() const { return metric_; }

  // Accumulates, for every camera c, sums[c] += weights[n] · φ(faces[n], c)
  // over the listed faces (pairs not stored: C_invisible), with v̂_v computed from `viewpoint`. `weights` is
  // the number of pixels that see each face; `sums` has PaddedCameraCount()
  // entries. Uses AVX-512, else AVX2 + FMA, when the processor has them
  // (checked once), else a scalar loop with the same formula. Accumulates in double, face by
  // face in the order given.
  void AccumulateViewQuality(const glm::dvec3& viewpoint, const std::uint32_t* faces,
                             const std::uint32_t* weights, std::size_t face_count, double* sums) const;

  // φ for one (face, camera) through the table, with the kernel's formula
  // (single precision, the fast arc cosine). Within 2e−6 of FaceQuality.
  double Quality(std::size_t face, std::size_t camera, const glm::dvec3& viewpoint) const;

  // For texture `camera` and each listed face: writes φ − C_invisible (the
  // kernel's formula in single precision, within 1e−5 of Quality) to
  // phi_tilde[face · phi_tilde_stride] (indexed by face, so that it can fill
  // one field of a per-face record), and adds Σ_n weights[n] · ∂φ(faces[n])/∂p_x
  // and ∂/∂p_y (per metre, p the viewpoint) to eye_gradient[0] and [1]: the
  // quality term of ∇Φ_c. Only v̂_v moves with the eye:
  //   ∂acos(v̂_c·v̂_v)/∂p = (v̂_c − (v̂_c·v̂_v) v̂_v) / (|c_k − p| · |v̂_c × v̂_v|),
  // taken as 0 on the cusp (v̂_v = v̂_c: the eye on a camera ray, where the
  // angle has a cone point and 0 is a subgradient). Invisible pairs have
  // φ̃ = 0 and no derivative.
  void QualityAndEyeGradient(const glm::dvec3& viewpoint, std::size_t camera, const std::uint32_t* faces,
                             const std::uint32_t* weights, std::size_t face_count, float* phi_tilde,
                             std::size_t phi_tilde_stride, double eye_gradient[2]) const;

  // Blocks of kLanes cameras stored (summed over faces), and the bytes the
  // table holds.
  std::size_t StoredBlockCount() const { return block_camera_.size(); }
  std::size_t MemoryBytes() const;

  // Unit face normals in single precision, x, y, z per face.
  const float* FaceNormalsFloat() const { return face_normals_f_.data(); }
  // Face centres in single precision, x, y, z per face.
  const float* FaceCentresFloat() const { return face_centres_f_.data(); }

 private:
  // v̂_v = normalize(c_k − viewpoint); −n_k if the viewpoint is on the centre.
  glm::dvec3 ViewDirection(std::size_t face, const glm::dvec3& viewpoint) const;
  // The weight of (face, camera): −1 if the camera does not see the face.
  float Weight(std::size_t face, std::size_t camera) const;

  std::size_t face_count_, camera_count_, padded_cameras_;
  Metric metric_;
  double c_invisible_;
  const std::vector<glm::dvec3>& face_centres_;  // the scene's mesh's
  const std::vector<glm::dvec3>& face_normals_;
  std::vector<float> face_centres_f_;  // x, y, z per face
  std::vector<float> face_normals_f_;  // x, y, z per face
  std::vector<float> camera_x_, camera_y_, camera_z_;  // padded to PaddedCameraCount()
  // Face k's blocks are [block_begin_[k], block_begin_[k + 1]); block j
  // covers cameras block_camera_[j] … + kLanes − 1 with weights
  // weights_[kLanes · j …].
  std::vector<std::uint64_t> block_begin_;
  bool dense_ = false;  // every face stores every block
  std::vector<std::uint32_t> block_camera_;
  std::vector<float> weights_;
};

}  // namespace gf
