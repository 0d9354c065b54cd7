#include "guidefield/field/field_source.h"

#include <cmath>

namespace gf {

const char* ConfidenceName(Confidence confidence) {
  switch (confidence) {
    case Confidence::kExact: return "exact";
    case Confidence::kHigh: return "high";
    case Confidence::kLow: return "low";
    case Confidence::kOutsideData: return "outside_data";
  }
  return "unknown";
}

double PoseMetricNorm(const PoseGradient& g) {
  const double t = g.d_dtheta * kPoseMetricDegreesPerMetre;
  return std::sqrt(g.d_dx * g.d_dx + g.d_dy * g.d_dy + t * t);
}

}  // namespace gf
