#include "guidefield/sources/sampling.h"

#include <tbb/parallel_for.h>

#include "guidefield/raycast/walkable.h"
#include "internal/progress_reporter.h"

namespace gf {
std::vector<CachedSample> SampleField(const FieldSource& source, const std::vector<Pose>& poses,
                                      const std::string& label,
                                      const ProgressCallback& progress_callback) {
  std::vector<CachedSample> samples(poses.size());
  ProgressReporter progress(progress_callback, label, poses.size());
  tbb::parallel_for(std::size_t(0), poses.size(), [&](std::size_t n) {
    samples[n] = {poses[n], source.Value(poses[n]).phi};
    progress.Advance();
  });
  progress.Finish();
  return samples;
}

std::vector<CachedSample> SampleFieldWithGradients(const FieldSource& source, const std::vector<Pose>& poses,
                                                   const std::string& label,
                                                   const ProgressCallback& progress_callback) {
  std::vector<CachedSample> samples(poses.size());
  ProgressReporter progress(progress_callback, label, poses.size());
  tbb::parallel_for(std::size_t(0), poses.size(), [&](std::size_t n) {
    const FieldGradient g = source.Gradient(poses[n]);
    CachedSample& sample = samples[n];
    sample.pose = poses[n];
    sample.phi = g.phi;
    sample.gradient = g.gradient;
    sample.has_gradient = true;
    progress.Advance();
  });
  progress.Finish();
  return samples;
}

}  // namespace gf
