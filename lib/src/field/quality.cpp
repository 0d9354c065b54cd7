#include "guidefield/field/quality.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <xmmintrin.h>
#include <tbb/parallel_for.h>

#include "fast_acos.h"
#include "internal/check.h"
#include "internal/memory.h"

namespace gf {
namespace {

// Below this length (metres) a direction between two points is undefined.
constexpr double kDegenerateLengthM = 1e-12;

// Squared lengths below this (m²) are a point on top of another, in float.
constexpr float kDegenerateLength2 = 1e-20f;

// 1/√x for x > 0: the processor's estimate refined by one Newton step.
inline float InverseSqrt(float x) {
  const float estimate = _mm_cvtss_f32(_mm_rsqrt_ss(_mm_set_ss(x)));
  return estimate * (1.5f - 0.5f * x * estimate * estimate);
}

// Weight marking an invisible (face, camera) pair in the table.
constexpr float kInvisibleWeight = -1.0f;

}  // namespace

double ClampedAcos(double cosine) { return std::acos(std::clamp(cosine, -1.0, 1.0)); }

double AngleBetween(const glm::dvec3& a, const glm::dvec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

double FaceQuality(Metric metric, const glm::dvec3& face_centre, const glm::dvec3& face_normal,
                   const glm::dvec3& camera_position, const glm::dvec3& viewpoint, bool visible,
                   double c_invisible) {
  if (!visible) return c_invisible;
  const glm::dvec3 to_face_c = face_centre - camera_position;
  const double length_c = glm::length(to_face_c);
  // A camera on the face centre cannot see the face (visibility says so);
  // if asked anyway, treat it as head-on.
  const glm::dvec3 v_c = length_c > kDegenerateLengthM ? to_face_c / length_c : -face_normal;
  const glm::dvec3 to_face_v = face_centre - viewpoint;
  const double length_v = glm::length(to_face_v);
  // A viewpoint on the face centre: defined as viewing it head-on (−n), the
  // same convention as the kernel.
  const glm::dvec3 v_v = length_v > kDegenerateLengthM ? to_face_v / length_v : -face_normal;
  // acos(v̂_c·v̂_v) as atan2(|v̂_c × v̂_v|, v̂_c·v̂_v): the same angle, but
  // exact at the cusp (viewpoint on a camera) where acos(1 − ε) is not.
  const double angle = AngleBetween(v_c, v_v);  // Eq. 1
  if (metric == Metric::kUlr) return angle;
  return angle * AngleBetween(-face_normal, v_c);  // Eq. 2
}

QualityTable::QualityTable(const Scene& scene, const VisibilityTable& visibility, Metric metric,
                           double c_invisible)
    : face_count_(scene.GetMesh().FaceCount()),
      camera_count_(scene.Cameras().size()),
      padded_cameras_((camera_count_ + kLanes - 1) / kLanes * kLanes),
      metric_(metric),
      c_invisible_(c_invisible),
      face_centres_(scene.GetMesh().FaceCentres()),
      face_normals_(scene.GetMesh().FaceNormals()),
      face_centres_f_(3 * face_count_),
      face_normals_f_(3 * face_count_),
      camera_x_(padded_cameras_, 0.0f),
      camera_y_(padded_cameras_, 0.0f),
      camera_z_(padded_cameras_, 0.0f),
      block_begin_(face_count_ + 1, 0) {
  GF_CHECK_EQ(visibility.FaceCount(), face_count_);
  GF_CHECK_EQ(visibility.CameraCount(), camera_count_);
  const auto& cameras = scene.Cameras();
  for (std::size_t c = 0; c < camera_count_; ++c) {
    camera_x_[c] = static_cast<float>(cameras[c].position.x);
    camera_y_[c] = static_cast<float>(cameras[c].position.y);
    camera_z_[c] = static_cast<float>(cameras[c].position.z);
  }
  // Which blocks each face needs: those holding a camera that sees it.
  for (std::size_t k = 0; k < face_count_; ++k) {
    const std::uint32_t* seen = visibility.VisibleCameras(k);
    std::size_t blocks = 0;
    std::uint32_t last = ~0u;
    for (std::size_t i = 0; i < visibility.VisibleCameraCount(k); ++i) {
      const std::uint32_t block = seen[i] / kLanes;
      if (block != last) ++blocks, last = block;
    }
    block_begin_[k + 1] = block_begin_[k] + blocks;
  }
  const std::size_t blocks = block_begin_[face_count_];
  RequireMemory(blocks * (sizeof(block_camera_[0]) + kLanes * sizeof(weights_[0])),
                "the quality table (" + std::to_string(face_count_) + " faces x " + std::to_string(camera_count_) +
                    " cameras, " + std::to_string(blocks) + " blocks of " + std::to_string(kLanes) + " stored)");
  block_camera_.resize(blocks);
  dense_ = block_camera_.size() == face_count_ * (padded_cameras_ / kLanes);
  weights_.assign(block_camera_.size() * kLanes, kInvisibleWeight);
  tbb::parallel_for(std::size_t(0), face_count_, [&](std::size_t k) {
    face_centres_f_[3 * k + 0] = static_cast<float>(face_centres_[k].x);
    face_centres_f_[3 * k + 1] = static_cast<float>(face_centres_[k].y);
    face_centres_f_[3 * k + 2] = static_cast<float>(face_centres_[k].z);
    for (int axis = 0; axis < 3; ++axis) face_normals_f_[3 * k + axis] = static_cast<float>(face_normals_[k][axis]);
    const std::uint32_t* seen = visibility.VisibleCameras(k);
    std::size_t j = block_begin_[k];
    for (std::size_t i = 0; i < visibility.VisibleCameraCount(k); ++i) {
      const std::uint32_t c = seen[i];
      const std::uint32_t camera0 = c / kLanes * kLanes;
      if (j == block_begin_[k] || block_camera_[j - 1] != camera0) block_camera_[j++] = camera0;
      // The second factor of Eq. 2 does not depend on the viewpoint.
      const glm::dvec3 v_c = glm::normalize(face_centres_[k] - cameras[c].position);
      weights_[(j - 1) * kLanes + (c - camera0)] =
          metric == Metric::kUlr ? 1.0f : static_cast<float>(AngleBetween(-face_normals_[k], v_c));
    }
    GF_CHECK_EQ(j, block_begin_[k + 1]);
  });
}

std::size_t QualityTable::MemoryBytes() const {
  return block_begin_.capacity() * sizeof(std::uint64_t) + block_camera_.capacity() * sizeof(std::uint32_t) +
         weights_.capacity() * sizeof(float) + (face_centres_f_.capacity() + face_normals_f_.capacity()) * sizeof(float);
}

float QualityTable::Weight(std::size_t face, std::size_t camera) const {
  const std::size_t begin = block_begin_[face], end = block_begin_[face + 1];
  const std::uint32_t camera0 = static_cast<std::uint32_t>(camera / kLanes * kLanes);
  // Every block stored (a camera of each sees the face): block b is entry b.
  if (dense_ || end - begin == padded_cameras_ / kLanes) return weights_[(begin + camera0 / kLanes) * kLanes + camera % kLanes];
  const std::uint32_t* first = block_camera_.data() + begin;
  const std::uint32_t* last = block_camera_.data() + end;
  const std::uint32_t* found = std::lower_bound(first, last, camera0);
  if (found == last || *found != camera0) return kInvisibleWeight;
  return weights_[static_cast<std::size_t>(found - block_camera_.data()) * kLanes + camera % kLanes];
}

glm::dvec3 QualityTable::ViewDirection(std::size_t face, const glm::dvec3& viewpoint) const {
  const glm::dvec3 to_face = face_centres_[face] - viewpoint;
  const double length = glm::length(to_face);
  return length > kDegenerateLengthM ? to_face / length : -face_normals_[face];
}

double QualityTable::Quality(std::size_t face, std::size_t camera, const glm::dvec3& viewpoint) const {
  GF_CHECK_LT(face, face_count_);
  GF_CHECK_LT(camera, camera_count_);
  const float w = Weight(face, camera);
  if (w < 0.0f) return c_invisible_;
  const glm::dvec3 v = ViewDirection(face, viewpoint);
  const glm::vec3 b(v);
  const glm::vec3 to_face(face_centres_f_[3 * face] - camera_x_[camera],
                          face_centres_f_[3 * face + 1] - camera_y_[camera],
                          face_centres_f_[3 * face + 2] - camera_z_[camera]);
  const glm::vec3 a = to_face / std::sqrt(glm::dot(to_face, to_face));
  return static_cast<double>(detail::AngleBetweenUnit(glm::dot(a, b), glm::dot(a - b, a - b), glm::dot(a + b, a + b)) * w);
}

void QualityTable::QualityAndEyeGradient(const glm::dvec3& viewpoint, std::size_t camera,
                                         const std::uint32_t* faces, const std::uint32_t* weights,
                                         std::size_t face_count, float* phi_tilde, std::size_t phi_tilde_stride,
                                         double eye_gradient[2]) const {
  GF_CHECK_LT(camera, camera_count_);
  const float camera_x = camera_x_[camera], camera_y = camera_y_[camera], camera_z = camera_z_[camera];
  const float c_invisible = static_cast<float>(c_invisible_);
  double gx = 0.0, gy = 0.0;
  const glm::vec3 eye(viewpoint);
  // The faces come in index order but sparse: fetch their block lists and
  // centres a few faces ahead, as the value kernel does (the table is far
  // beyond the caches).
  constexpr std::size_t kPrefetchDistance = 8;
  for (std::size_t n = 0; n < face_count; ++n) {
    if (n + kPrefetchDistance < face_count) {
      const std::size_t ahead = faces[n + kPrefetchDistance];
      _mm_prefetch(reinterpret_cast<const char*>(block_begin_.data() + ahead), _MM_HINT_T0);
      _mm_prefetch(reinterpret_cast<const char*>(face_centres_f_.data() + 3 * ahead), _MM_HINT_T0);
    }
    // Branch-free but for the degenerate eye-on-centre case: whether the
    // camera sees the face follows no pattern the predictor could learn.
    const std::uint32_t face = faces[n];
    const float w = Weight(face, camera);
    const bool visible = w >= 0.0f;
    const glm::vec3 centre(face_centres_f_[3 * face], face_centres_f_[3 * face + 1], face_centres_f_[3 * face + 2]);
    const glm::vec3 to_face_v = centre - eye;
    const float length2_v = glm::dot(to_face_v, to_face_v);
    if (!(length2_v > kDegenerateLength2)) {
      // The eye on the face centre: seen head-on (−n), no direction to move.
      phi_tilde[face * phi_tilde_stride] = visible ? static_cast<float>(Quality(face, camera, viewpoint) - c_invisible_) : 0.0f;
      continue;
    }
    // Reciprocal square roots refined by one Newton step (relative error
    // ~1e−7) instead of square roots and divisions.
    const float inverse_length_v = InverseSqrt(length2_v);
    const glm::vec3 b = to_face_v * inverse_length_v;
    const glm::vec3 to_face(centre.x - camera_x, centre.y - camera_y, centre.z - camera_z);
    const glm::vec3 a = to_face * InverseSqrt(glm::dot(to_face, to_face));
    const float cosine = glm::dot(a, b);
    // detail::AngleBetweenUnit, with selects instead of branches.
    const bool obtuse = cosine < 0.0f;
    const glm::vec3 m = obtuse ? a + b : a - b;
    const float one_minus = std::max(0.5f * glm::dot(m, m), 0.0f);
    const float r = _mm_cvtss_f32(_mm_sqrt_ss(_mm_set_ss(one_minus))) *
                    detail::AcosPolynomial(std::min(std::fabs(cosine), 1.0f));
    const float angle = obtuse ? detail::kPiF - r : r;
    phi_tilde[face * phi_tilde_stride] = visible ? angle * w - c_invisible : 0.0f;
    const glm::vec3 normal_to_both = glm::cross(a, b);
    const float sine2 = glm::dot(normal_to_both, normal_to_both);
    // Below this the direction of steepest ascent is lost in rounding: the cusp.
    constexpr float kCuspSine2 = 1e-12f;
    const bool moves = visible && sine2 > kCuspSine2;
    const float scale = moves ? w * inverse_length_v * InverseSqrt(std::max(sine2, kCuspSine2)) : 0.0f;
    const glm::vec3 ascent = (a - cosine * b) * scale;
    gx += static_cast<double>(ascent.x) * weights[n];
    gy += static_cast<double>(ascent.y) * weights[n];
  }
  eye_gradient[0] += gx;
  eye_gradient[1] += gy;
}

}  // namespace gf
