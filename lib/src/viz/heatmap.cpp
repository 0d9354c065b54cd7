// guidefield — heatmaps with a labelled colour bar.
#include "guidefield/viz/heatmap.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "guidefield/core/error.h"
#include "guidefield/viz/colormap.h"
#include "guidefield/viz/image.h"
#include "internal/stringprintf.h"

namespace gf {

namespace {

constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kBlack{0, 0, 0};

constexpr int kMargin = 12;       // around everything
constexpr int kGap = 8;           // between the title, the map and the colour bar
constexpr int kTickLength = 4;    // tick marks right of the bar
constexpr int kMinBarHeight = 120;
constexpr int kMaxSide = 1 << 15;  // RgbImage's limit

struct Range {
  double lo, hi;
};

// The colour-map range: the caller's if it is a proper interval, otherwise
// the extent of the finite, unmasked values, widened if it is a single value.
Range ChooseRange(const std::vector<double>& values, const std::vector<std::uint8_t>& mask,
                  const HeatmapOptions& options) {
  if (options.vmin < options.vmax) return {options.vmin, options.vmax};
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!mask.empty() && mask[i] != 0) continue;
    if (!std::isfinite(values[i])) continue;
    lo = std::min(lo, values[i]);
    hi = std::max(hi, values[i]);
  }
  if (!(lo <= hi)) return {0.0, 1.0};  // nothing finite to show
  if (lo < hi) return {lo, hi};
  // All equal: widen by 5 % of the value (or ±0.5 around zero), which puts
  // the value in the middle of the map.
  const double v = lo;
  double half = 0.05 * std::abs(v);
  if (!(v - half < v + half)) half = 0.5;
  return {v - half, v + half};
}

// Tick labels with %.3g, with more digits only when %.3g would print two
// different ticks the same way (a narrow range far from zero).
std::vector<std::string> TickLabels(const std::vector<double>& ticks) {
  std::vector<std::string> labels;
  for (int precision = 3; precision <= 10; ++precision) {
    labels.clear();
    for (double tick : ticks) {
      labels.push_back(StringPrintf("%.*g", precision, tick));
    }
    bool distinct = true;
    for (std::size_t i = 1; i < labels.size(); ++i) distinct = distinct && labels[i] != labels[i - 1];
    if (distinct) break;
  }
  return labels;
}

// A round tick spacing (1, 2 or 5 × 10^k) of at least `minimum`.
double RoundStep(double minimum) {
  const double p = std::pow(10.0, std::floor(std::log10(minimum)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= minimum) return m * p;
  }
  return 10.0 * p;
}

std::string AxisLabel(double value) { return StringPrintf("%g", std::fabs(value) < 1e-9 ? 0.0 : value); }

}  // namespace

RgbImage RenderHeatmap(const std::vector<double>& values, const std::vector<std::uint8_t>& mask,
                       int columns, int rows, const HeatmapOptions& options, HeatmapLayout* layout) {
  if (columns <= 0 || rows <= 0) {
    throw InputError("heatmap: size " + std::to_string(columns) + " x " + std::to_string(rows) +
                     " is not positive");
  }
  const std::size_t cells = static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows);
  if (values.size() != cells) {
    throw InputError("heatmap: " + std::to_string(values.size()) + " values for " +
                     std::to_string(columns) + " x " + std::to_string(rows) + " cells");
  }
  if (!mask.empty() && mask.size() != cells) {
    throw InputError("heatmap: mask has " + std::to_string(mask.size()) + " entries for " +
                     std::to_string(cells) + " values");
  }
  const int ppc = options.pixels_per_cell;
  if (ppc < 1) {
    throw InputError("heatmap: pixels_per_cell is " + std::to_string(ppc) + ", must be at least 1");
  }
  if (!std::isfinite(options.vmin) || !std::isfinite(options.vmax)) {
    throw InputError("heatmap: vmin and vmax must be finite");
  }
  if (static_cast<long long>(columns) * ppc > kMaxSide || static_cast<long long>(rows) * ppc > kMaxSide) {
    throw InputError("heatmap: " + std::to_string(columns) + " x " + std::to_string(rows) +
                     " cells at " + std::to_string(ppc) + " pixels per cell is too large a picture");
  }
  const int map_w = columns * ppc;
  const int map_h = rows * ppc;
  const Range range = ChooseRange(values, mask, options);

  // Text sizes grow with the picture so that labels stay readable.
  const int text_scale = map_h >= 800 ? 3 : map_h >= 200 ? 2 : 1;
  const int title_scale = text_scale + 1;
  const int text_h = RgbImage::TextHeight(text_scale);

  // Colour bar: as tall as the map (but tall enough for its labels),
  // ticks evenly spaced from vmin (bottom) to vmax (top).
  const int bar_h = std::max(map_h, kMinBarHeight * text_scale);
  const int bar_w = 14 * text_scale;
  const int tick_count = bar_h >= 8 * text_h ? 5 : 3;  // labels at least a line apart
  std::vector<double> ticks;
  for (int k = 0; k < tick_count; ++k) {
    const double f = static_cast<double>(k) / (tick_count - 1);
    ticks.push_back(k == tick_count - 1 ? range.hi : range.lo + f * (range.hi - range.lo));
  }
  const std::vector<std::string> labels = TickLabels(ticks);
  int label_w = 0;
  for (const std::string& label : labels) label_w = std::max(label_w, RgbImage::TextWidth(label, text_scale));

  // Vertical layout: title, colour-bar label, then the map and bar side by side.
  int y = kMargin;
  int title_y = -1;
  if (!options.title.empty()) {
    title_y = y;
    y += RgbImage::TextHeight(title_scale) + kGap;
  }
  int bar_label_y = -1;
  if (!options.colorbar_label.empty()) {
    bar_label_y = y;
    y += text_h + kGap;
  }
  const int content_y = y;
  // Axes: tick labels left of the map (y) and under it (x), one unit label.
  double axis_step = 0.0;
  int axis_left_w = 0, axis_bottom_h = 0;
  if (options.axes) {
    const HeatmapOptions::Axes& a = *options.axes;
    axis_step = RoundStep(60.0 / ppc * a.cell);  // at least ~60 pixels apart
    const double y_bottom = a.y_centre_top - (rows - 1) * a.cell;
    for (double v = std::ceil(y_bottom / axis_step) * axis_step; v <= a.y_centre_top + 1e-9; v += axis_step) {
      axis_left_w = std::max(axis_left_w, RgbImage::TextWidth(AxisLabel(v), text_scale));
    }
    axis_left_w += kTickLength * text_scale + 2 * kGap;
    axis_bottom_h = kTickLength * text_scale + kGap + 2 * text_h + kGap;
  }
  const int map_x = kMargin + axis_left_w;
  const int bar_x = map_x + map_w + 2 * kGap;
  const int tick_label_x = bar_x + bar_w + 1 + kTickLength * text_scale + 3 * text_scale;

  const int legend_y = content_y + std::max(map_h + axis_bottom_h, bar_h) + text_h / 2 + kGap;
  const int legend_h = static_cast<int>(options.legend.size()) * (text_h + kGap);
  int width = tick_label_x + label_w + kMargin;
  for (const auto& entry : options.legend) {
    width = std::max(width, map_x + text_h + kGap + RgbImage::TextWidth(entry.second, text_scale) + kMargin);
  }
  width = std::max(width, bar_x + RgbImage::TextWidth(options.colorbar_label, text_scale) + kMargin);
  width = std::max(width, map_x + RgbImage::TextWidth(options.title, title_scale) + kMargin);
  // Tick labels are centred on their ticks, so half a label may stick out.
  const int height =
      content_y + std::max(map_h + axis_bottom_h, bar_h) + text_h / 2 + kMargin + (legend_h > 0 ? legend_h + kGap : 0);
  if (width > kMaxSide || height > kMaxSide) {
    throw InputError("heatmap: the picture would be " + std::to_string(width) + " x " +
                     std::to_string(height) + " pixels, too large");
  }

  RgbImage image(width, height, kWhite);
  if (title_y >= 0) image.DrawText(map_x, title_y, options.title, kBlack, title_scale);
  if (bar_label_y >= 0) image.DrawText(bar_x, bar_label_y, options.colorbar_label, kBlack, text_scale);

  // The map.
  const double span = range.hi - range.lo;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < columns; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * static_cast<std::size_t>(columns) +
                            static_cast<std::size_t>(c);
      const double v = values[i];
      const std::uint8_t m = mask.empty() ? 0 : mask[i];
      const bool masked = m != 0 || !std::isfinite(v);
      Rgb colour = masked ? options.masked_colour : Viridis((v - range.lo) / span);
      if (m >= 2 && static_cast<std::size_t>(m - 2) < options.extra_mask_colours.size()) {
        colour = options.extra_mask_colours[static_cast<std::size_t>(m - 2)];
      }
      const int px = map_x + c * ppc, py = content_y + r * ppc;
      image.FillRect(px, py, px + ppc, py + ppc, colour);
    }
  }
  image.DrawRect(map_x - 1, content_y - 1, map_x + map_w + 1, content_y + map_h + 1, kBlack);

  // The colour bar: the top row is vmax, the bottom row vmin, which is
  // where the end ticks point.
  for (int j = 0; j < bar_h; ++j) {
    const double t = 1.0 - static_cast<double>(j) / (bar_h - 1);
    image.FillRect(bar_x, content_y + j, bar_x + bar_w, content_y + j + 1, Viridis(t));
  }
  image.DrawRect(bar_x - 1, content_y - 1, bar_x + bar_w + 1, content_y + bar_h + 1, kBlack);
  for (int k = 0; k < tick_count; ++k) {
    // Tick k marks the bar row whose colour is (nearly) that of its value:
    // vmin on the bottom row, vmax on the top row.
    const double f = static_cast<double>(k) / (tick_count - 1);
    const int tick_y = content_y + static_cast<int>(std::lround((1.0 - f) * (bar_h - 1)));
    const int tick_x = bar_x + bar_w + 1;
    image.FillRect(tick_x, tick_y, tick_x + kTickLength * text_scale, tick_y + text_scale, kBlack);
    image.DrawText(tick_label_x, tick_y - (text_h - text_scale) / 2, labels[static_cast<std::size_t>(k)],
                   kBlack, text_scale);
  }

  if (options.axes) {
    const HeatmapOptions::Axes& a = *options.axes;
    const int tick = kTickLength * text_scale;
    // x along the bottom: value v sits at column (v − x_centre_first)/cell + ½.
    const double x_last = a.x_centre_first + (columns - 1) * a.cell;
    for (double v = std::ceil((a.x_centre_first - 0.5 * a.cell) / axis_step) * axis_step;
         v <= x_last + 0.5 * a.cell + 1e-9; v += axis_step) {
      const int px = map_x + static_cast<int>(std::lround(((v - a.x_centre_first) / a.cell + 0.5) * ppc));
      image.FillRect(px, content_y + map_h + 1, px + text_scale, content_y + map_h + 1 + tick, kBlack);
      const std::string label = AxisLabel(v);
      image.DrawText(px - RgbImage::TextWidth(label, text_scale) / 2, content_y + map_h + 2 + tick, label, kBlack,
                     text_scale);
    }
    const std::string x_name = "x (" + a.unit + ")";
    image.DrawText(map_x + map_w / 2 - RgbImage::TextWidth(x_name, text_scale) / 2,
                   content_y + map_h + 2 + tick + text_h + kGap / 2, x_name, kBlack, text_scale);
    // y along the left: value v sits at row (y_centre_top − v)/cell + ½.
    const double y_bottom = a.y_centre_top - (rows - 1) * a.cell;
    for (double v = std::ceil((y_bottom - 0.5 * a.cell) / axis_step) * axis_step; v <= a.y_centre_top + 0.5 * a.cell + 1e-9;
         v += axis_step) {
      const int py = content_y + static_cast<int>(std::lround(((a.y_centre_top - v) / a.cell + 0.5) * ppc));
      image.FillRect(map_x - 1 - tick, py, map_x - 1, py + text_scale, kBlack);
      const std::string label = AxisLabel(v);
      image.DrawText(map_x - 2 - tick - kGap / 2 - RgbImage::TextWidth(label, text_scale), py - (text_h - text_scale) / 2,
                     label, kBlack, text_scale);
    }
    image.DrawText(kMargin, content_y + map_h + 2 + tick + text_h + kGap / 2, "y (" + a.unit + ")", kBlack, text_scale);
  }
  for (std::size_t k = 0; k < options.legend.size(); ++k) {
    const int ly = legend_y + static_cast<int>(k) * (text_h + kGap);
    image.FillRect(map_x, ly, map_x + text_h, ly + text_h, options.legend[k].first);
    image.DrawRect(map_x - 1, ly - 1, map_x + text_h + 1, ly + text_h + 1, kBlack);
    image.DrawText(map_x + text_h + kGap, ly, options.legend[k].second, kBlack, text_scale);
  }

  if (layout != nullptr) {
    layout->origin_x = map_x;
    layout->origin_y = content_y;
    layout->pixels_per_cell = ppc;
  }
  return image;
}

}  // namespace gf
