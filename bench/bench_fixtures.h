// guidefield — the pieces the microbenchmarks share: the reference scene's
// one-thread field and its global surrogate, fitted the same way everywhere.
#pragma once

#include <cstdint>
#include <memory>

#include "guidefield/field/field.h"
#include "guidefield/sources/cache.h"
#include "guidefield/sources/direct_field.h"
#include "guidefield/sources/global_surrogate.h"
#include "guidefield/sources/sampling.h"

namespace gf::bench {

// Φ on one thread: the benchmarks time one caller's cost.
inline std::unique_ptr<FieldEvaluator> OneThreadField(const Scene& scene) {
  FieldOptions options = FieldOptions::FromScene(scene);
  options.threads = 1;
  return std::make_unique<FieldEvaluator>(scene, options);
}

// The global surrogate of `direct` fitted to 12,000 seeded walkable samples
// with the default options (about 10 s on the reference scene).
inline std::unique_ptr<GlobalSurrogate> FitGlobal(const Scene& scene, const FieldEvaluator& field,
                                                  const DirectField& direct, std::uint64_t fingerprint) {
  CachedField cache(direct, fingerprint);
  const auto samples = SampleField(cache, RandomWalkablePoses(scene, field.GetRaycaster(), 12000, 1), "samples", {});
  return std::make_unique<GlobalSurrogate>(
      GlobalSurrogate::Fit(samples, scene.Settings().bounds, GlobalSurrogateOptions{}, fingerprint));
}

}  // namespace gf::bench
