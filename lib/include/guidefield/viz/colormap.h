// guidefield — perceptual colour maps for heatmaps.
#pragma once

#include "guidefield/viz/image.h"

namespace gf {

// Viridis (matplotlib's perceptually uniform map): t = 0 dark purple, t = 1
// yellow. t is clamped to [0, 1]; a NaN gives the low end.
Rgb Viridis(double t);

}  // namespace gf
