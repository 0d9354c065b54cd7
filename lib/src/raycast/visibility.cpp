#include "guidefield/raycast/visibility.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

namespace gf {
namespace {
// The occlusion ray stops this fraction short of the face centre, so that
// the face itself (and float rounding at its plane) does not occlude it.
constexpr double kShortenFraction = 1e-4;
constexpr std::size_t kPacket = 16;
}  // namespace

VisibilityTable::VisibilityTable(const Scene& scene, const Raycaster& raycaster)
    : face_count_(scene.GetMesh().FaceCount()),
      camera_count_(scene.Cameras().size()),
      visible_(face_count_ * camera_count_, 0) {
  const auto& centres = scene.GetMesh().FaceCentres();
  const auto& normals = scene.GetMesh().FaceNormals();
  const auto& cameras = scene.Cameras();
  const std::size_t packets = (face_count_ + kPacket - 1) / kPacket;
  // Each (camera, packet of 16 faces) cell writes its own entries: no races,
  // and the result is the same whatever the scheduling.
  tbb::parallel_for(tbb::blocked_range2d<std::size_t>(0, camera_count_, 0, packets),
                    [&](const tbb::blocked_range2d<std::size_t>& range) {
    glm::dvec3 origins[kPacket], directions[kPacket];
    double distances[kPacket];
    int valid[kPacket];
    std::uint8_t occluded[kPacket];
    for (std::size_t c = range.rows().begin(); c != range.rows().end(); ++c) {
      const Camera& camera = cameras[c];
      for (std::size_t p = range.cols().begin(); p != range.cols().end(); ++p) {
        bool any = false;
        for (std::size_t lane = 0; lane < kPacket; ++lane) {
          const std::size_t k = p * kPacket + lane;
          valid[lane] = 0;
          origins[lane] = camera.position;
          directions[lane] = glm::dvec3(0.0, 0.0, 1.0);
          distances[lane] = 0.0;
          if (k >= face_count_) continue;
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
          const std::size_t k = p * kPacket + lane;
          if (valid[lane] && !occluded[lane]) visible_[k * camera_count_ + c] = 1;
        }
      }
    }
  });
}

std::size_t VisibilityTable::VisiblePairCount() const {
  std::size_t count = 0;
  for (std::uint8_t v : visible_) count += v;
  return count;
}

}  // namespace gf
