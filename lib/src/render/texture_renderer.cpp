// guidefield — view-dependent texture mapping from the photographs.
#include "guidefield/render/texture_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "guidefield/core/error.h"
#include "internal/check.h"

namespace gf {
namespace {

// An occlusion ray from the camera stops this fraction of the way short of
// the point (and at least kMinGap short), so that the point's own face does
// not count as hiding it. 1 mm at 1 m: the mesh's float coordinates are good
// to ~1 µm at room scale.
constexpr double kOcclusionShortfall = 1e-3;
constexpr double kMinGap_m = 1e-4;

void CheckPhotoSize(const Scene& scene, std::size_t c, const Photo& photo, const std::string& photo_name,
                    PhotoSize size) {
  const Camera& camera = scene.Cameras()[c];
  if (camera.model != CameraModel::kPinhole) return;
  const PinholeIntrinsics& k = camera.intrinsics;
  if (size == PhotoSize::kRescaled) {
    const double photo_aspect = static_cast<double>(photo.Width()) / photo.Height();
    const double camera_aspect = static_cast<double>(k.width) / k.height;
    if (std::abs(photo_aspect / camera_aspect - 1.0) <= 0.01) return;
    throw InputError(photo_name + ": image is " + std::to_string(photo.Width()) + " x " +
                     std::to_string(photo.Height()) + " pixels, not the aspect ratio of camera " + std::to_string(c) +
                     " (" + camera.name + ") of " + scene.Source() + ", " + std::to_string(k.width) + " x " +
                     std::to_string(k.height) + " (more than 1 % apart)");
  }
  if (photo.Width() != k.width || photo.Height() != k.height) {
    throw InputError(photo_name + ": image is " + std::to_string(photo.Width()) + " x " +
                     std::to_string(photo.Height()) + " pixels but camera " + std::to_string(c) + " (" + camera.name +
                     ") of " + scene.Source() + " is " + std::to_string(k.width) + " x " + std::to_string(k.height));
  }
}

}  // namespace

double RenderedView::Coverage() const {
  if (state.empty()) return 0.0;
  std::size_t textured = 0;
  for (PixelState s : state) textured += s == PixelState::kTextured ? 1 : 0;
  return static_cast<double>(textured) / static_cast<double>(state.size());
}

RgbImage RenderedView::ToImage() const {
  RgbImage image(width, height, Rgb{0, 0, 0});
  for (int j = 0; j < height; ++j) {
    for (int i = 0; i < width; ++i) {
      const std::size_t p = static_cast<std::size_t>(j) * width + i;
      if (state[p] == PixelState::kUnseen) {
        image.Set(i, j, Rgb{255, 0, 255});
      } else if (state[p] == PixelState::kTextured) {
        image.Set(i, j, Rgb{LinearToSrgb(rgb[3 * p]), LinearToSrgb(rgb[3 * p + 1]), LinearToSrgb(rgb[3 * p + 2])});
      }
    }
  }
  return image;
}

ImageError CompareViews(const RenderedView& rendered, const RenderedView& truth, int patch_size) {
  GF_CHECK(rendered.width == truth.width && rendered.height == truth.height);
  std::vector<std::uint8_t> valid(rendered.state.size(), 0);
  for (std::size_t p = 0; p < valid.size(); ++p) {
    valid[p] = rendered.state[p] == PixelState::kTextured && truth.state[p] == PixelState::kTextured;
  }
  return CompareImages(rendered.rgb.data(), truth.rgb.data(), valid.data(), rendered.width, rendered.height,
                       std::min({patch_size, rendered.width, rendered.height}));
}

std::vector<Photo> LoadScenePhotos(const Scene& scene, PhotoSize size) {
  std::vector<Photo> photos;
  photos.reserve(scene.Cameras().size());
  for (std::size_t c = 0; c < scene.Cameras().size(); ++c) {
    const std::string path = scene.PhotoPath(c);
    photos.push_back(Photo::Load(path));
    CheckPhotoSize(scene, c, photos.back(), path, size);
  }
  return photos;
}

TextureRenderer::TextureRenderer(const Scene& scene, const Raycaster& raycaster, std::vector<Photo> photos,
                                 PhotoSize size)
    : scene_(scene), raycaster_(raycaster), photos_(std::move(photos)) {
  if (photos_.size() != scene_.Cameras().size()) {
    throw InputError(scene_.Source() + ": " + std::to_string(photos_.size()) + " photos for " +
                     std::to_string(scene_.Cameras().size()) + " cameras");
  }
  for (std::size_t c = 0; c < photos_.size(); ++c) CheckPhotoSize(scene_, c, photos_[c], "photo " + std::to_string(c), size);
}

RenderedView TextureRenderer::Render(const CameraRays& rays, int texture) const {
  const std::size_t pixels = static_cast<std::size_t>(rays.width) * rays.height;
  std::vector<std::uint32_t> face_ids(pixels, kNoHit);
  std::vector<float> distances(pixels, 0.0f);
  raycaster_.CastRaysInParallel(rays, face_ids.data(), distances.data());
  RenderedView view;
  Texture(rays, face_ids.data(), distances.data(), texture, &view);
  return view;
}

void TextureRenderer::Texture(const CameraRays& rays, const std::uint32_t* face_ids, const float* distances,
                              int texture, RenderedView* out) const {
  GF_CHECK(out != nullptr);
  if (texture < 0 || static_cast<std::size_t>(texture) >= photos_.size()) {
    throw InputError("texture " + std::to_string(texture) + " is not a camera index (0-" +
                     std::to_string(photos_.size() - 1) + ")");
  }
  const Camera& camera = scene_.Cameras()[static_cast<std::size_t>(texture)];
  const Photo& photo = photos_[static_cast<std::size_t>(texture)];
  const bool wrap = camera.model == CameraModel::kOmnidirectional;
  const auto& normals = scene_.GetMesh().FaceNormals();
  const std::size_t pixels = static_cast<std::size_t>(rays.width) * rays.height;
  out->width = rays.width;
  out->height = rays.height;
  out->rgb.assign(3 * pixels, 0.0f);
  out->state.assign(pixels, PixelState::kBackground);

  // Sixteen pixels at a time: the occlusion rays of neighbouring pixels from
  // one camera centre form a coherent packet.
  const std::size_t blocks = (pixels + 15) / 16;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 64), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t block = range.begin(); block < range.end(); ++block) {
      glm::dvec3 origins[16], directions[16];
      double max_distances[16];
      int valid[16] = {};
      glm::dvec2 photo_pixel[16];
      std::uint8_t occluded[16];
      bool any = false;
      for (int lane = 0; lane < 16; ++lane) {
        const std::size_t p = block * 16 + static_cast<std::size_t>(lane);
        if (p >= pixels || face_ids[p] == kNoHit) continue;
        out->state[p] = PixelState::kUnseen;
        const float* d = &rays.directions[3 * p];
        const glm::dvec3 point = rays.eye + static_cast<double>(distances[p]) * glm::dvec3(d[0], d[1], d[2]);
        const glm::dvec3 to_camera = camera.position - point;
        const double distance = glm::length(to_camera);
        // The face must face the camera (its photo shows the front side).
        if (!(distance > 0.0) || !(glm::dot(normals[face_ids[p]], to_camera) > 0.0)) continue;
        if (!camera.Project(point, photo.Width(), photo.Height(), &photo_pixel[lane])) continue;
        origins[lane] = camera.position;
        directions[lane] = -to_camera / distance;
        max_distances[lane] = std::max(0.0, distance - std::max(kMinGap_m, kOcclusionShortfall * distance));
        valid[lane] = 1;
        any = true;
      }
      if (!any) continue;
      raycaster_.Occluded16(origins, directions, max_distances, valid, occluded);
      for (int lane = 0; lane < 16; ++lane) {
        if (!valid[lane] || occluded[lane]) continue;
        const std::size_t p = block * 16 + static_cast<std::size_t>(lane);
        const glm::vec3 colour = photo.Sample(photo_pixel[lane].x, photo_pixel[lane].y, wrap);
        out->rgb[3 * p + 0] = colour.x;
        out->rgb[3 * p + 1] = colour.y;
        out->rgb[3 * p + 2] = colour.z;
        out->state[p] = PixelState::kTextured;
      }
    }
  });
}

}  // namespace gf
