// guidefield — a photograph as the renderer reads it: stored as 8-bit sRGB,
// sampled in linear RGB (light adds linearly, so interpolation and image
// error are computed there; IEC 61966-2-1 transfer curve).
#pragma once

#include <cstdint>
#include <string>

#include <glm/vec3.hpp>

#include "guidefield/viz/image.h"

namespace gf {

// sRGB-encoded byte → linear value in [0, 1] (exact curve, by table).
float SrgbToLinear(std::uint8_t encoded);
// Linear value (clamped to [0, 1]) → nearest sRGB byte.
std::uint8_t LinearToSrgb(float linear);

class Photo {
 public:
  explicit Photo(RgbImage image) : image_(std::move(image)) {}
  // Reads a PNG or JPEG; InputError naming the file otherwise.
  static Photo Load(const std::string& path);

  int Width() const { return image_.Width(); }
  int Height() const { return image_.Height(); }
  const RgbImage& Image() const { return image_; }

  // Bilinear interpolation in linear RGB at image point (u, v), pixels'
  // centres at integer + ½, (0, 0) the top-left corner. With wrap_u the
  // columns wrap around (an equirectangular panorama); otherwise, as rows
  // always do, the edge pixels extend outward.
  glm::vec3 Sample(double u, double v, bool wrap_u) const;

 private:
  RgbImage image_;
};

}  // namespace gf
