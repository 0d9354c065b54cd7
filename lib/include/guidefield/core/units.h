// guidefield — units. Lengths are metres and headings degrees in every
// interface (names say so: x_m, theta_deg, omega_dps); radians appear only
// inside the metrics and trigonometry.
#pragma once

namespace gf {

// π to double precision (the value of POSIX's M_PI, which C++17 lacks).
inline constexpr double kPi = 3.14159265358979323846;

// Degrees to radians as degrees · (π / 180).
constexpr double DegreesToRadians(double degrees) { return degrees * (kPi / 180.0); }

}  // namespace gf
