#include "guidefield/raycast/visibility.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>
#include <tbb/parallel_for.h>

#include "internal/memory.h"

namespace gf {
namespace {
// The occlusion ray stops this fraction short of the face centre, so that
// the face itself (and float rounding at its plane) does not occlude it.
constexpr double kShortenFraction = 1e-4;
constexpr std::size_t kPacket = 16;
// Faces per task: a task casts every camera's rays to its faces (one camera
// at a time, so that a packet's rays share their origin) and keeps a
// faces × cameras byte map of its own, 4096 × 500 bytes for 500 cameras.
constexpr std::size_t kFacesPerTask = 4096;

// The visible cameras of one task's faces, in face order.
struct TaskResult {
  std::vector<std::uint32_t> counts;   // per face
  std::vector<std::uint32_t> cameras;  // concatenated, increasing per face
};
}  // namespace

VisibilityTable::VisibilityTable(const Scene& scene, const Raycaster& raycaster)
    : face_count_(scene.GetMesh().FaceCount()), camera_count_(scene.Cameras().size()) {
  const auto& centres = scene.GetMesh().FaceCentres();
  const auto& normals = scene.GetMesh().FaceNormals();
  const auto& cameras = scene.Cameras();
  const std::size_t tasks = (face_count_ + kFacesPerTask - 1) / kFacesPerTask;
  std::vector<TaskResult> results(tasks);
  // Each task writes its own result: no races, and the table is the same
  // whatever the scheduling.
  tbb::parallel_for(std::size_t(0), tasks, [&](std::size_t task) {
    const std::size_t first = task * kFacesPerTask;
    const std::size_t count = std::min(kFacesPerTask, face_count_ - first);
    std::vector<std::uint8_t> seen(count * camera_count_, 0);  // [face][camera]
    glm::dvec3 origins[kPacket], directions[kPacket];
    double distances[kPacket];
    int valid[kPacket];
    std::uint8_t occluded[kPacket];
    for (std::size_t c = 0; c < camera_count_; ++c) {
      const Camera& camera = cameras[c];
      for (std::size_t p = 0; p < count; p += kPacket) {
        bool any = false;
        for (std::size_t lane = 0; lane < kPacket; ++lane) {
          const std::size_t k = first + p + lane;
          valid[lane] = 0;
          origins[lane] = camera.position;
          directions[lane] = glm::dvec3(0.0, 0.0, 1.0);
          distances[lane] = 0.0;
          if (p + lane >= count) continue;
          const glm::dvec3 to_face = centres[k] - camera.position;
          if (!(glm::dot(normals[k], -to_face) > 0.0)) continue;  // back-facing
          if (!camera.ProjectsInside(centres[k])) continue;
          const double distance = glm::length(to_face);
          directions[lane] = to_face / distance;
          distances[lane] = distance * (1.0 - kShortenFraction);
          valid[lane] = 1;
          any = true;
        }
        if (!any) continue;
        raycaster.Occluded16(origins, directions, distances, valid, occluded);
        for (std::size_t lane = 0; lane < kPacket; ++lane) {
          if (valid[lane] && !occluded[lane]) seen[(p + lane) * camera_count_ + c] = 1;
        }
      }
    }
    TaskResult& result = results[task];
    result.counts.assign(count, 0);
    for (std::size_t i = 0; i < count; ++i) {
      for (std::size_t c = 0; c < camera_count_; ++c) {
        if (!seen[i * camera_count_ + c]) continue;
        result.cameras.push_back(static_cast<std::uint32_t>(c));
        ++result.counts[i];
      }
    }
  });
  face_begin_.assign(face_count_ + 1, 0);
  std::size_t pairs = 0;
  for (const TaskResult& result : results) pairs += result.cameras.size();
  // The pairs are held per task already; this guards the table's own copy
  // (the per-task lists are freed as it fills).
  RequireMemory(pairs * sizeof(std::uint32_t) + (face_count_ + 1) * sizeof(std::size_t),
                "the visibility table (" + std::to_string(pairs) + " (face, camera) pairs seen)");
  cameras_.reserve(pairs);
  std::size_t face = 0;
  for (TaskResult& result : results) {
    for (std::uint32_t n : result.counts) {
      face_begin_[face + 1] = face_begin_[face] + n;
      ++face;
    }
    cameras_.insert(cameras_.end(), result.cameras.begin(), result.cameras.end());
    result = TaskResult();
  }
}

bool VisibilityTable::Visible(std::size_t face, std::size_t camera) const {
  const std::uint32_t* begin = VisibleCameras(face);
  const std::uint32_t* end = begin + VisibleCameraCount(face);
  return std::binary_search(begin, end, static_cast<std::uint32_t>(camera));
}

std::size_t VisibilityTable::MemoryBytes() const {
  return face_begin_.capacity() * sizeof(std::uint64_t) + cameras_.capacity() * sizeof(std::uint32_t);
}

}  // namespace gf
