// guidefield — units. Lengths are metres and headings degrees in every
// interface (names say so: x_m, theta_deg, omega_dps); radians appear only
// inside the metrics and trigonometry.
#pragma once

namespace gf {

// π to double precision (the value of POSIX's M_PI, which C++17 lacks).
inline constexpr double kPi = 3.14159265358979323846;

// The largest |coordinate| guidefield accepts for any point, metres: a
// mesh vertex, a camera centre, the eye height, the walkable bounds, a pose.
// A site 2,000 km across; far beyond it Embree's rays become invalid (near
// 1.8e18, and Debian's Embree then aborts the process), and long before that
// float geometry cannot place a vertex to the millimetre. Inputs beyond it
// are refused at the boundary (loaders, scene, arguments), naming where.
inline constexpr double kMaxCoordinateM = 1e6;

// True if x is finite and |x| ≤ kMaxCoordinateM.
constexpr bool WithinCoordinateLimit(double x) { return x >= -kMaxCoordinateM && x <= kMaxCoordinateM; }
// The same for each of a point's x, y and z (any vector type with them).
template <typename Point>
constexpr bool PointWithinCoordinateLimit(const Point& p) {
  return WithinCoordinateLimit(p.x) && WithinCoordinateLimit(p.y) && WithinCoordinateLimit(p.z);
}

// Degrees to radians as degrees · (π / 180).
constexpr double DegreesToRadians(double degrees) { return degrees * (kPi / 180.0); }

}  // namespace gf
