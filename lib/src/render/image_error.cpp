// guidefield — rendered view against true view: MAE and patch 1 − NCC.
//
// Two passes per patch (means, then centred sums) rather than the one-pass
// Σab − Σa Σb / n, whose cancellation would make near-flat patches noisy
// right where the flatness threshold decides.
#include "guidefield/render/image_error.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "guidefield/core/error.h"
#include "internal/check.h"

namespace gf {
namespace {

constexpr double kFlatSigma = 1e-6;  // below this a patch has no structure
constexpr double kSameMean = 1e-6;   // two flat patches with means this close agree

double Luminance(const float* rgb) {
  return 0.2126 * static_cast<double>(rgb[0]) + 0.7152 * static_cast<double>(rgb[1]) +
         0.0722 * static_cast<double>(rgb[2]);
}

// NCC of two equally long luminance samples, with the flat-patch rules of
// CompareImages.
double PatchNcc(const std::vector<double>& a, const std::vector<double>& b) {
  GF_CHECK_EQ(a.size(), b.size());
  GF_CHECK(!a.empty());
  const double n = static_cast<double>(a.size());
  double mean_a = 0.0, mean_b = 0.0;
  for (std::size_t p = 0; p < a.size(); ++p) {
    mean_a += a[p];
    mean_b += b[p];
  }
  mean_a /= n;
  mean_b /= n;
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (std::size_t p = 0; p < a.size(); ++p) {
    const double da = a[p] - mean_a, db = b[p] - mean_b;
    sab += da * db;
    saa += da * da;
    sbb += db * db;
  }
  const double sigma_a = std::sqrt(saa / n), sigma_b = std::sqrt(sbb / n);
  const bool flat_a = sigma_a < kFlatSigma, flat_b = sigma_b < kFlatSigma;
  if (flat_a && flat_b) return std::abs(mean_a - mean_b) <= kSameMean ? 1.0 : 0.0;
  if (flat_a || flat_b) return 0.0;
  const double ncc = (sab / n) / (sigma_a * sigma_b);
  return std::clamp(ncc, -1.0, 1.0);
}

}  // namespace

ImageError CompareImages(const float* rendered_rgb, const float* true_rgb, const std::uint8_t* valid, int width,
                         int height, int patch_size) {
  if (width <= 0 || height <= 0) {
    throw InputError("CompareImages: image is " + std::to_string(width) + " × " + std::to_string(height) +
                     ", both sides must be positive");
  }
  if (patch_size < 2) {
    throw InputError("CompareImages: patch_size is " + std::to_string(patch_size) + ", must be at least 2");
  }
  if (rendered_rgb == nullptr || true_rgb == nullptr || valid == nullptr) {
    throw InputError("CompareImages: an image or the valid mask is null");
  }
  const auto w = static_cast<std::size_t>(width), h = static_cast<std::size_t>(height);

  ImageError result;
  double abs_sum = 0.0;
  for (std::size_t j = 0; j < h; ++j) {
    for (std::size_t i = 0; i < w; ++i) {
      const std::size_t pixel = j * w + i;
      if (valid[pixel] == 0) continue;
      const float* a = rendered_rgb + 3 * pixel;
      const float* b = true_rgb + 3 * pixel;
      double pixel_sum = 0.0;
      for (int c = 0; c < 3; ++c) {
        if (!std::isfinite(a[c]) || !std::isfinite(b[c])) {
          throw InputError("CompareImages: pixel (" + std::to_string(i) + ", " + std::to_string(j) +
                           ") is valid but not finite");
        }
        pixel_sum += std::abs(static_cast<double>(a[c]) - static_cast<double>(b[c]));
      }
      abs_sum += pixel_sum / 3.0;
      ++result.pixels;
    }
  }
  result.coverage = static_cast<double>(result.pixels) / (static_cast<double>(w) * static_cast<double>(h));
  if (result.pixels > 0) result.mean_absolute_error = abs_sum / static_cast<double>(result.pixels);

  const auto s = static_cast<std::size_t>(patch_size);
  std::vector<double> ya(s * s), yb(s * s);
  double ncc_error_sum = 0.0;
  for (std::size_t pj = 0; pj + s <= h; pj += s) {
    for (std::size_t pi = 0; pi + s <= w; pi += s) {
      bool complete = true;
      for (std::size_t j = pj; j < pj + s && complete; ++j) {
        for (std::size_t i = pi; i < pi + s; ++i) {
          if (valid[j * w + i] == 0) {
            complete = false;
            break;
          }
        }
      }
      if (!complete) continue;
      for (std::size_t dj = 0; dj < s; ++dj) {
        for (std::size_t di = 0; di < s; ++di) {
          const std::size_t pixel = (pj + dj) * w + (pi + di);
          ya[dj * s + di] = Luminance(rendered_rgb + 3 * pixel);
          yb[dj * s + di] = Luminance(true_rgb + 3 * pixel);
        }
      }
      ncc_error_sum += 1.0 - PatchNcc(ya, yb);
      ++result.patches;
    }
  }
  if (result.patches > 0) result.ncc_error = ncc_error_sum / static_cast<double>(result.patches);
  return result;
}

}  // namespace gf
