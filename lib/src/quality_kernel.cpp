// The hot loop of Φ (Eq. 3): for every distinct face a view sees, Eq. 1 or
// Eq. 2 for every camera, weighted by the face's pixel count.
//
// AVX2 + FMA with intrinsics, eight cameras per instruction; a scalar loop
// with the same formula where the processor lacks them. GCC does not
// vectorise the scalar form by itself (std::min/max by reference, errno from
// sqrt, NaN-safe selects), hence the intrinsics. Both paths accumulate in
// double, face by face in the order given, so the sum does not depend on
// how the caller split the work.
#include <immintrin.h>

#include <cmath>

#include <glm/geometric.hpp>

#include "fast_acos.h"
#include "guidefield/check.h"
#include "guidefield/quality.h"

namespace gf {
namespace {

constexpr int kLanes = QualityTable::kLanes;

__attribute__((target("avx2,fma"))) void AccumulateAvx2(const float* table, std::size_t floats_per_face,
                                                         std::size_t blocks, const float* view_dirs,
                                                         const std::uint32_t* faces,
                                                         const std::uint32_t* weights, std::size_t count,
                                                         float c_invisible, double* sums) {
  const __m256 half = _mm256_set1_ps(0.5f);
  const __m256 one = _mm256_set1_ps(1.0f);
  const __m256 zero = _mm256_setzero_ps();
  const __m256 pi = _mm256_set1_ps(detail::kPiF);
  const __m256 sign_mask = _mm256_set1_ps(-0.0f);
  const __m256 c_inv = _mm256_set1_ps(c_invisible);
  __m256 p[8];
  for (int i = 0; i < 8; ++i) p[i] = _mm256_set1_ps(detail::kAcosP[i]);
  for (std::size_t n = 0; n < count; ++n) {
    const float* face = table + faces[n] * floats_per_face;
    const __m256 vx = _mm256_set1_ps(view_dirs[3 * n + 0]);
    const __m256 vy = _mm256_set1_ps(view_dirs[3 * n + 1]);
    const __m256 vz = _mm256_set1_ps(view_dirs[3 * n + 2]);
    const __m256d weight = _mm256_set1_pd(static_cast<double>(weights[n]));
    for (std::size_t b = 0; b < blocks; ++b) {
      const float* block = face + b * 4 * kLanes;
      const __m256 cx = _mm256_loadu_ps(block);
      const __m256 cy = _mm256_loadu_ps(block + kLanes);
      const __m256 cz = _mm256_loadu_ps(block + 2 * kLanes);
      const __m256 w = _mm256_loadu_ps(block + 3 * kLanes);
      const __m256 d = _mm256_fmadd_ps(cz, vz, _mm256_fmadd_ps(cy, vy, _mm256_mul_ps(cx, vx)));
      const __m256 mx = _mm256_sub_ps(cx, vx), my = _mm256_sub_ps(cy, vy), mz = _mm256_sub_ps(cz, vz);
      const __m256 px = _mm256_add_ps(cx, vx), py = _mm256_add_ps(cy, vy), pz = _mm256_add_ps(cz, vz);
      const __m256 hm = _mm256_fmadd_ps(mz, mz, _mm256_fmadd_ps(my, my, _mm256_mul_ps(mx, mx)));
      const __m256 hp = _mm256_fmadd_ps(pz, pz, _mm256_fmadd_ps(py, py, _mm256_mul_ps(px, px)));
      const __m256 obtuse = _mm256_cmp_ps(d, zero, _CMP_LT_OQ);
      const __m256 ax = _mm256_min_ps(_mm256_andnot_ps(sign_mask, d), one);
      const __m256 t = _mm256_max_ps(_mm256_mul_ps(half, _mm256_blendv_ps(hm, hp, obtuse)), zero);
      __m256 poly = p[7];
      for (int i = 6; i >= 0; --i) poly = _mm256_fmadd_ps(poly, ax, p[i]);
      const __m256 r = _mm256_mul_ps(_mm256_sqrt_ps(t), poly);
      const __m256 angle = _mm256_blendv_ps(r, _mm256_sub_ps(pi, r), obtuse);  // Eq. 1
      const __m256 invisible = _mm256_cmp_ps(w, zero, _CMP_LT_OQ);
      const __m256 phi = _mm256_blendv_ps(_mm256_mul_ps(angle, w), c_inv, invisible);  // Eq. 2
      double* sum = sums + b * kLanes;
      const __m256d lo = _mm256_cvtps_pd(_mm256_castps256_ps128(phi));
      const __m256d hi = _mm256_cvtps_pd(_mm256_extractf128_ps(phi, 1));
      _mm256_storeu_pd(sum, _mm256_fmadd_pd(lo, weight, _mm256_loadu_pd(sum)));
      _mm256_storeu_pd(sum + 4, _mm256_fmadd_pd(hi, weight, _mm256_loadu_pd(sum + 4)));
    }
  }
}

void AccumulateScalar(const float* table, std::size_t floats_per_face, std::size_t blocks,
                      const float* view_dirs, const std::uint32_t* faces, const std::uint32_t* weights,
                      std::size_t count, float c_invisible, double* sums) {
  for (std::size_t n = 0; n < count; ++n) {
    const float* face = table + faces[n] * floats_per_face;
    const float vx = view_dirs[3 * n + 0], vy = view_dirs[3 * n + 1], vz = view_dirs[3 * n + 2];
    const double weight = static_cast<double>(weights[n]);
    for (std::size_t b = 0; b < blocks; ++b) {
      const float* block = face + b * 4 * kLanes;
      for (int lane = 0; lane < kLanes; ++lane) {
        const float cx = block[lane], cy = block[kLanes + lane], cz = block[2 * kLanes + lane];
        const float w = block[3 * kLanes + lane];
        const float d = std::fma(cz, vz, std::fma(cy, vy, cx * vx));
        const float mx = cx - vx, my = cy - vy, mz = cz - vz;
        const float px = cx + vx, py = cy + vy, pz = cz + vz;
        const float hm = std::fma(mz, mz, std::fma(my, my, mx * mx));
        const float hp = std::fma(pz, pz, std::fma(py, py, px * px));
        const float phi = w < 0.0f ? c_invisible : detail::AngleBetweenUnit(d, hm, hp) * w;
        sums[b * kLanes + lane] = std::fma(static_cast<double>(phi), weight, sums[b * kLanes + lane]);
      }
    }
  }
}

bool HasAvx2() {
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return has;
}

}  // namespace

void QualityTable::AccumulateViewQuality(const glm::dvec3& viewpoint, const std::uint32_t* faces,
                                         const std::uint32_t* weights, std::size_t face_count,
                                         double* sums) const {
  // v̂_v once per face (per-face work once per view), in float for the kernel.
  // Processed in chunks so the directions stay on the stack (no allocation).
  constexpr std::size_t kChunk = 256;
  float view_dirs[3 * kChunk];
  const std::size_t blocks = padded_cameras_ / kLanes;
  const float c_inv = static_cast<float>(c_invisible_);
  for (std::size_t start = 0; start < face_count; start += kChunk) {
    const std::size_t n = std::min(kChunk, face_count - start);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t face = faces[start + i];
      GF_CHECK_LT(face, face_count_);
      const glm::dvec3 v = ViewDirection(face, viewpoint);
      view_dirs[3 * i + 0] = static_cast<float>(v.x);
      view_dirs[3 * i + 1] = static_cast<float>(v.y);
      view_dirs[3 * i + 2] = static_cast<float>(v.z);
    }
    if (HasAvx2()) {
      AccumulateAvx2(data_.data(), FloatsPerFace(), blocks, view_dirs, faces + start, weights + start, n, c_inv,
                     sums);
    } else {
      AccumulateScalar(data_.data(), FloatsPerFace(), blocks, view_dirs, faces + start, weights + start, n,
                       c_inv, sums);
    }
  }
}

}  // namespace gf
