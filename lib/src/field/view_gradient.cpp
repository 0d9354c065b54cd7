#include "view_gradient.h"

#include <cmath>

#include <glm/geometric.hpp>

#include "guidefield/raycast/raycaster.h"
#include "internal/check.h"

namespace gf::detail {
namespace {

struct Frame {
  float fx, fy, rx, ry;  // forward and right, x and y (both horizontal)
  float tx, ty;          // half extents of the image plane
  float da, db;          // pixel size on the image plane
  int width, height;
  float A(int i) const { return (static_cast<float>(i) + 0.5f) * da - tx; }
  float B(int j) const { return ty - (static_cast<float>(j) + 0.5f) * db; }
};

// The far pixel's hit lies on the near face's plane (one surface seen at a
// grazing angle, or a crease): then a depth jump is no occluder's edge.
bool OnNearPlane(const glm::vec3& n_near, const glm::vec3& d_near, float t_near, const glm::vec3& d_far,
                 float t_far) {
  const float nd_near = glm::dot(n_near, d_near), nd_far = glm::dot(n_near, d_far);
  if (nd_near * nd_far <= 0.0f) return false;
  const float t_on_plane = t_near * nd_near / nd_far;
  return std::fabs(t_on_plane - t_far) <= kSilhouetteDepthRatio * t_far;
}

}  // namespace

void PrepareFaceTerms(const float* phi_tilde, const float* face_normals, const float* face_centres,
                      const glm::dvec3& eye, const std::uint32_t* faces, std::size_t face_count, FaceTerms* terms) {
  constexpr float kMinPlaneDistanceM = 1e-3f;
  const glm::vec3 p(eye);
  for (std::size_t n = 0; n < face_count; ++n) {
    const std::uint32_t face = faces[n];
    const glm::vec3 normal(face_normals[3 * face], face_normals[3 * face + 1], face_normals[3 * face + 2]);
    const glm::vec3 centre(face_centres[3 * face], face_centres[3 * face + 1], face_centres[3 * face + 2]);
    float h = glm::dot(normal, p - centre);
    if (std::fabs(h) < kMinPlaneDistanceM) h = std::copysign(kMinPlaneDistanceM, h);
    FaceTerms& t = terms[face];
    t.phi_tilde = phi_tilde[face];
    const float scale = t.phi_tilde / h;
    t.plane_x = scale * normal.x;
    t.plane_y = scale * normal.y;
  }
}

void AccumulateViewGradient(const ViewGradientInput& in, int row_begin, int row_end, double* sums) {
  GF_CHECK(in.frame != nullptr && in.textures >= 1 && in.textures <= kMaxGradientTextures);
  const ViewFrame& vf = *in.frame;
  Frame fr;
  fr.fx = static_cast<float>(vf.forward.x);
  fr.fy = static_cast<float>(vf.forward.y);
  fr.rx = static_cast<float>(vf.right.x);
  fr.ry = static_cast<float>(vf.right.y);
  fr.tx = static_cast<float>(vf.half_extent_x);
  fr.ty = static_cast<float>(vf.half_extent_y);
  fr.width = vf.width;
  fr.height = vf.height;
  fr.da = 2.0f * fr.tx / static_cast<float>(fr.width);
  fr.db = 2.0f * fr.ty / static_cast<float>(fr.height);
  const glm::vec3 forward(vf.forward), right(vf.right), up(vf.up);
  const int slots = in.textures;
  const std::size_t width = static_cast<std::size_t>(fr.width);

  auto direction = [&](float a, float b) { return forward + a * right + b * up; };
  auto normal = [&](std::uint32_t face) {
    return glm::vec3(in.face_normals[3 * face], in.face_normals[3 * face + 1], in.face_normals[3 * face + 2]);
  };

  for (int j = row_begin; j < row_end; ++j) {
    const float b = fr.B(j);
    // Per-row partial sums in double, added to the caller's at the row's end.
    double row[3 * kMaxGradientTextures] = {};
    for (int i = 0; i < fr.width; ++i) {
      const std::size_t pixel = static_cast<std::size_t>(j) * width + static_cast<std::size_t>(i);
      const std::uint32_t face = in.face_ids[pixel];
      const float a = fr.A(i);
      if (face != kNoHit) {
        const float inv_t = 1.0f / in.depths[pixel];
        // Area term: φ̃ ∂ln ρ/∂(x, y, θ) = φ̃ (n/(n·(p − X)) + 3f/t, 3a).
        float gx = 3.0f * fr.fx * inv_t;
        float gy = 3.0f * fr.fy * inv_t;
        float gt = 3.0f * a;
        // Frustum border: −(v·ν)/(pixel size) where the pixel touches it.
        if (i == 0 || i == fr.width - 1) {
          const float edge_a = i == 0 ? -fr.tx : fr.tx;
          const float outward = i == 0 ? -1.0f : 1.0f;
          const float scale = -outward / fr.da;
          gx += scale * (edge_a * fr.fx - fr.rx) * inv_t;
          gy += scale * (edge_a * fr.fy - fr.ry) * inv_t;
          gt += scale * (1.0f + edge_a * edge_a);
        }
        if (j == 0 || j == fr.height - 1) {
          const float edge_b = j == 0 ? fr.ty : -fr.ty;
          const float outward = j == 0 ? 1.0f : -1.0f;
          const float scale = -outward / fr.db;
          gx += scale * edge_b * fr.fx * inv_t;  // u has no x or y component
          gy += scale * edge_b * fr.fy * inv_t;
          gt += scale * a * edge_b;
        }
        for (int s = 0; s < slots; ++s) {
          const FaceTerms& t = in.terms[s][face];
          row[3 * s + 0] += static_cast<double>(t.phi_tilde * gx + t.plane_x);
          row[3 * s + 1] += static_cast<double>(t.phi_tilde * gy + t.plane_y);
          row[3 * s + 2] += static_cast<double>(t.phi_tilde * gt);
        }
      }
      // Silhouettes with the right and the lower neighbour. The boundary
      // between the two pixels moves with the near depth; the far surface's
      // content with the far depth; only the far face's visible area changes.
      auto pair = [&](std::size_t other, bool horizontal) {
        const std::uint32_t face_other = in.face_ids[other];
        if (face == kNoHit || face_other == kNoHit) return;  // a miss's φ̃ is 0; no far term
        const float t_here = in.depths[pixel], t_other = in.depths[other];
        const bool here_near = t_here < t_other;
        const float t_near = here_near ? t_here : t_other, t_far = here_near ? t_other : t_here;
        if (!(t_far > (1.0f + kSilhouetteDepthRatio) * t_near)) return;
        const float a_other = horizontal ? fr.A(i + 1) : a;
        const float b_other = horizontal ? b : fr.B(j + 1);
        const glm::vec3 d_here = direction(a, b), d_other = direction(a_other, b_other);
        const std::uint32_t near_face = here_near ? face : face_other;
        if (OnNearPlane(normal(near_face), here_near ? d_here : d_other, t_near, here_near ? d_other : d_here,
                        t_far)) {
          return;
        }
        const std::uint32_t far_face = here_near ? face_other : face;
        const float inverse_depth_change = 1.0f / t_far - 1.0f / t_near;
        float gx, gy;
        if (horizontal) {
          // Boundary at a between the pixels; ν points from near to far:
          // +a if this (left) pixel is near.
          const float a_mid = a + 0.5f * fr.da;
          const float nu = here_near ? 1.0f : -1.0f;
          gx = nu * (a_mid * fr.fx - fr.rx) * inverse_depth_change / fr.da;
          gy = nu * (a_mid * fr.fy - fr.ry) * inverse_depth_change / fr.da;
        } else {
          // The lower pixel has the smaller b: ν = −b if this (upper) one is near.
          const float b_mid = b - 0.5f * fr.db;
          const float nu = here_near ? -1.0f : 1.0f;
          gx = nu * b_mid * fr.fx * inverse_depth_change / fr.db;
          gy = nu * b_mid * fr.fy * inverse_depth_change / fr.db;
        }
        for (int s = 0; s < slots; ++s) {
          const float phi = in.terms[s][far_face].phi_tilde;
          row[3 * s + 0] += static_cast<double>(phi * gx);
          row[3 * s + 1] += static_cast<double>(phi * gy);
        }
      };
      if (i + 1 < fr.width) pair(pixel + 1, true);
      if (j + 1 < fr.height) pair(pixel + width, false);
    }
    for (int k = 0; k < 3 * slots; ++k) sums[k] += row[k];
  }
}

}  // namespace gf::detail
