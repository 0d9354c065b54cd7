// guidefield — heatmaps with a colour bar: the paper's Fig. 3(c) (per-pixel
// quality of a view) and Fig. 4/5 (Φ over the floor).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "guidefield/viz/image.h"

namespace gf {

struct HeatmapOptions {
  std::string title;           // drawn above the map; may be empty
  std::string colorbar_label;  // drawn beside the colour bar
  // Range of the colour map. If vmin >= vmax the range is taken from the
  // finite, unmasked values (and widened a little if they are all equal).
  double vmin = 0.0;
  double vmax = 0.0;
  int pixels_per_cell = 4;     // each value becomes a square of this size
  Rgb masked_colour{128, 128, 128};  // masked cells (e.g. obstacles)
  // Cells whose mask value is m ≥ 2 are drawn in extra_mask_colours[m − 2]
  // (masked_colour if there is no such entry): kinds of "no value" told apart,
  // in colours that are not on the scale.
  std::vector<Rgb> extra_mask_colours;
  // One line under the map per entry: a swatch of the colour and its meaning.
  std::vector<std::pair<Rgb, std::string>> legend;
  // Axes in world units along the bottom and the left of the map, ticks at
  // round values: the centre of cell column c is at x = x_centre_first +
  // c·cell, of row r (row 0 at the top) at y = y_centre_top − r·cell.
  struct Axes {
    double x_centre_first = 0.0;
    double y_centre_top = 0.0;
    double cell = 1.0;
    std::string unit = "m";
  };
  std::optional<Axes> axes;
};

// Where the map sits in the image, so that callers can overlay markers and
// paths in cell coordinates (column, row; row 0 at the top, cell centres at
// integer + 0.5).
struct HeatmapLayout {
  int origin_x = 0, origin_y = 0;  // image pixel of the map's top-left corner
  int pixels_per_cell = 1;
  double CellToImageX(double column) const { return origin_x + column * pixels_per_cell; }
  double CellToImageY(double row) const { return origin_y + row * pixels_per_cell; }
};

// Renders `values` (columns × rows, row-major, row 0 at the top) with the
// viridis map and a labelled colour bar (at least 3 tick values). `mask` is
// empty or has one entry per value; a non-zero entry, or a non-finite value,
// is drawn in masked_colour. Throws InputError if the sizes disagree.
RgbImage RenderHeatmap(const std::vector<double>& values, const std::vector<std::uint8_t>& mask,
                       int columns, int rows, const HeatmapOptions& options,
                       HeatmapLayout* layout = nullptr);

}  // namespace gf
