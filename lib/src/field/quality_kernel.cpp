// The hot loop of Φ (Eq. 3): for every distinct face a view sees, Eq. 1 or
// Eq. 2 for every camera, weighted by the face's pixel count.
//
// AVX2 + FMA with intrinsics, eight cameras per instruction; a scalar loop
// with the same formula where the processor lacks them. GCC does not
// vectorise the scalar form by itself (std::min/max by reference, errno from
// sqrt, NaN-safe selects), hence the intrinsics. Both paths accumulate in
// double, face by face in the order given, so the sum does not depend on
// how the caller split the work.
// GCC 12's AVX-512 headers trip -Wmaybe-uninitialized on their own
// _mm512_undefined_* helpers; the warning is theirs, not ours.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>

#include <atomic>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

#include "fast_acos.h"
#include "guidefield/field/quality.h"
#include "internal/check.h"
#include "quality_kernel.h"

namespace gf {
namespace {

constexpr int kLanes = QualityTable::kLanes;

// What the kernels read: per-face centres and stored blocks, camera centres.
struct KernelInput {
  const float* centres;               // x, y, z per face
  const std::uint64_t* block_begin;   // face k's blocks: [block_begin[k], block_begin[k + 1])
  const std::uint32_t* block_camera;  // first camera of each stored block
  const float* weights;               // kLanes per stored block
  const float* camera_x;              // padded
  const float* camera_y;
  const float* camera_z;
  std::size_t padded_cameras;
  float c_invisible;
  bool dense;  // every face stores every block: face k's blocks start at k · blocks
};

// The stored blocks of `face`: [*first, *end). Dense tables need no lookup.
inline void FaceBlocks(const KernelInput& in, std::size_t face, std::size_t* first, std::size_t* end) {
  const std::size_t blocks = in.padded_cameras / kLanes;
  *first = in.dense ? face * blocks : in.block_begin[face];
  *end = in.dense ? *first + blocks : in.block_begin[face + 1];
}

// Faces arrive in pixel order, scattered over the table: fetch their block
// lists and weights a few faces ahead, or the kernel waits on memory
// (measured: 2x).
inline void PrefetchFace(const KernelInput& in, const std::uint32_t* faces, std::size_t n, std::size_t count) {
  constexpr std::size_t kWeightsAhead = 8, kListAhead = 16;
  if (!in.dense && n + kListAhead < count) {
    _mm_prefetch(reinterpret_cast<const char*>(in.block_begin + faces[n + kListAhead]), _MM_HINT_T0);
  }
  if (n + kWeightsAhead < count) {
    const std::size_t ahead = faces[n + kWeightsAhead];
    std::size_t begin, end;
    FaceBlocks(in, ahead, &begin, &end);
    const char* first = reinterpret_cast<const char*>(in.weights + begin * kLanes);
    const char* last = reinterpret_cast<const char*>(in.weights + end * kLanes);
    for (const char* line = first; line < last; line += 64) _mm_prefetch(line, _MM_HINT_T0);
    _mm_prefetch(reinterpret_cast<const char*>(in.block_camera + begin), _MM_HINT_T0);
    _mm_prefetch(reinterpret_cast<const char*>(in.centres + 3 * ahead), _MM_HINT_T0);
  }
}

__attribute__((target("avx2,fma"))) void AccumulateAvx2(const KernelInput& in, const float* view_dirs,
                                                         const std::uint32_t* faces,
                                                         const std::uint32_t* weights, std::size_t count,
                                                         double* sums) {
  const __m256 half = _mm256_set1_ps(0.5f);
  const __m256 one = _mm256_set1_ps(1.0f);
  const __m256 three = _mm256_set1_ps(3.0f);
  const __m256 zero = _mm256_setzero_ps();
  const __m256 pi = _mm256_set1_ps(detail::kPiF);
  const __m256 sign_mask = _mm256_set1_ps(-0.0f);
  const __m256 c_inv = _mm256_set1_ps(in.c_invisible);
  __m256 p[8];
  for (int i = 0; i < 8; ++i) p[i] = _mm256_set1_ps(detail::kAcosP[i]);
  constexpr std::size_t kWide = 8;
  for (std::size_t n = 0; n < count; ++n) {
    PrefetchFace(in, faces, n, count);
    const std::size_t face = faces[n];
    const __m256 fx = _mm256_set1_ps(in.centres[3 * face + 0]);
    const __m256 fy = _mm256_set1_ps(in.centres[3 * face + 1]);
    const __m256 fz = _mm256_set1_ps(in.centres[3 * face + 2]);
    const __m256 vx = _mm256_set1_ps(view_dirs[3 * n + 0]);
    const __m256 vy = _mm256_set1_ps(view_dirs[3 * n + 1]);
    const __m256 vz = _mm256_set1_ps(view_dirs[3 * n + 2]);
    const __m256d pixel_count = _mm256_set1_pd(static_cast<double>(weights[n]));
    std::size_t first, end;
    FaceBlocks(in, face, &first, &end);
    for (std::size_t half_block = 2 * first; half_block < 2 * end; ++half_block) {
      const std::size_t c0 = (in.dense ? (half_block / 2 - first) * kLanes : in.block_camera[half_block / 2]) +
                             kWide * (half_block % 2);
      const float* block_weights = in.weights + half_block * kWide;
      // v̂_c = normalize(c_k − p_c); rsqrt refined by one Newton step
      // (relative error ~1e−7, far below the float rounding of the inputs).
      const __m256 dx = _mm256_sub_ps(fx, _mm256_loadu_ps(in.camera_x + c0));
      const __m256 dy = _mm256_sub_ps(fy, _mm256_loadu_ps(in.camera_y + c0));
      const __m256 dz = _mm256_sub_ps(fz, _mm256_loadu_ps(in.camera_z + c0));
      const __m256 len2 = _mm256_fmadd_ps(dz, dz, _mm256_fmadd_ps(dy, dy, _mm256_mul_ps(dx, dx)));
      const __m256 r0 = _mm256_rsqrt_ps(len2);
      const __m256 inv = _mm256_mul_ps(_mm256_mul_ps(half, r0),
                                       _mm256_fnmadd_ps(_mm256_mul_ps(len2, r0), r0, three));
      const __m256 cx = _mm256_mul_ps(dx, inv), cy = _mm256_mul_ps(dy, inv), cz = _mm256_mul_ps(dz, inv);
      const __m256 w = _mm256_loadu_ps(block_weights);
      const __m256 d = _mm256_fmadd_ps(cz, vz, _mm256_fmadd_ps(cy, vy, _mm256_mul_ps(cx, vx)));
      const __m256 mx = _mm256_sub_ps(cx, vx), my = _mm256_sub_ps(cy, vy), mz = _mm256_sub_ps(cz, vz);
      const __m256 hm = _mm256_fmadd_ps(mz, mz, _mm256_fmadd_ps(my, my, _mm256_mul_ps(mx, mx)));
      // 1 − |d|: from |a − b|²/2 when d ≥ 0 (exact near the cusp, angle 0);
      // as 1 + d when d < 0, where an obtuse angle between two directions
      // that both reach the front of the face only happens at grazing
      // incidence and float rounding of 1 + d costs < 1e−6 rad above 0.002 rad.
      const __m256 obtuse = _mm256_cmp_ps(d, zero, _CMP_LT_OQ);
      const __m256 ax = _mm256_min_ps(_mm256_andnot_ps(sign_mask, d), one);
      const __m256 t = _mm256_max_ps(_mm256_blendv_ps(_mm256_mul_ps(half, hm), _mm256_add_ps(one, d), obtuse), zero);
      // P(ax) by Estrin's scheme: depth 3 instead of Horner's 7.
      const __m256 x2 = _mm256_mul_ps(ax, ax);
      const __m256 x4 = _mm256_mul_ps(x2, x2);
      const __m256 p01 = _mm256_fmadd_ps(p[1], ax, p[0]), p23 = _mm256_fmadd_ps(p[3], ax, p[2]);
      const __m256 p45 = _mm256_fmadd_ps(p[5], ax, p[4]), p67 = _mm256_fmadd_ps(p[7], ax, p[6]);
      const __m256 poly = _mm256_fmadd_ps(_mm256_fmadd_ps(p67, x2, p45), x4, _mm256_fmadd_ps(p23, x2, p01));
      const __m256 r = _mm256_mul_ps(_mm256_sqrt_ps(t), poly);
      const __m256 angle = _mm256_blendv_ps(r, _mm256_sub_ps(pi, r), obtuse);  // Eq. 1
      // Invisible pairs (w < 0, also the padding lanes, whose NaNs are
      // discarded here) take C_invisible.
      const __m256 invisible = _mm256_cmp_ps(w, zero, _CMP_LT_OQ);
      const __m256 phi = _mm256_blendv_ps(_mm256_mul_ps(angle, w), c_inv, invisible);  // Eq. 2
      double* sum = sums + c0;
      const __m256d lo = _mm256_cvtps_pd(_mm256_castps256_ps128(phi));
      const __m256d hi = _mm256_cvtps_pd(_mm256_extractf128_ps(phi, 1));
      _mm256_storeu_pd(sum, _mm256_fmadd_pd(lo, pixel_count, _mm256_loadu_pd(sum)));
      _mm256_storeu_pd(sum + 4, _mm256_fmadd_pd(hi, pixel_count, _mm256_loadu_pd(sum + 4)));
    }
  }
}

// The same arithmetic as AccumulateAvx2, sixteen cameras per instruction.
__attribute__((target("avx512f,avx512dq,fma"))) void AccumulateAvx512(const KernelInput& in,
                                                                       const float* view_dirs,
                                                                       const std::uint32_t* faces,
                                                                       const std::uint32_t* weights,
                                                                       std::size_t count, double* sums) {
  const __m512 half = _mm512_set1_ps(0.5f);
  const __m512 one = _mm512_set1_ps(1.0f);
  const __m512 three = _mm512_set1_ps(3.0f);
  const __m512 zero = _mm512_setzero_ps();
  const __m512 pi = _mm512_set1_ps(detail::kPiF);
  const __m512 c_inv = _mm512_set1_ps(in.c_invisible);
  __m512 p[8];
  for (int i = 0; i < 8; ++i) p[i] = _mm512_set1_ps(detail::kAcosP[i]);
  for (std::size_t n = 0; n < count; ++n) {
    PrefetchFace(in, faces, n, count);
    const std::size_t face = faces[n];
    const __m512 fx = _mm512_set1_ps(in.centres[3 * face + 0]);
    const __m512 fy = _mm512_set1_ps(in.centres[3 * face + 1]);
    const __m512 fz = _mm512_set1_ps(in.centres[3 * face + 2]);
    const __m512 vx = _mm512_set1_ps(view_dirs[3 * n + 0]);
    const __m512 vy = _mm512_set1_ps(view_dirs[3 * n + 1]);
    const __m512 vz = _mm512_set1_ps(view_dirs[3 * n + 2]);
    const __m512d pixel_count = _mm512_set1_pd(static_cast<double>(weights[n]));
    std::size_t first, end;
    FaceBlocks(in, face, &first, &end);
    for (std::size_t block = first; block < end; ++block) {
      const std::size_t c0 = in.dense ? (block - first) * kLanes : in.block_camera[block];
      const float* block_weights = in.weights + block * kLanes;
      const __m512 dx = _mm512_sub_ps(fx, _mm512_loadu_ps(in.camera_x + c0));
      const __m512 dy = _mm512_sub_ps(fy, _mm512_loadu_ps(in.camera_y + c0));
      const __m512 dz = _mm512_sub_ps(fz, _mm512_loadu_ps(in.camera_z + c0));
      const __m512 len2 = _mm512_fmadd_ps(dz, dz, _mm512_fmadd_ps(dy, dy, _mm512_mul_ps(dx, dx)));
      const __m512 r0 = _mm512_rsqrt14_ps(len2);
      const __m512 inv = _mm512_mul_ps(_mm512_mul_ps(half, r0), _mm512_fnmadd_ps(_mm512_mul_ps(len2, r0), r0, three));
      const __m512 cx = _mm512_mul_ps(dx, inv), cy = _mm512_mul_ps(dy, inv), cz = _mm512_mul_ps(dz, inv);
      const __m512 w = _mm512_loadu_ps(block_weights);
      const __m512 d = _mm512_fmadd_ps(cz, vz, _mm512_fmadd_ps(cy, vy, _mm512_mul_ps(cx, vx)));
      const __m512 mx = _mm512_sub_ps(cx, vx), my = _mm512_sub_ps(cy, vy), mz = _mm512_sub_ps(cz, vz);
      const __m512 hm = _mm512_fmadd_ps(mz, mz, _mm512_fmadd_ps(my, my, _mm512_mul_ps(mx, mx)));
      const __mmask16 obtuse = _mm512_cmp_ps_mask(d, zero, _CMP_LT_OQ);
      const __m512 ax = _mm512_min_ps(_mm512_abs_ps(d), one);
      const __m512 t = _mm512_max_ps(_mm512_mask_blend_ps(obtuse, _mm512_mul_ps(half, hm), _mm512_add_ps(one, d)), zero);
      const __m512 x2 = _mm512_mul_ps(ax, ax);
      const __m512 x4 = _mm512_mul_ps(x2, x2);
      const __m512 p01 = _mm512_fmadd_ps(p[1], ax, p[0]), p23 = _mm512_fmadd_ps(p[3], ax, p[2]);
      const __m512 p45 = _mm512_fmadd_ps(p[5], ax, p[4]), p67 = _mm512_fmadd_ps(p[7], ax, p[6]);
      const __m512 poly = _mm512_fmadd_ps(_mm512_fmadd_ps(p67, x2, p45), x4, _mm512_fmadd_ps(p23, x2, p01));
      const __m512 r = _mm512_mul_ps(_mm512_sqrt_ps(t), poly);
      const __m512 angle = _mm512_mask_blend_ps(obtuse, r, _mm512_sub_ps(pi, r));  // Eq. 1
      const __mmask16 invisible = _mm512_cmp_ps_mask(w, zero, _CMP_LT_OQ);
      const __m512 phi = _mm512_mask_blend_ps(invisible, _mm512_mul_ps(angle, w), c_inv);  // Eq. 2
      double* sum = sums + c0;
      const __m512d lo = _mm512_cvtps_pd(_mm512_castps512_ps256(phi));
      const __m512d hi = _mm512_cvtps_pd(_mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(phi), 1)));
      _mm512_storeu_pd(sum, _mm512_fmadd_pd(lo, pixel_count, _mm512_loadu_pd(sum)));
      _mm512_storeu_pd(sum + 8, _mm512_fmadd_pd(hi, pixel_count, _mm512_loadu_pd(sum + 8)));
    }
  }
}

void AccumulateScalar(const KernelInput& in, const float* view_dirs, const std::uint32_t* faces,
                      const std::uint32_t* weights, std::size_t count, double* sums) {
  for (std::size_t n = 0; n < count; ++n) {
    const std::size_t face = faces[n];
    const float vx = view_dirs[3 * n + 0], vy = view_dirs[3 * n + 1], vz = view_dirs[3 * n + 2];
    const double pixel_count = static_cast<double>(weights[n]);
    std::size_t first, end;
    FaceBlocks(in, face, &first, &end);
    for (std::size_t block = first; block < end; ++block) {
      for (std::size_t lane = 0; lane < kLanes; ++lane) {
        const std::size_t c = in.block_camera[block] + lane;
        const float w = in.weights[block * kLanes + lane];
        if (w < 0.0f) {
          sums[c] += in.c_invisible * pixel_count;
          continue;
        }
        const float dx = in.centres[3 * face] - in.camera_x[c], dy = in.centres[3 * face + 1] - in.camera_y[c],
                    dz = in.centres[3 * face + 2] - in.camera_z[c];
        const float inv = 1.0f / std::sqrt(dx * dx + dy * dy + dz * dz);
        const float cx = dx * inv, cy = dy * inv, cz = dz * inv;
        const float d = cx * vx + cy * vy + cz * vz;
        const float mx = cx - vx, my = cy - vy, mz = cz - vz;
        const float px = cx + vx, py = cy + vy, pz = cz + vz;
        const float angle = detail::AngleBetweenUnit(d, mx * mx + my * my + mz * mz, px * px + py * py + pz * pz);
        sums[c] += static_cast<double>(angle * w) * pixel_count;
      }
    }
  }
}

bool HasAvx512() {
  static const bool has = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
  return has;
}

bool HasAvx2() {
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return has;
}

std::atomic<detail::KernelIsa> g_forced_isa{detail::KernelIsa::kAuto};

}  // namespace

void QualityTable::AccumulateViewQuality(const glm::dvec3& viewpoint, const std::uint32_t* faces,
                                         const std::uint32_t* weights, std::size_t face_count,
                                         double* sums) const {
  // v̂_v once per face (per-face work once per view), in float for the kernel.
  // Processed in chunks so the directions stay on the stack (no allocation).
  constexpr std::size_t kChunk = 256;
  float view_dirs[3 * kChunk];
  static_assert(kLanes % 16 == 0, "the AVX-512 path takes 16 cameras at a time");
  const detail::KernelIsa isa = detail::ActiveKernelIsa();
  const KernelInput input{face_centres_f_.data(), block_begin_.data(), block_camera_.data(),
                          weights_.data(),        camera_x_.data(),    camera_y_.data(),
                          camera_z_.data(),       padded_cameras_,     static_cast<float>(c_invisible_),
                          dense_};
  // A face's cameras in the blocks it does not store all score C_invisible:
  // count, per block, the pixels of the faces that store it, and give the
  // rest C_invisible at the end. With every block stored the difference is
  // exactly 0 and the sums are those of the dense table, bit for bit.
  const std::size_t blocks = padded_cameras_ / kLanes;
  thread_local std::vector<double> stored_pixels;
  double all_pixels = 0.0;
  if (!dense_) {
    stored_pixels.assign(blocks, 0.0);
    for (std::size_t n = 0; n < face_count; ++n) {
      const double pixels = static_cast<double>(weights[n]);
      all_pixels += pixels;
      for (std::size_t j = block_begin_[faces[n]]; j < block_begin_[faces[n] + 1]; ++j) {
        stored_pixels[block_camera_[j] / kLanes] += pixels;
      }
    }
  }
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
    switch (isa) {
      case detail::KernelIsa::kAvx512:
        AccumulateAvx512(input, view_dirs, faces + start, weights + start, n, sums);
        break;
      case detail::KernelIsa::kAvx2:
        AccumulateAvx2(input, view_dirs, faces + start, weights + start, n, sums);
        break;
      default:
        AccumulateScalar(input, view_dirs, faces + start, weights + start, n, sums);
    }
  }
  if (dense_) return;
  for (std::size_t b = 0; b < blocks; ++b) {
    const double unstored = all_pixels - stored_pixels[b];
    if (unstored == 0.0) continue;
    for (std::size_t c = b * kLanes; c < (b + 1) * kLanes; ++c) sums[c] += c_invisible_ * unstored;
  }
}

namespace detail {

bool KernelIsaSupported(KernelIsa isa) {
  switch (isa) {
    case KernelIsa::kAvx512: return HasAvx512();
    case KernelIsa::kAvx2: return HasAvx2();
    default: return true;
  }
}

KernelIsa ActiveKernelIsa() {
  const KernelIsa forced = g_forced_isa.load(std::memory_order_relaxed);
  if (forced != KernelIsa::kAuto) return forced;
  if (HasAvx512()) return KernelIsa::kAvx512;
  if (HasAvx2()) return KernelIsa::kAvx2;
  return KernelIsa::kScalar;
}

const char* KernelIsaName(KernelIsa isa) {
  switch (isa) {
    case KernelIsa::kAvx512: return "avx512";
    case KernelIsa::kAvx2: return "avx2";
    case KernelIsa::kScalar: return "scalar";
    default: return "auto";
  }
}

bool ForceKernelIsa(KernelIsa isa) {
  if (!KernelIsaSupported(isa)) return false;
  g_forced_isa.store(isa, std::memory_order_relaxed);
  return true;
}

}  // namespace detail
}  // namespace gf
