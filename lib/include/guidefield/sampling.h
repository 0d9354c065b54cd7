// guidefield — seeded samples of Φ over the walkable region, for fitting
// surrogates and for batch studies.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "guidefield/cache.h"
#include "guidefield/field_source.h"
#include "guidefield/raycaster.h"
#include "guidefield/scene.h"

namespace gf {

// Uniform in [0, 1) from a 64-bit engine's raw output: identical on every
// platform, unlike std::uniform_real_distribution.
class SeededRandom {
 public:
  explicit SeededRandom(std::uint64_t seed);
  double Uniform();
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  std::uint64_t Next();

 private:
  std::uint64_t state_[4];
};

// `count` poses drawn uniformly over the bounds × [0°, 360°), keeping the
// walkable ones (walkable.h), in draw order. Fewer if after 50·count draws
// not enough were walkable.
std::vector<Pose> RandomWalkablePoses(const Scene& scene, const Raycaster& raycaster, std::size_t count,
                                      std::uint64_t seed);

// Φ at every pose through `source` (usually a cache), on TBB threads, with a
// progress bar labelled `label`. Sample n belongs to pose n.
std::vector<CachedSample> SampleField(const FieldSource& source, const std::vector<Pose>& poses,
                                      const std::string& label, bool progress);

}  // namespace gf
