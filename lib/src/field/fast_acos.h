// Internal: the arc cosine used by the vectorised quality kernel.
//
// acos(x) = sqrt(1 − x) · P(x) for x ∈ [0, 1], with P the degree-7
// polynomial of Abramowitz & Stegun 4.4.46 (|error| ≤ 2e−8 rad in exact
// arithmetic; in float, under 1e−6 rad: tests/lib/quality_test.cpp). For the
// angle between two unit vectors a, b the kernel never forms 1 − a·b by
// subtraction (catastrophic near 0 and π, the cusps of Eq. 1–2 on a camera
// position): it uses 1 − a·b = |a − b|²/2 and 1 + a·b = |a + b|²/2.
#pragma once

#include <algorithm>
#include <cmath>

namespace gf::detail {

inline constexpr float kAcosP[8] = {1.5707963050f, -0.2145988016f, 0.0889789874f, -0.0501743046f,
                                    0.0308918810f, -0.0170881256f, 0.0066700901f, -0.0012624911f};
inline constexpr float kPiF = 3.14159265358979f;

// P(x) by Horner's rule with fused multiply-adds (the kernel's order).
inline float AcosPolynomial(float x) {
  float p = kAcosP[7];
  for (int i = 6; i >= 0; --i) p = std::fma(p, x, kAcosP[i]);
  return p;
}

// acos(ax) for ax ∈ [0, 1], given one_minus_ax = 1 − ax computed accurately.
inline float PolyAcos(float ax, float one_minus_ax) {
  return std::sqrt(std::max(one_minus_ax, 0.0f)) * AcosPolynomial(std::min(ax, 1.0f));
}

// The angle between unit vectors a and b from d = a·b, hm = |a − b|², hp = |a + b|².
inline float AngleBetweenUnit(float d, float hm, float hp) {
  const bool obtuse = d < 0.0f;
  const float r = PolyAcos(std::fabs(d), 0.5f * (obtuse ? hp : hm));
  return obtuse ? kPiF - r : r;
}

}  // namespace gf::detail
