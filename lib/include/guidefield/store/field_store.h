// guidefield — the field's models kept on disk between runs: the FLANN cache
// of evaluated poses, the paper's sampled grid, and the fitted global
// surrogate, each in a file named for the scene-and-settings fingerprint in
// one folder (by default `guidefield-cache` beside the scene file). A second
// run finds them and costs milliseconds instead of a rebuild or refit.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "guidefield/core/progress.h"
#include "guidefield/field/field.h"
#include "guidefield/sources/analytic_field.h"
#include "guidefield/sources/cache.h"
#include "guidefield/sources/direct_field.h"
#include "guidefield/sources/global_surrogate.h"
#include "guidefield/sources/grid.h"
#include "guidefield/store/gradient_method.h"

namespace gf {

// Thread-safe: every member may be called from many threads at once (the
// models are built once, under a lock; the sources it hands out are as
// thread-safe as their classes say).
class FieldStore {
 public:
  // `field` must outlive the store. Creates `directory` if needed.
  FieldStore(const FieldEvaluator& field, std::string directory, ProgressCallback progress = {});
  ~FieldStore();

  // The folder's name beside a scene file when none is given.
  static constexpr const char* kDefaultFolderName = "guidefield-cache";
  // Default folder for a scene file: <its folder>/guidefield-cache.
  static std::string DefaultDirectory(const std::string& scene_path);
  // `directory` if not empty, else DefaultDirectory(scene_path).
  static std::string DirectoryFor(const std::string& scene_path, const std::string& directory);

  const DirectField& Direct() const { return direct_; }
  const AnalyticField& Analytic() const { return analytic_; }
  // Loaded from disk on first use if a file exists.
  const CachedField& Cache();
  // The cache of values and exact gradients (cached-analytic), likewise.
  const CachedField& AnalyticCache();
  // Loaded, or built (57,600 evaluations) and saved.
  const SampledGrid& Grid();
  // Loaded, or fitted to `samples` fresh walkable samples (values and exact
  // gradients, through AnalyticCache) and saved; a file of an older format
  // is refitted and replaced.
  const GlobalSurrogate& Global(int samples = 12000);

  // A field source for `method` (gradient_method.h). The source may refer to
  // the store's models: keep the store alive.
  std::unique_ptr<FieldSource> MakeGradientSource(GradientMethod method);
  // The same, but methods that cache (cached-fd, ridders, local) get a fresh
  // private cache instead of the store's shared one, so that parallel users
  // (batch walks) get answers that do not depend on which thread filled the
  // cache first. Grid and global share the store's (read-only) models.
  std::unique_ptr<FieldSource> MakePrivateGradientSource(GradientMethod method);

  // Writes the cache if it grew.
  void Save();

  // The key of the point caches (FieldFingerprint).
  std::uint64_t Fingerprint() const { return fingerprint_; }
  // The key of the grid and the global surrogate (BoundedModelFingerprint):
  // other bounds, another model.
  std::uint64_t ModelFingerprint() const { return model_fingerprint_; }
  std::string CachePath() const;
  std::string AnalyticCachePath() const;
  std::string GridPath() const;
  std::string GlobalPath() const;

 private:
  const FieldEvaluator& field_;
  std::string directory_;
  ProgressCallback progress_;
  std::uint64_t fingerprint_;
  std::uint64_t model_fingerprint_;
  DirectField direct_;
  AnalyticField analytic_;
  // A cache kept in a file: loaded when first opened, written when it grew.
  struct KeptCache {
    std::unique_ptr<CachedField> cache;
    std::size_t saved_size = 0;
    const CachedField& Open(const FieldSource& base, std::uint64_t fingerprint, const CacheOptions& options,
                            const std::string& path);
    void SaveIfGrown(const std::string& path);
  };
  KeptCache cache_;           // values (cached-fd, ridders)
  KeptCache analytic_cache_;  // values and exact gradients (cached-analytic, local, global's samples)
  std::unique_ptr<SampledGrid> grid_;
  std::unique_ptr<GlobalSurrogate> global_;
  // Guards the lazily built models, so that the store may be asked for
  // sources from many threads (one private source per parallel walk).
  mutable std::recursive_mutex mutex_;
};

}  // namespace gf
