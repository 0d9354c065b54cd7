// guidefield — the pose of a walking visitor and gradients with respect to it.
//
// The paper's user moves on the floor and turns about the vertical axis only
// (Sect. 4.1), so a pose is (x, y, θ): metres in the scene's frame (z up) and
// degrees counter-clockwise from the +x axis. θ is wrapped in one place,
// WrapDegrees, so every other piece of code may assume θ ∈ [0, 360).
#pragma once

#include <cmath>

namespace gf {

// Wraps an angle in degrees into [0, 360). Finite input gives finite output.
inline double WrapDegrees(double degrees) {
  double wrapped = std::fmod(degrees, 360.0);
  if (wrapped < 0.0) wrapped += 360.0;
  if (wrapped >= 360.0) wrapped -= 360.0;  // fmod(-1e-17) + 360 rounds to 360
  return wrapped;
}

// Signed smallest difference a − b of two angles in degrees, in [−180, 180).
inline double AngleDifferenceDegrees(double a, double b) {
  return WrapDegrees(a - b + 180.0) - 180.0;
}

struct Pose {
  double x_m = 0.0;        // metres
  double y_m = 0.0;        // metres
  double theta_deg = 0.0;  // degrees, counter-clockwise from +x; any value, wrapped on use
};

// ∂Φ/∂x and ∂Φ/∂y per metre, ∂Φ/∂θ per degree.
struct PoseGradient {
  double d_dx = 0.0;
  double d_dy = 0.0;
  double d_dtheta = 0.0;
};

}  // namespace gf
