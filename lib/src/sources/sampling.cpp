#include "guidefield/sources/sampling.h"

#include <tbb/parallel_for.h>

#include "guidefield/raycast/walkable.h"
#include "internal/progress_reporter.h"

namespace gf {
std::vector<Pose> RandomWalkablePoses(const Scene& scene, const Raycaster& raycaster, std::size_t count,
                                      std::uint64_t seed) {
  const Bounds& b = scene.Settings().bounds;
  SeededRandom random(seed);
  std::vector<Pose> poses;
  for (std::size_t draws = 0; poses.size() < count && draws < 50 * count; ++draws) {
    const double x = random.Uniform(b.xmin, b.xmax), y = random.Uniform(b.ymin, b.ymax);
    const double theta = random.Uniform(0.0, 360.0);
    if (IsWalkable(scene, raycaster, x, y)) poses.push_back({x, y, theta});
  }
  return poses;
}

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

}  // namespace gf
