#include "guidefield/sources/sampling.h"

#include <tbb/parallel_for.h>

#include "guidefield/raycast/walkable.h"
#include "internal/progress_reporter.h"

namespace gf {
namespace {

// sample(pose) at every pose on TBB threads, sample n for pose n, with the
// progress reported under `label`.
template <typename Sample>
std::vector<CachedSample> SampleEach(const std::vector<Pose>& poses, const std::string& label,
                                     const ProgressCallback& progress_callback, const Sample& sample) {
  std::vector<CachedSample> samples(poses.size());
  ProgressReporter progress(progress_callback, label, poses.size());
  tbb::parallel_for(std::size_t(0), poses.size(), [&](std::size_t n) {
    samples[n] = sample(poses[n]);
    progress.Advance();
  });
  progress.Finish();
  return samples;
}

}  // namespace

std::vector<CachedSample> SampleField(const FieldSource& source, const std::vector<Pose>& poses,
                                      const std::string& label, const ProgressCallback& progress) {
  return SampleEach(poses, label, progress,
                    [&](const Pose& pose) { return CachedSample{pose, source.Value(pose).phi}; });
}

std::vector<CachedSample> SampleFieldWithGradients(const FieldSource& source, const std::vector<Pose>& poses,
                                                   const std::string& label, const ProgressCallback& progress) {
  return SampleEach(poses, label, progress, [&](const Pose& pose) {
    const FieldGradient g = source.Gradient(pose);
    return CachedSample{pose, g.phi, g.gradient};
  });
}

}  // namespace gf
