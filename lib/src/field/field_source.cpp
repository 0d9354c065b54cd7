#include "guidefield/field/field_source.h"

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

}  // namespace gf
