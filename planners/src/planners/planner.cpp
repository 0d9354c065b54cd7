#include "guidefield/planners/planner.h"

#include <algorithm>
#include <cmath>

namespace gf {

CappedCorrection CapCorrection(const Velocity& correction, double max_mps, double max_dps) {
  CappedCorrection out{correction, false};
  constexpr double kTight = 1.0 - 1e-9;
  if (max_mps > 0.0) {
    const double speed = std::hypot(correction.vx_mps, correction.vy_mps);
    if (speed > max_mps) {
      out.correction.vx_mps *= max_mps / speed;
      out.correction.vy_mps *= max_mps / speed;
    }
    out.reached = speed >= max_mps * kTight;
  }
  if (max_dps > 0.0) {
    out.correction.omega_dps = std::clamp(correction.omega_dps, -max_dps, max_dps);
    out.reached = out.reached || std::fabs(correction.omega_dps) >= max_dps * kTight;
  }
  return out;
}

}  // namespace gf
