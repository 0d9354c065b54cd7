// guidefield — the visitor's velocity.
#pragma once

namespace gf {

// A velocity in the world frame: metres per second and degrees per second
// (counter-clockwise positive; the paper's "clockwise at 40°/s" is −40).
struct Velocity {
  double vx_mps = 0.0;
  double vy_mps = 0.0;
  double omega_dps = 0.0;
};

}  // namespace gf
