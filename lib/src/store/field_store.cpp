#include "guidefield/store/field_store.h"

#include <filesystem>
#include <limits>

#include <tbb/task_arena.h>

#include "guidefield/core/error.h"
#include "guidefield/sources/finite_difference.h"
#include "guidefield/sources/local_surrogate.h"
#include "guidefield/sources/sampling.h"
#include "guidefield/store/fingerprint.h"
#include "internal/check.h"
#include "internal/files.h"

namespace gf {
namespace fs = std::filesystem;

FieldStore::FieldStore(const FieldEvaluator& field, std::string directory, ProgressCallback progress)
    : field_(field),
      directory_(std::move(directory)),
      progress_(std::move(progress)),
      fingerprint_(FieldFingerprint(field.GetScene(), field.Options())),
      model_fingerprint_(BoundedModelFingerprint(fingerprint_, field.GetScene().Settings().bounds)),
      direct_(field),
      analytic_(field) {
  MakeDirectories(directory_);
}

FieldStore::~FieldStore() = default;

std::string FieldStore::DefaultDirectory(const std::string& scene_path) {
  const fs::path parent = fs::path(scene_path).parent_path();
  return ((parent.empty() ? fs::path(".") : parent) / kDefaultFolderName).string();
}

std::string FieldStore::DirectoryFor(const std::string& scene_path, const std::string& directory) {
  return directory.empty() ? DefaultDirectory(scene_path) : directory;
}

std::string FieldStore::CachePath() const { return directory_ + "/cache-" + FingerprintHex(fingerprint_) + ".bin"; }
std::string FieldStore::AnalyticCachePath() const {
  return directory_ + "/cache-analytic-" + FingerprintHex(fingerprint_) + ".bin";
}
std::string FieldStore::GridPath() const { return directory_ + "/grid-" + FingerprintHex(model_fingerprint_) + ".bin"; }
std::string FieldStore::GlobalPath() const { return directory_ + "/global-" + FingerprintHex(model_fingerprint_) + ".bin"; }

namespace {
// Whether anything is at `path`: a file, a folder, a link (even a broken or
// looping one). Never throws: what is there is for the loader to judge.
bool Occupied(const std::string& path) {
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(path, ec);
  return ec ? ec != std::errc::no_such_file_or_directory : fs::exists(status);
}
}  // namespace

const CachedField& FieldStore::KeptCache::Open(const FieldSource& base, std::uint64_t fingerprint,
                                               const CacheOptions& options, const std::string& path) {
  if (!cache) {
    cache = std::make_unique<CachedField>(base, fingerprint, options);
    // The store's files are caches: one that does not load (torn by a
    // crash, damaged, of an older format) is not trusted but rebuilt, and
    // replaced when the cache is saved. Load adds all of a file or nothing.
    saved_size = 0;
    if (Occupied(path)) {
      try {
        cache->Load(path);
        saved_size = cache->Size();
      } catch (const InputError&) {
        saved_size = std::numeric_limits<std::size_t>::max();  // replace it at the next Save
      }
    }
  }
  return *cache;
}

void FieldStore::KeptCache::SaveIfGrown(const std::string& path) {
  if (cache && cache->Size() != saved_size) {
    // Other processes may share the folder: under the lock, what they saved
    // since this cache was opened is merged in (Load skips the poses it has)
    // before the file is replaced, so every sample reported saved stays.
    const FileLock lock(path + ".lock");
    if (Occupied(path)) {
      try {
        cache->Load(path);
      } catch (const InputError&) {
        // Torn or damaged: replaced below.
      }
    }
    cache->Save(path);
    saved_size = cache->Size();
  }
}

const CachedField& FieldStore::Cache() {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  return cache_.Open(direct_, fingerprint_, CacheOptions{}, CachePath());
}

namespace {
CacheOptions GradientCacheOptions() {
  CacheOptions options;
  options.store_gradients = true;
  return options;
}
}  // namespace

const CachedField& FieldStore::AnalyticCache() {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  return analytic_cache_.Open(analytic_, fingerprint_, GradientCacheOptions(), AnalyticCachePath());
}

const SampledGrid& FieldStore::Grid() {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  if (!grid_) {
    GridOptions options;
    options.progress = progress_;
    if (Occupied(GridPath())) {
      try {
        grid_ = std::make_unique<SampledGrid>(SampledGrid::Load(GridPath(), model_fingerprint_, options));
      } catch (const InputError&) {
        // As a kept cache: a grid file that does not load is rebuilt.
      }
    }
    if (!grid_) {
      // Isolated: while this thread holds the lock and helps with the
      // build's parallel loop, it must not pick up an outer task (another
      // walk asking this store for a source) and re-enter.
      tbb::this_task_arena::isolate([&] {
        grid_ = std::make_unique<SampledGrid>(direct_, field_.GetScene().Settings().bounds, options, model_fingerprint_);
      });
      grid_->Save(GridPath());
    }
  }
  return *grid_;
}

const GlobalSurrogate& FieldStore::Global(int samples) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  if (!global_) {
    if (Occupied(GlobalPath())) {
      try {
        global_ = std::make_unique<GlobalSurrogate>(GlobalSurrogate::Load(GlobalPath(), model_fingerprint_));
        return *global_;
      } catch (const InputError&) {
        // A file of an older format (or a damaged one) in the store's own
        // folder: it is a cache, so refit and replace it.
      }
    }
    const Scene& scene = field_.GetScene();
    // Fitted to values and exact gradients (four equations per sample),
    // drawn through the analytic cache so that they are kept for later runs.
    const CachedField& cache = AnalyticCache();
    tbb::this_task_arena::isolate([&] {  // as in Grid(): no outer task while the lock is held
      const std::vector<CachedSample> values = SampleFieldWithGradients(
          cache, RandomWalkablePosesOrFail(scene, field_.GetRaycaster(), samples, /*seed=*/1,
                                           "global surrogate samples"), "global surrogate samples",
          progress_);
      // The coarse level sized to the site (0.6 m on a room; coarser on a
      // square of streets), so that a large site is fitted, not refused.
      GlobalSurrogateOptions options;
      options.coarse.spacing_m = GlobalCoarseSpacingFor(scene.Settings().bounds, static_cast<std::size_t>(samples),
                                                        options.coarse.spacing_deg);
      global_ = std::make_unique<GlobalSurrogate>(
          GlobalSurrogate::Fit(values, scene.Settings().bounds, options, model_fingerprint_));
    });
    global_->Save(GlobalPath());
  }
  return *global_;
}

namespace {
// Owns what a source needs besides the store's models.
class OwningSource final : public FieldSource {
 public:
  OwningSource(std::vector<std::shared_ptr<void>> owned, const FieldSource& source)
      : owned_(std::move(owned)), source_(source) {}
  std::string Name() const override { return source_.Name(); }
  FieldValue Value(const Pose& pose) const override { return source_.Value(pose); }
  FieldGradient Gradient(const Pose& pose) const override { return source_.Gradient(pose); }

 private:
  std::vector<std::shared_ptr<void>> owned_;
  const FieldSource& source_;
};
}  // namespace

namespace {
// A source built over `cache`, owning the cache too if `owned_cache` is set.
std::unique_ptr<FieldSource> OverCache(GradientMethod method, const CachedField& cache,
                                       std::shared_ptr<CachedField> owned_cache) {
  if (method == GradientMethod::kCachedFd || method == GradientMethod::kCachedAnalytic) {
    return std::make_unique<OwningSource>(std::vector<std::shared_ptr<void>>{owned_cache}, cache);
  }
  if (method == GradientMethod::kRidders) {
    FdOptions options;
    options.scheme = FdScheme::kRidders;
    options.step_m = 0.05;
    options.step_deg = 5.0;
    auto ridders = std::make_shared<FiniteDifference>(cache, options);
    return std::make_unique<OwningSource>(std::vector<std::shared_ptr<void>>{owned_cache, ridders}, *ridders);
  }
  GF_CHECK(method == GradientMethod::kLocal);
  auto local = std::make_shared<LocalSurrogate>(cache, LocalSurrogateOptions{});
  return std::make_unique<OwningSource>(std::vector<std::shared_ptr<void>>{owned_cache, local}, *local);
}
}  // namespace

std::unique_ptr<FieldSource> FieldStore::MakePrivateGradientSource(GradientMethod method) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  if (!UsesCache(method)) return MakeGradientSource(method);
  auto cache = method == GradientMethod::kCachedAnalytic || method == GradientMethod::kLocal
                   ? std::make_shared<CachedField>(analytic_, fingerprint_, GradientCacheOptions())
                   : std::make_shared<CachedField>(direct_, fingerprint_);
  return OverCache(method, *cache, cache);
}

std::unique_ptr<FieldSource> FieldStore::MakeGradientSource(GradientMethod method) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  switch (method) {
    case GradientMethod::kDirectFd:
      return std::make_unique<OwningSource>(std::vector<std::shared_ptr<void>>{}, direct_);
    case GradientMethod::kCachedFd:
    case GradientMethod::kRidders:
      return OverCache(method, Cache(), nullptr);
    case GradientMethod::kLocal:  // fitted to values and gradients
      return OverCache(method, AnalyticCache(), nullptr);
    case GradientMethod::kGlobal:
      return std::make_unique<OwningSource>(std::vector<std::shared_ptr<void>>{}, Global());
    case GradientMethod::kGrid:
      return std::make_unique<OwningSource>(std::vector<std::shared_ptr<void>>{}, Grid());
    case GradientMethod::kAnalytic:
      return std::make_unique<OwningSource>(std::vector<std::shared_ptr<void>>{}, analytic_);
    case GradientMethod::kCachedAnalytic:
      return OverCache(method, AnalyticCache(), nullptr);
  }
  GF_CHECK(false);
  return nullptr;
}

void FieldStore::Save() {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  cache_.SaveIfGrown(CachePath());
  analytic_cache_.SaveIfGrown(AnalyticCachePath());
}

}  // namespace gf
