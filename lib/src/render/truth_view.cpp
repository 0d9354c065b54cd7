// guidefield — true views: the true mesh and its albedo, supersampled.
#include "guidefield/render/truth_view.h"

#include <limits>
#include <vector>

#include <glm/geometric.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "guidefield/core/error.h"
#include "internal/check.h"

namespace gf {

RenderedView RenderTrueView(const Raycaster& raycaster, const Mesh& mesh, const AlbedoFunction& albedo,
                            const Camera& camera, int width, int height, int supersample) {
  if (supersample < 1 || supersample > 8) {
    throw InputError("supersample must be in [1, 8], got " + std::to_string(supersample));
  }
  // The rays cast are the supersampled image's.
  RequireImageSize(static_cast<long long>(width) * supersample, static_cast<long long>(height) * supersample,
                   "true view (" + std::to_string(supersample) + " x " + std::to_string(supersample) +
                       " rays per pixel)");
  const int s = supersample;
  // The subsample rays of a (W·s) × (H·s) image of the same camera: the
  // camera's intrinsics scale with the size, so subsample (a, b) of pixel
  // (i, j) is the centre of fine pixel (s·i + a, s·j + b).
  const CameraRays rays = MakeCameraRays(camera, width * s, height * s, "true view");
  const std::size_t fine = static_cast<std::size_t>(rays.width) * rays.height;
  std::vector<std::uint32_t> face_ids(fine, kNoHit);
  std::vector<float> distances(fine, 0.0f);
  raycaster.CastRaysInParallel(rays, face_ids.data(), distances.data());
  RenderedView view;
  view.width = width;
  view.height = height;
  view.rgb.assign(3 * static_cast<std::size_t>(width) * height, 0.0f);
  view.state.assign(static_cast<std::size_t>(width) * height, PixelState::kBackground);
  const auto& normals = mesh.FaceNormals();
  const float inverse = 1.0f / static_cast<float>(s * s);
  tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& range) {
    for (int j = range.begin(); j < range.end(); ++j) {
      for (int i = 0; i < width; ++i) {
        glm::vec3 sum(0.0f);
        bool all_hit = true;
        for (int b = 0; b < s && all_hit; ++b) {
          for (int a = 0; a < s; ++a) {
            const std::size_t q = static_cast<std::size_t>(s * j + b) * rays.width + (s * i + a);
            if (face_ids[q] == kNoHit) {
              all_hit = false;
              break;
            }
            const float* d = &rays.directions[3 * q];
            const glm::dvec3 point = rays.eye + static_cast<double>(distances[q]) * glm::dvec3(d[0], d[1], d[2]);
            sum += albedo(point, normals[face_ids[q]]);
          }
        }
        if (!all_hit) continue;
        const std::size_t p = static_cast<std::size_t>(j) * width + i;
        view.rgb[3 * p + 0] = sum.x * inverse;
        view.rgb[3 * p + 1] = sum.y * inverse;
        view.rgb[3 * p + 2] = sum.z * inverse;
        view.state[p] = PixelState::kTextured;
      }
    }
  });
  return view;
}

}  // namespace gf
