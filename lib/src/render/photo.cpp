// guidefield — photographs: sRGB decoding and bilinear sampling.
#include "guidefield/render/photo.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace gf {
namespace {

std::array<float, 256> MakeDecodeTable() {
  std::array<float, 256> table{};
  for (int i = 0; i < 256; ++i) {
    const double c = i / 255.0;
    table[static_cast<std::size_t>(i)] =
        static_cast<float>(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
  }
  return table;
}

const std::array<float, 256>& DecodeTable() {
  static const std::array<float, 256> table = MakeDecodeTable();
  return table;
}

}  // namespace

float SrgbToLinear(std::uint8_t encoded) { return DecodeTable()[encoded]; }

std::uint8_t LinearToSrgb(float linear) {
  if (!(linear > 0.0f)) return 0;  // also NaN
  const double c = std::min(static_cast<double>(linear), 1.0);
  const double encoded = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
  const long rounded = std::lround(encoded * 255.0);
  return static_cast<std::uint8_t>(std::clamp(rounded, 0L, 255L));
}

Photo Photo::Load(const std::string& path) { return Photo(RgbImage::Load(path)); }

glm::vec3 Photo::Sample(double u, double v, bool wrap_u) const {
  const int w = image_.Width(), h = image_.Height();
  const double x = u - 0.5, y = v - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const float tx = static_cast<float>(x - fx), ty = static_cast<float>(y - fy);
  const auto column = [&](double c) {
    long i = static_cast<long>(c);
    if (wrap_u) {
      i %= w;
      if (i < 0) i += w;
      return static_cast<int>(i);
    }
    return static_cast<int>(std::clamp(i, 0L, static_cast<long>(w - 1)));
  };
  const auto row = [&](double r) { return static_cast<int>(std::clamp(static_cast<long>(r), 0L, static_cast<long>(h - 1))); };
  const int i0 = column(fx), i1 = column(fx + 1.0), j0 = row(fy), j1 = row(fy + 1.0);
  const std::array<float, 256>& decode = DecodeTable();
  const std::uint8_t* pixels = image_.Pixels().data();
  const auto texel = [&](int i, int j) {
    const std::uint8_t* p = pixels + 3 * (static_cast<std::size_t>(j) * w + i);
    return glm::vec3(decode[p[0]], decode[p[1]], decode[p[2]]);
  };
  const glm::vec3 top = texel(i0, j0) * (1.0f - tx) + texel(i1, j0) * tx;
  const glm::vec3 bottom = texel(i0, j1) * (1.0f - tx) + texel(i1, j1) * tx;
  return top * (1.0f - ty) + bottom * ty;
}

}  // namespace gf
