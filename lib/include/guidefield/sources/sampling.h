// guidefield — seeded samples of Φ over the walkable region, for fitting
// surrogates and for batch studies.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "guidefield/core/progress.h"
#include "guidefield/raycast/walkable.h"  // RandomWalkablePoses, used with SampleField
#include "guidefield/field/field_source.h"
#include "guidefield/raycast/raycaster.h"
#include "guidefield/scene/scene.h"
#include "guidefield/sources/cache.h"

namespace gf {

// Φ at every pose through `source` (usually a cache), on TBB threads, with a
// progress reported under `label`. Sample n belongs to pose n.
std::vector<CachedSample> SampleField(const FieldSource& source, const std::vector<Pose>& poses,
                                      const std::string& label,
                                      const ProgressCallback& progress);

// Φ and ∇Φ at every pose through source.Gradient (has_gradient set), for
// sources whose gradient is exact or nearly so (the analytic gradient); the
// same threading and progress as SampleField.
std::vector<CachedSample> SampleFieldWithGradients(const FieldSource& source, const std::vector<Pose>& poses,
                                                   const std::string& label,
                                                   const ProgressCallback& progress);

}  // namespace gf
