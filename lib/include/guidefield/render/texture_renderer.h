// guidefield — what the visitor sees: view-dependent texture mapping as the
// paper does it (Sect. 3.1, 4.1). For each pixel of a view, the ray is cast
// into the reconstructed mesh; the hit point is projected into the chosen
// camera's photograph (equirectangular for an omnidirectional camera; pinhole
// with its intrinsics and lens distortion) and the photo is sampled
// bilinearly — if that camera sees the point: the point's face faces the
// camera, nothing lies between them (a per-pixel occlusion ray, not the
// per-face table, so a partly hidden face is textured only where it is seen),
// and it projects inside the photo. Otherwise the pixel is "unseen": the
// texture has nothing to show there, and it is drawn as such.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "guidefield/raycast/raycaster.h"
#include "guidefield/render/image_error.h"
#include "guidefield/render/photo.h"
#include "guidefield/scene/scene.h"
#include "guidefield/scene/view.h"
#include "guidefield/viz/image.h"

namespace gf {

enum class PixelState : std::uint8_t {
  kBackground = 0,  // the ray hits nothing
  kTextured = 1,    // a colour from the photograph (or, for a true view, the surface)
  kUnseen = 2,      // the ray hits the mesh where the texture's camera does not see it
};

// A rendered view in linear RGB.
struct RenderedView {
  int width = 0, height = 0;
  std::vector<float> rgb;            // 3 per pixel, row-major, row 0 at the top; 0 unless kTextured
  std::vector<PixelState> state;     // one per pixel

  // Share of pixels that are kTextured, [0, 1].
  double Coverage() const;
  // sRGB picture: unseen pixels magenta (255, 0, 255), background black.
  RgbImage ToImage() const;
};

// How a pinhole camera's photo size must relate to its intrinsics' size.
enum class PhotoSize {
  kExact,     // the same size (the photos the model was made from)
  kRescaled,  // any size of the same aspect ratio (within 1 %): the photos
              // were resized after reconstruction, and the intrinsics scale
              // with them (Camera::Project)
};

// Reads the photograph of every camera of `scene` (Scene::PhotoPath). Throws
// InputError naming the photo file if it is missing or unreadable, or its
// size and the camera's if they disagree (per `size`).
std::vector<Photo> LoadScenePhotos(const Scene& scene, PhotoSize size = PhotoSize::kExact);

// E of a rendered view against the true view (render/image_error.h) on the
// pixels both have textured; the views must be the same size. NCC patches
// are patch_size pixels, at most the view's smaller side.
ImageError CompareViews(const RenderedView& rendered, const RenderedView& truth, int patch_size = 8);

class TextureRenderer {
 public:
  // `photos[c]` textures camera c; the scene, the ray caster (of the scene's
  // mesh) and nothing else is kept by reference. Throws InputError if the
  // photo count differs from the camera count, or a pinhole camera's photo
  // is not its intrinsics' size.
  TextureRenderer(const Scene& scene, const Raycaster& raycaster, std::vector<Photo> photos,
                  PhotoSize size = PhotoSize::kExact);

  // Casts the view and textures it from camera `texture`'s photo. Throws
  // InputError if `texture` is not a camera index. Deterministic; uses TBB
  // threads over rows.
  RenderedView Render(const CameraRays& rays, int texture) const;

  // The same from a cast the caller made with Raycaster::CastRays (face ids
  // and distances along the unit rays), so that one cast serves every
  // texture of a view.
  void Texture(const CameraRays& rays, const std::uint32_t* face_ids, const float* distances, int texture,
               RenderedView* out) const;

  const std::vector<Photo>& Photos() const { return photos_; }

 private:
  const Scene& scene_;
  const Raycaster& raycaster_;
  std::vector<Photo> photos_;
};

}  // namespace gf
