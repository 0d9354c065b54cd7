// Internal: the geometric part of the exact gradient of Φ_c (Eq. 3 in its
// continuum limit) from one view's cast — the area, frustum-border and
// silhouette terms of docs/method.md, "The gradient of Φ".
//
// Written over the surface instead of the image, Φ_c is
//   Φ_c = C_invisible + (1/A) Σ_k φ̃_c,k ∫_{V_k} ρ dA,   φ̃ = φ − C_invisible,
// with ρ = |n·(p − X)| / (f·(X − p))³ the image area per surface area and V_k
// the visible part of face k inside the frustum. φ̃ is constant per face (Eq. 1
// and 2 are evaluated at the face centre), so edges between faces do not move
// and only three things change Φ_c besides φ̃ itself:
//   area:       ∂ln ρ/∂p = (3f − n/(n·d)) / t,  ∂ln ρ/∂θ = 3a  (per pixel);
//   frustum:    content leaving or entering the image at its border,
//               −(1/A) ∮ φ̃ v·ν dl, with the image velocity v of a fixed point
//               (1 + a², ab) under yaw and ((a f − r), (b f − u)) / t under
//               translation;
//   silhouette: the far surface uncovered or covered at an occluder's edge,
//               (1/A) ∫ φ̃_far (v_far − v_near)·ν dl, translation only.
// Here d = f + a r + b u is the pixel's unnormalised direction and t its hit
// depth f·(X − p). The quality term Σ_k n_k ∂φ_c,k/∂p is the caller's.
#pragma once

#include <cstddef>
#include <cstdint>

#include <glm/vec3.hpp>

#include "guidefield/scene/view.h"

namespace gf::detail {

// Up to this many textures' gradients in one pass.
inline constexpr int kMaxGradientTextures = 3;

// Two neighbouring pixels see an occluder's edge when the far depth exceeds
// the near one by more than this fraction and the far hit is not on the near
// face's plane (a surface seen at a grazing angle also jumps in depth).
inline constexpr float kSilhouetteDepthRatio = 0.1f;

// What the pixel pass needs of a face, for one texture: φ̃ and the part of
// φ̃ · ∂ln ρ/∂p that is constant over a planar face,
//   φ̃ · n / (n·(p − X)) = φ̃ · n / (n·(p − c_k))   (X on the face's plane),
// so that a pixel adds only φ̃ · 3f / t.
struct alignas(16) FaceTerms {
  float phi_tilde = 0.0f;
  float plane_x = 0.0f;  // per metre
  float plane_y = 0.0f;
  float unused = 0.0f;
};

// What the area term needs of the pixels that see a face: Σ 1/t and Σ a
// over them (t the hit depth, a the horizontal image coordinate), summed in
// pixel order while the pixels are counted (one pass, no second scatter).
struct FacePixelSums {
  float inverse_depth = 0.0f;  // per metre
  float a = 0.0f;
};

// The pass over a view's pixels that Φ needs anyway: counts each face's
// pixels (pixels_per_face[face] += 1, its bit set in seen_bits, both indexed
// by face) and returns the number of misses. With `depths` and
// `sums_by_face` given (a gradient was asked for), also adds each hit to
// sums_by_face[face] in the same pass, so the faces are visited once.
std::size_t CountFacePixels(const ViewFrame& frame, const std::uint32_t* face_ids, const float* depths,
                            std::uint32_t* pixels_per_face, std::uint64_t* seen_bits, FacePixelSums* sums_by_face);

// The area term for the listed faces, added to out[3 s + q] in units of one
// pixel (q = x, y per metre, θ per radian):
//   Σ_k φ̃_k (3f Σ 1/t + n_k·count_k / (n·(p − c_k)),  3 Σ a).
void AddAreaTerm(const ViewFrame& frame, const std::uint32_t* faces, const std::uint32_t* pixel_counts,
                 std::size_t face_count, const FacePixelSums* sums_by_face, int textures,
                 const FaceTerms* const* terms, double* out);

// Fills the plane part of terms[face] for the listed faces from
// terms[face].phi_tilde (already set), unit normals and centres (x, y, z
// per face) and the eye. An eye within
// 1 mm of a face's plane sees it edge-on, where it covers no area: the
// plane part is then taken at 1 mm (finite, and such a face covers a sliver).
void PrepareFaceTerms(const float* face_normals, const float* face_centres, const glm::dvec3& eye,
                      const std::uint32_t* faces, std::size_t face_count, FaceTerms* terms);

struct ViewGradientInput {
  const ViewFrame* frame = nullptr;
  const std::uint32_t* face_ids = nullptr;  // per pixel, row-major; kNoHit for a miss
  const float* depths = nullptr;            // per pixel, f·(X − eye), metres
  const float* face_normals = nullptr;      // x, y, z per face (unit), for the silhouette test
  int textures = 0;                         // 1 .. kMaxGradientTextures
  // terms[s][face] for texture slot s (PrepareFaceTerms); read only for
  // faces some pixel sees.
  const FaceTerms* terms[kMaxGradientTextures] = {nullptr, nullptr, nullptr};
};

// Adds, for pixel rows [row_begin, row_end) and every texture slot s, the
// frustum-border and silhouette terms to sums[3 s + q] (q = x per metre,
// y per metre, θ per radian) in units of one pixel: ∂Φ_c/∂q gets them
// divided by W·H. A pixel's right and lower neighbours are its silhouette
// partners, so rows can be split among threads without a pair counted twice.
// Sums in pixel order within the rows: the result depends only on the rows.
void AccumulateBoundaryTerms(const ViewGradientInput& input, int row_begin, int row_end, double* sums);

}  // namespace gf::detail
