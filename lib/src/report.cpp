#include "guidefield/report.h"

#include <algorithm>
#include <cmath>

#include "guidefield/heatmap.h"

namespace gf {
namespace {
const char* MetricUnit(Metric metric) { return metric == Metric::kProposed ? "phi (Eq. 2, rad^2)" : "phi (Eq. 1, rad)"; }
}  // namespace

void WriteViewPng(const std::string& path, const std::vector<double>& pixel_quality,
                  const std::vector<std::uint8_t>& outside, int width, int height, const std::string& title,
                  Metric metric) {
  HeatmapOptions options;
  options.title = title;
  options.colorbar_label = MetricUnit(metric);
  options.pixels_per_cell = std::max(1, 640 / width);
  RenderHeatmap(pixel_quality, outside, width, height, options).WritePng(path);
}

void WriteSlicePng(const std::string& path, const FieldSlice& slice, const Scene& scene, const std::string& title) {
  // Flip rows so that +y is up in the picture.
  std::vector<double> values(slice.phi.size());
  std::vector<std::uint8_t> mask(slice.phi.size());
  for (int r = 0; r < slice.rows; ++r) {
    const int j = slice.rows - 1 - r;
    for (int i = 0; i < slice.columns; ++i) {
      values[static_cast<std::size_t>(r) * slice.columns + i] = slice.phi[static_cast<std::size_t>(j) * slice.columns + i];
      mask[static_cast<std::size_t>(r) * slice.columns + i] = slice.obstacle[static_cast<std::size_t>(j) * slice.columns + i];
    }
  }
  HeatmapOptions options;
  options.title = title;
  options.colorbar_label = MetricUnit(scene.Settings().metric);
  options.pixels_per_cell = std::max(2, 640 / std::max(slice.columns, slice.rows));
  HeatmapLayout layout;
  RgbImage image = RenderHeatmap(values, mask, slice.columns, slice.rows, options, &layout);
  const double radius = std::max(2.0, 0.25 * layout.pixels_per_cell);
  for (const Camera& camera : scene.Cameras()) {
    const double column = (camera.position.x - slice.x0_m) / slice.step_m + 0.5;
    const double row = (slice.rows - 1) - (camera.position.y - slice.y0_m) / slice.step_m + 0.5;
    if (column < 0 || row < 0 || column > slice.columns || row > slice.rows) continue;
    image.FillDisc(layout.CellToImageX(column), layout.CellToImageY(row), radius + 1.0, {0, 0, 0});
    image.FillDisc(layout.CellToImageX(column), layout.CellToImageY(row), radius, {255, 255, 255});
  }
  image.WritePng(path);
}

}  // namespace gf
