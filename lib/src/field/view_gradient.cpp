#include "view_gradient.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "guidefield/raycast/raycaster.h"
#include "internal/check.h"

namespace gf::detail {
namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();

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

std::size_t CountFacePixels(const ViewFrame& frame, const std::uint32_t* face_ids, const float* depths,
                            std::uint32_t* pixels_per_face, std::uint64_t* seen_bits, FacePixelSums* sums_by_face) {
  const std::size_t width = static_cast<std::size_t>(frame.width);
  const std::size_t pixels = width * static_cast<std::size_t>(frame.height);
  std::size_t outside = 0;
  if (!sums_by_face) {
    for (std::size_t p = 0; p < pixels; ++p) {
      const std::uint32_t face = face_ids[p];
      if (face == kNoHit) {
        ++outside;
        continue;
      }
      ++pixels_per_face[face];
      seen_bits[face >> 6] |= std::uint64_t(1) << (face & 63);
    }
    return outside;
  }
  GF_CHECK(depths != nullptr);
  const float da = static_cast<float>(2.0 * frame.half_extent_x / frame.width);
  const float tx = static_cast<float>(frame.half_extent_x);
  for (std::size_t row_start = 0; row_start < pixels; row_start += width) {
    for (std::size_t i = 0; i < width; ++i) {
      const std::uint32_t face = face_ids[row_start + i];
      if (face == kNoHit) {
        ++outside;
        continue;
      }
      ++pixels_per_face[face];
      seen_bits[face >> 6] |= std::uint64_t(1) << (face & 63);
      FacePixelSums& sums = sums_by_face[face];
      sums.inverse_depth += 1.0f / depths[row_start + i];
      sums.a += (static_cast<float>(i) + 0.5f) * da - tx;
    }
  }
  return outside;
}

void AddAreaTerm(const ViewFrame& frame, const std::uint32_t* faces, const std::uint32_t* pixel_counts,
                 std::size_t face_count, const FacePixelSums* sums_by_face, int textures,
                 const FaceTerms* const* terms, double* out) {
  const double fx = frame.forward.x, fy = frame.forward.y;
  for (int s = 0; s < textures; ++s) {
    double gx = 0.0, gy = 0.0, gt = 0.0;
    for (std::size_t n = 0; n < face_count; ++n) {
      const std::uint32_t face = faces[n];
      const FaceTerms& t = terms[s][face];
      if (t.phi_tilde == 0.0f) continue;
      const FacePixelSums& sums = sums_by_face[face];
      const double count = pixel_counts[n];
      const double phi = t.phi_tilde;
      gx += phi * 3.0 * fx * sums.inverse_depth + count * t.plane_x;
      gy += phi * 3.0 * fy * sums.inverse_depth + count * t.plane_y;
      gt += phi * 3.0 * sums.a;
    }
    out[3 * s + 0] += gx;
    out[3 * s + 1] += gy;
    out[3 * s + 2] += gt;
  }
}

void PrepareFaceTerms(const float* face_normals, const float* face_centres, const glm::dvec3& eye,
                      const std::uint32_t* faces, std::size_t face_count, FaceTerms* terms) {
  constexpr float kMinPlaneDistanceM = 1e-3f;
  const glm::vec3 p(eye);
  for (std::size_t n = 0; n < face_count; ++n) {
    const std::uint32_t face = faces[n];
    const glm::vec3 normal(face_normals[3 * face], face_normals[3 * face + 1], face_normals[3 * face + 2]);
    const glm::vec3 centre(face_centres[3 * face], face_centres[3 * face + 1], face_centres[3 * face + 2]);
    float h = glm::dot(normal, p - centre);
    if (std::fabs(h) < kMinPlaneDistanceM) h = std::copysign(kMinPlaneDistanceM, h);
    FaceTerms& t = terms[face];
    const float scale = t.phi_tilde / h;
    t.plane_x = scale * normal.x;
    t.plane_y = scale * normal.y;
  }
}

void AccumulateBoundaryTerms(const ViewGradientInput& in, int row_begin, int row_end, double* sums) {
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
    const std::size_t row_start = static_cast<std::size_t>(j) * width;
    // Per-row partial sums in double, added to the caller's at the row's end.
    double row[3 * kMaxGradientTextures] = {};
    auto add = [&](std::uint32_t face, float gx, float gy, float gt) {
      for (int s = 0; s < slots; ++s) {
        const FaceTerms& t = in.terms[s][face];
        row[3 * s + 0] += static_cast<double>(t.phi_tilde * gx);
        row[3 * s + 1] += static_cast<double>(t.phi_tilde * gy);
        row[3 * s + 2] += static_cast<double>(t.phi_tilde * gt);
      }
    };
    // Frustum border: −φ̃ (v·ν)/(pixel size) where a pixel touches it.
    auto border = [&](int i, float edge_a, float edge_b, float scale_a, float scale_b) {
      const std::size_t pixel = row_start + static_cast<std::size_t>(i);
      const std::uint32_t face = in.face_ids[pixel];
      if (face == kNoHit) return;
      const float inv_t = 1.0f / in.depths[pixel];
      float gx = 0.0f, gy = 0.0f, gt = 0.0f;
      if (scale_a != 0.0f) {
        gx += scale_a * (edge_a * fr.fx - fr.rx) * inv_t;
        gy += scale_a * (edge_a * fr.fy - fr.ry) * inv_t;
        gt += scale_a * (1.0f + edge_a * edge_a);
      }
      if (scale_b != 0.0f) {
        gx += scale_b * edge_b * fr.fx * inv_t;  // u has no x or y component
        gy += scale_b * edge_b * fr.fy * inv_t;
        gt += scale_b * fr.A(i) * edge_b;
      }
      add(face, gx, gy, gt);
    };
    const bool top = j == 0, bottom = j == fr.height - 1;
    const float edge_b = top ? fr.ty : -fr.ty;
    const float scale_b = top ? -1.0f / fr.db : (bottom ? 1.0f / fr.db : 0.0f);
    if (top || bottom) {
      for (int i = 1; i + 1 < fr.width; ++i) border(i, 0.0f, edge_b, 0.0f, scale_b);
    }
    if (fr.width == 1) {
      // Both side borders through the one column.
      border(0, -fr.tx, edge_b, 1.0f / fr.da, scale_b);
      border(0, fr.tx, edge_b, -1.0f / fr.da, 0.0f);
    } else {
      border(0, -fr.tx, edge_b, 1.0f / fr.da, scale_b);
      border(fr.width - 1, fr.tx, edge_b, -1.0f / fr.da, scale_b);
    }
    // Silhouettes with the right and the lower neighbour. The boundary
    // between the two pixels moves with the near depth; the far surface's
    // content with the far depth; only the far face's visible area changes.
    // A miss has depth +inf and φ̃ = 0: no term.
    auto pair = [&](int i, std::size_t pixel, std::size_t other, bool horizontal) {
      const std::uint32_t face = in.face_ids[pixel], face_other = in.face_ids[other];
      const float t_here = in.depths[pixel], t_other = in.depths[other];
      const bool here_near = t_here < t_other;
      const float t_near = here_near ? t_here : t_other, t_far = here_near ? t_other : t_here;
      const float a = fr.A(i);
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
      add(far_face, gx, gy, 0.0f);
    };
    // The cheap test first: a depth jump between two hits.
    auto jump = [&](std::size_t p, std::size_t q) {
      const float t0 = in.depths[p], t1 = in.depths[q];
      const float lo = std::min(t0, t1), hi = std::max(t0, t1);
      return hi > (1.0f + kSilhouetteDepthRatio) * lo && hi < kInfinity;
    };
    for (int i = 0; i + 1 < fr.width; ++i) {
      const std::size_t pixel = row_start + static_cast<std::size_t>(i);
      if (jump(pixel, pixel + 1)) pair(i, pixel, pixel + 1, true);
    }
    if (j + 1 < fr.height) {
      for (int i = 0; i < fr.width; ++i) {
        const std::size_t pixel = row_start + static_cast<std::size_t>(i);
        if (jump(pixel, pixel + width)) pair(i, pixel, pixel + width, false);
      }
    }
    for (int k = 0; k < 3 * slots; ++k) sums[k] += row[k];
  }
}

}  // namespace gf::detail
