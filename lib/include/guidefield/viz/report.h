// guidefield — the pictures the tools write, in one place so that no app
// draws by itself.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "guidefield/field/field.h"
#include "guidefield/field/slice.h"
#include "guidefield/viz/image.h"

namespace gf {

// The paper's Fig. 3(c): per-pixel φ of a view (FieldEvaluator::PixelQuality)
// as a heatmap with a colour bar; pixels that see nothing (outside = 1) are
// grey, pixels the texture's camera does not see (outside = 2) magenta, with
// a legend.
void WriteViewPng(const std::string& path, const std::vector<double>& pixel_quality,
                  const std::vector<std::uint8_t>& outside, int width, int height, const std::string& title,
                  Metric metric, double vmin = 0.0, double vmax = 0.0);

// The paper's Fig. 4/5: Φ over the floor, +y up, obstacles grey, cameras as
// white dots (those within the bounds).
void WriteSlicePng(const std::string& path, const FieldSlice& slice, const Scene& scene, const std::string& title);

// A path drawn over a slice: (x, y) in metres.
struct PathOverlay {
  std::vector<Pose> poses;
  Rgb colour;
};
// WriteSlicePng with paths drawn over it (start marked with a ring).
void WriteSliceWithPathsPng(const std::string& path, const FieldSlice& slice, const Scene& scene,
                            const std::string& title, const std::vector<PathOverlay>& paths);

// A line chart drawn by gnuplot from `directory`/`csv_name` (kept for
// re-plotting): one line per series, y from its column and x from its
// x_column (1-based indices; x from column 1 unless told).
// Writes `name`.gp, and `name`.svg and `name`.png if gnuplot is present.
struct ChartSeries {
  int column;
  std::string title;
  int x_column = 1;
};
void WriteLineChart(const std::string& directory, const std::string& name, const std::string& csv_name,
                    const std::string& title, const std::string& xlabel, const std::string& ylabel,
                    const std::vector<ChartSeries>& series);

}  // namespace gf
