// guidefield — error heatmaps and resampled photographs.
#include "guidefield/render/view_pictures.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "guidefield/core/error.h"
#include "guidefield/viz/heatmap.h"

namespace gf {

RgbImage ErrorHeatmap(const RenderedView& rendered, const RenderedView& truth, const std::string& title, double vmax) {
  if (rendered.width != truth.width || rendered.height != truth.height) {
    throw InputError("error heatmap: the views differ in size");
  }
  const std::size_t pixels = rendered.state.size();
  std::vector<double> error(pixels, 0.0);
  std::vector<std::uint8_t> mask(pixels, 1);
  for (std::size_t p = 0; p < pixels; ++p) {
    if (rendered.state[p] != PixelState::kTextured || truth.state[p] != PixelState::kTextured) continue;
    mask[p] = 0;
    for (int k = 0; k < 3; ++k) error[p] += std::abs(rendered.rgb[3 * p + k] - truth.rgb[3 * p + k]) / 3.0;
  }
  HeatmapOptions options;
  options.title = title;
  options.colorbar_label = "|rendered - true|, linear RGB";
  options.vmin = 0.0;
  options.vmax = vmax;
  if (!(vmax > 0.0)) {
    double largest = 0.0;
    for (std::size_t p = 0; p < pixels; ++p) largest = mask[p] ? largest : std::max(largest, error[p]);
    options.vmax = largest > 0.0 ? largest : 1.0;
  }
  options.pixels_per_cell = std::max(1, 640 / std::max(1, rendered.width));
  return RenderHeatmap(error, mask, rendered.width, rendered.height, options);
}

RenderedView ResamplePhoto(const Photo& photo, int width, int height) {
  if (width < 1 || height < 1) throw InputError("resampled photo: size must be positive");
  RenderedView view;
  view.width = width;
  view.height = height;
  view.rgb.assign(3 * static_cast<std::size_t>(width) * height, 0.0f);
  view.state.assign(static_cast<std::size_t>(width) * height, PixelState::kTextured);
  const double sx = static_cast<double>(photo.Width()) / width, sy = static_cast<double>(photo.Height()) / height;
  const RgbImage& image = photo.Image();
  for (int j = 0; j < height; ++j) {
    // Photo rows whose centres lie in [j·sy, (j + 1)·sy).
    const int r0 = std::min(photo.Height() - 1, std::max(0, static_cast<int>(std::ceil(j * sy - 0.5))));
    const int r1 = std::max(r0 + 1, std::min(photo.Height(), static_cast<int>(std::ceil((j + 1) * sy - 0.5))));
    for (int i = 0; i < width; ++i) {
      const int c0 = std::min(photo.Width() - 1, std::max(0, static_cast<int>(std::ceil(i * sx - 0.5))));
      const int c1 = std::max(c0 + 1, std::min(photo.Width(), static_cast<int>(std::ceil((i + 1) * sx - 0.5))));
      double sum[3] = {0.0, 0.0, 0.0};
      int count = 0;
      for (int r = r0; r < std::min(r1, photo.Height()); ++r) {
        for (int c = c0; c < std::min(c1, photo.Width()); ++c) {
          const Rgb px = image.Get(c, r);
          sum[0] += SrgbToLinear(px.r);
          sum[1] += SrgbToLinear(px.g);
          sum[2] += SrgbToLinear(px.b);
          ++count;
        }
      }
      const std::size_t p = static_cast<std::size_t>(j) * width + i;
      for (int k = 0; k < 3; ++k) view.rgb[3 * p + k] = static_cast<float>(count ? sum[k] / count : 0.0);
    }
  }
  return view;
}

}  // namespace gf
