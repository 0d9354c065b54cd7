#include "guidefield/viz/report.h"

#include <algorithm>
#include <cmath>

#include "guidefield/viz/chart.h"
#include "guidefield/viz/heatmap.h"

#include <sstream>

namespace gf {
namespace {
const char* MetricUnit(Metric metric) { return metric == Metric::kProposed ? "phi (Eq. 2, rad^2)" : "phi (Eq. 1, rad)"; }
}  // namespace

void WriteViewPng(const std::string& path, const std::vector<double>& pixel_quality,
                  const std::vector<std::uint8_t>& outside, int width, int height, const std::string& title,
                  Metric metric, double vmin, double vmax) {
  HeatmapOptions options;
  options.vmin = vmin;
  options.vmax = vmax;
  options.title = title;
  options.colorbar_label = MetricUnit(metric);
  options.pixels_per_cell = std::max(1, 640 / width);
  // Neither "no value" is a value on the scale: C_invisible (what an unseen
  // pixel counts) would otherwise be drawn as the colour of 0.25.
  options.masked_colour = {128, 128, 128};
  options.extra_mask_colours = {{255, 0, 255}};
  options.legend = {{{128, 128, 128}, "nothing hit (outside the model): counts C_invisible"},
                    {{255, 0, 255}, "not seen by this texture's camera: counts C_invisible"}};
  RenderHeatmap(pixel_quality, outside, width, height, options).WritePng(path);
}

void WriteSlicePng(const std::string& path, const FieldSlice& slice, const Scene& scene, const std::string& title) {
  WriteSliceWithPathsPng(path, slice, scene, title, {});
}

void WriteSliceWithPathsPng(const std::string& path, const FieldSlice& slice, const Scene& scene,
                            const std::string& title, const std::vector<PathOverlay>& paths) {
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
  options.axes = HeatmapOptions::Axes{slice.x0_m, slice.y0_m + (slice.rows - 1) * slice.step_m, slice.step_m, "m"};
  options.masked_colour = {128, 128, 128};
  const double eye = scene.Settings().eye_height_m;
  options.legend = {{{128, 128, 128}, "not walkable (an object, or outside the model)"},
                    {{255, 255, 255}, "camera within 0.5 m of the eye height"},
                    {{170, 170, 170}, "camera at another height (small)"}};
  HeatmapLayout layout;
  RgbImage image = RenderHeatmap(values, mask, slice.columns, slice.rows, options, &layout);
  const double radius = std::max(2.0, 0.25 * layout.pixels_per_cell);
  for (const Camera& camera : scene.Cameras()) {
    const double column = (camera.position.x - slice.x0_m) / slice.step_m + 0.5;
    const double row = (slice.rows - 1) - (camera.position.y - slice.y0_m) / slice.step_m + 0.5;
    if (column < 0 || row < 0 || column > slice.columns || row > slice.rows) continue;
    // Cameras near the eye height are what the visitor's views resemble; the
    // others (a drone's, a tripod's on a gallery) are drawn faint.
    const bool near_eye = std::fabs(camera.position.z - eye) <= 0.5;
    const double r = near_eye ? radius : 0.6 * radius;
    image.FillDisc(layout.CellToImageX(column), layout.CellToImageY(row), r + 1.0, {0, 0, 0});
    image.FillDisc(layout.CellToImageX(column), layout.CellToImageY(row), r,
                   near_eye ? Rgb{255, 255, 255} : Rgb{170, 170, 170});
  }
  auto to_image = [&](const Pose& p, double* x, double* y) {
    *x = layout.CellToImageX((p.x_m - slice.x0_m) / slice.step_m + 0.5);
    *y = layout.CellToImageY((slice.rows - 1) - (p.y_m - slice.y0_m) / slice.step_m + 0.5);
  };
  for (const PathOverlay& overlay : paths) {
    for (std::size_t k = 1; k < overlay.poses.size(); ++k) {
      double x0, y0, x1, y1;
      to_image(overlay.poses[k - 1], &x0, &y0);
      to_image(overlay.poses[k], &x1, &y1);
      image.DrawLine(x0, y0, x1, y1, overlay.colour, 2.5);
    }
    if (!overlay.poses.empty()) {
      double x, y;
      to_image(overlay.poses.front(), &x, &y);
      image.FillDisc(x, y, radius + 3.0, overlay.colour);
      image.FillDisc(x, y, radius + 1.0, {0, 0, 0});
    }
  }
  image.WritePng(path);
}

void WriteLineChart(const std::string& directory, const std::string& name, const std::string& csv_name,
                    const std::string& title, const std::string& xlabel, const std::string& ylabel,
                    const std::vector<ChartSeries>& series) {
  std::ostringstream gp;
  gp << "# Re-plot with: gnuplot " << name << ".gp (reads " << csv_name << ")\n"
     << "set datafile separator ','\nset key outside right top\nset grid\n"
     << "set title '" << title << "'\nset xlabel '" << xlabel << "'\nset ylabel '" << ylabel << "'\n";
  std::ostringstream plot;
  plot << "plot ";
  for (std::size_t k = 0; k < series.size(); ++k) {
    plot << (k ? ", " : "") << "'" << csv_name << "' using " << series[k].x_column << ":" << series[k].column << " every ::1 with lines lw 2 title '"
         << series[k].title << "'";
  }
  // noenhanced: titles are shown as written (gnuplot would make "_t" a subscript).
  gp << "set terminal svg size 900,500 dynamic noenhanced font 'Helvetica,13'\nset output '" << name << ".svg'\n"
     << plot.str() << "\n"
     << "set terminal pngcairo size 900,500 noenhanced font 'Helvetica,12'\nset output '" << name << ".png'\nreplot\n";
  RunGnuplot(directory, name, gp.str());
}

}  // namespace gf
