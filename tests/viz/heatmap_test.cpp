#include "guidefield/viz/heatmap.h"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "guidefield/viz/colormap.h"
#include "guidefield/viz/image.h"
#include "test_util.h"

namespace gf {
namespace {

bool Same(Rgb a, Rgb b) { return a.r == b.r && a.g == b.g && a.b == b.b; }

// Every pixel of cell (column, row) has colour `expected`.
void ExpectCell(const RgbImage& image, const HeatmapLayout& layout, int column, int row, Rgb expected) {
  const int x0 = static_cast<int>(layout.CellToImageX(column));
  const int y0 = static_cast<int>(layout.CellToImageY(row));
  for (int y = y0; y < y0 + layout.pixels_per_cell; ++y) {
    for (int x = x0; x < x0 + layout.pixels_per_cell; ++x) {
      const Rgb got = image.Get(x, y);
      EXPECT_TRUE(Same(got, expected)) << "cell " << column << "," << row << " pixel " << x << "," << y
                                       << ": " << int(got.r) << " " << int(got.g) << " " << int(got.b);
    }
  }
}

int CountColour(const RgbImage& image, Rgb colour) {
  int count = 0;
  for (int y = 0; y < image.Height(); ++y) {
    for (int x = 0; x < image.Width(); ++x) count += Same(image.Get(x, y), colour) ? 1 : 0;
  }
  return count;
}

HeatmapOptions Options(double vmin, double vmax, int ppc = 4) {
  HeatmapOptions options;
  options.title = "test map";
  options.colorbar_label = "value";
  options.vmin = vmin;
  options.vmax = vmax;
  options.pixels_per_cell = ppc;
  return options;
}

TEST(HeatmapTest, CellsHaveTheirViridisColours) {
  HeatmapLayout layout;
  const RgbImage image = RenderHeatmap({0.0, 1.0}, {}, 2, 1, Options(0.0, 1.0, 5), &layout);
  EXPECT_EQ(layout.pixels_per_cell, 5);
  EXPECT_GT(layout.origin_x, 0);
  EXPECT_GT(layout.origin_y, 0);  // below the title
  ASSERT_LE(layout.origin_x + 10, image.Width());
  ASSERT_LE(layout.origin_y + 5, image.Height());
  ExpectCell(image, layout, 0, 0, Viridis(0.0));
  ExpectCell(image, layout, 1, 0, Viridis(1.0));
  // Cell centres map to the middle of their squares.
  EXPECT_DOUBLE_EQ(layout.CellToImageX(1.5), layout.origin_x + 7.5);
  EXPECT_DOUBLE_EQ(layout.CellToImageY(0.5), layout.origin_y + 2.5);
}

TEST(HeatmapTest, RowZeroIsAtTheTop) {
  HeatmapLayout layout;
  // 1 column, 2 rows: top 1, bottom 0.
  const RgbImage image = RenderHeatmap({1.0, 0.0}, {}, 1, 2, Options(0.0, 1.0), &layout);
  ExpectCell(image, layout, 0, 0, Viridis(1.0));
  ExpectCell(image, layout, 0, 1, Viridis(0.0));
}

TEST(HeatmapTest, IntermediateValuesUseTheRange) {
  HeatmapLayout layout;
  const RgbImage image = RenderHeatmap({10.0, 15.0, 20.0, 30.0}, {}, 4, 1, Options(10.0, 20.0), &layout);
  ExpectCell(image, layout, 0, 0, Viridis(0.0));
  ExpectCell(image, layout, 1, 0, Viridis(0.5));
  ExpectCell(image, layout, 2, 0, Viridis(1.0));
  ExpectCell(image, layout, 3, 0, Viridis(1.0));  // clamped
}

TEST(HeatmapTest, MaskedAndNonFiniteCellsUseMaskedColour) {
  HeatmapOptions options = Options(0.0, 1.0);
  options.masked_colour = Rgb{255, 0, 255};
  HeatmapLayout layout;
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();
  const RgbImage image =
      RenderHeatmap({0.0, 0.5, nan, inf}, {0, 1, 0, 0}, 4, 1, options, &layout);
  ExpectCell(image, layout, 0, 0, Viridis(0.0));
  ExpectCell(image, layout, 1, 0, options.masked_colour);
  ExpectCell(image, layout, 2, 0, options.masked_colour);
  ExpectCell(image, layout, 3, 0, options.masked_colour);
  EXPECT_EQ(CountColour(image, options.masked_colour), 3 * 16);
}

TEST(HeatmapTest, KindsOfMaskHaveTheirOwnColoursAndALegend) {
  HeatmapOptions options = Options(0.0, 1.0);
  options.masked_colour = Rgb{128, 128, 128};
  options.extra_mask_colours = {Rgb{255, 0, 255}};
  HeatmapLayout layout;
  const RgbImage plain = RenderHeatmap({0.0, 0.5, 0.7, 1.0}, {0, 1, 2, 3}, 4, 1, options, &layout);
  ExpectCell(plain, layout, 0, 0, Viridis(0.0));
  ExpectCell(plain, layout, 1, 0, options.masked_colour);
  ExpectCell(plain, layout, 2, 0, Rgb{255, 0, 255});  // mask 2: the first extra colour
  ExpectCell(plain, layout, 3, 0, options.masked_colour);  // mask 3: no entry, the masked colour
  // A legend adds a swatch and a line of text per entry, below the map.
  options.legend = {{Rgb{255, 0, 255}, "not seen"}};
  const RgbImage with_legend = RenderHeatmap({0.0, 0.5, 0.7, 1.0}, {0, 1, 2, 3}, 4, 1, options, &layout);
  EXPECT_GT(with_legend.Height(), plain.Height());
  EXPECT_GT(CountColour(with_legend, Rgb{255, 0, 255}), CountColour(plain, Rgb{255, 0, 255}));
}

TEST(HeatmapTest, AxesHaveTicksAtRoundValuesWhereTheyBelong) {
  // Ten 1 m cells from x = 0 to 10 m (centres at 0.5 … 9.5), 20 pixels each:
  // ticks at least 60 px apart are 5 m apart, at x = 0, 5, 10 m, that is
  // 0, 100 and 200 pixels right of the map's left edge.
  HeatmapOptions options = Options(0.0, 1.0);
  options.pixels_per_cell = 20;
  options.axes = HeatmapOptions::Axes{0.5, 0.5, 1.0, "m"};
  std::vector<double> values(10, 0.5);
  HeatmapLayout layout;
  const RgbImage image = RenderHeatmap(values, {}, 10, 1, options, &layout);
  const int tick_y = layout.origin_y + 20 + 2;  // just under the map's frame
  for (int x_m : {0, 5, 10}) {
    const Rgb p = image.Get(layout.origin_x + 20 * x_m, tick_y);
    EXPECT_EQ(p.r + p.g + p.b, 0) << "no tick at x = " << x_m << " m";
  }
  const Rgb between = image.Get(layout.origin_x + 20 * 3, tick_y);
  EXPECT_EQ(between.r + between.g + between.b, 3 * 255) << "a tick at x = 3 m";
}

TEST(HeatmapTest, AutomaticRangeComesFromFiniteUnmaskedValues) {
  HeatmapLayout layout;
  // The masked 100 and the NaN must not stretch the range [2, 4].
  const RgbImage image =
      RenderHeatmap({2.0, 3.0, 4.0, 100.0, std::nan("")}, {0, 0, 0, 1, 0}, 5, 1, Options(0.0, 0.0), &layout);
  ExpectCell(image, layout, 0, 0, Viridis(0.0));
  ExpectCell(image, layout, 1, 0, Viridis(0.5));
  ExpectCell(image, layout, 2, 0, Viridis(1.0));
}

TEST(HeatmapTest, ConstantValuesGetAWidenedRange) {
  HeatmapLayout layout;
  for (double v : {0.0, 7.0, -3.0, 1e-300, 1e300}) {
    const RgbImage image = RenderHeatmap({v, v}, {}, 2, 1, Options(1.0, 1.0), &layout);
    ExpectCell(image, layout, 0, 0, Viridis(0.5));
  }
}

TEST(HeatmapTest, NothingFiniteStillRenders) {
  HeatmapLayout layout;
  HeatmapOptions options = Options(0.0, 0.0);
  const RgbImage image = RenderHeatmap({std::nan(""), 1.0}, {0, 1}, 2, 1, options, &layout);
  ExpectCell(image, layout, 0, 0, options.masked_colour);
  ExpectCell(image, layout, 1, 0, options.masked_colour);
}

TEST(HeatmapTest, ColourBarShowsTheMapAndAFrame) {
  HeatmapLayout layout;
  const RgbImage image = RenderHeatmap({0.0, 1.0}, {}, 2, 1, Options(0.0, 1.0), &layout);
  // Somewhere right of the map there are the two end colours of the bar
  // and black for the frame, ticks and labels.
  int low = 0, high = 0, black = 0;
  for (int y = 0; y < image.Height(); ++y) {
    for (int x = layout.origin_x + 2 * layout.pixels_per_cell + 2; x < image.Width(); ++x) {
      const Rgb c = image.Get(x, y);
      low += Same(c, Viridis(0.0)) ? 1 : 0;
      high += Same(c, Viridis(1.0)) ? 1 : 0;
      black += Same(c, Rgb{0, 0, 0}) ? 1 : 0;
    }
  }
  EXPECT_GT(low, 0);
  EXPECT_GT(high, 0);
  EXPECT_GT(black, 100);
  // The bar is taller than the tiny map, so the picture is too.
  EXPECT_GE(image.Height(), 100);
}

TEST(HeatmapTest, WithoutTitleTheMapMovesUp) {
  HeatmapLayout with_title, without_title;
  HeatmapOptions options = Options(0.0, 1.0);
  RenderHeatmap({0.0, 1.0}, {}, 2, 1, options, &with_title);
  options.title.clear();
  options.colorbar_label.clear();
  RenderHeatmap({0.0, 1.0}, {}, 2, 1, options, &without_title);
  EXPECT_LT(without_title.origin_y, with_title.origin_y);
}

TEST(HeatmapTest, RejectsBadSizes) {
  const HeatmapOptions options = Options(0.0, 1.0);
  EXPECT_THROW(RenderHeatmap({0.0, 1.0, 2.0}, {}, 2, 1, options), InputError);
  EXPECT_THROW(RenderHeatmap({0.0, 1.0}, {0}, 2, 1, options), InputError);
  EXPECT_THROW(RenderHeatmap({}, {}, 0, 0, options), InputError);
  EXPECT_THROW(RenderHeatmap({0.0}, {}, -1, -1, options), InputError);
  HeatmapOptions zero_ppc = options;
  zero_ppc.pixels_per_cell = 0;
  EXPECT_THROW(RenderHeatmap({0.0, 1.0}, {}, 2, 1, zero_ppc), InputError);
  HeatmapOptions huge_ppc = options;
  huge_ppc.pixels_per_cell = 1 << 20;
  EXPECT_THROW(RenderHeatmap({0.0, 1.0}, {}, 2, 1, huge_ppc), InputError);
}

TEST(HeatmapTest, WritesAPng) {
  const int columns = 60, rows = 40;
  std::vector<double> values;
  std::vector<std::uint8_t> mask;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < columns; ++c) {
      values.push_back(std::sin(c * 0.1) * std::cos(r * 0.15) * 0.8 + 0.1);
      mask.push_back(c >= 25 && c < 32 && r >= 10 && r < 30 ? 1 : 0);
    }
  }
  HeatmapOptions options;
  options.title = "Phi over the floor (test)";
  options.colorbar_label = "Phi";
  options.pixels_per_cell = 6;
  HeatmapLayout layout;
  RgbImage image = RenderHeatmap(values, mask, columns, rows, options, &layout);
  image.DrawLine(layout.CellToImageX(2.5), layout.CellToImageY(2.5), layout.CellToImageX(50.5),
                 layout.CellToImageY(35.5), Rgb{255, 0, 0}, 2.0);
  image.FillDisc(layout.CellToImageX(2.5), layout.CellToImageY(2.5), 5.0, Rgb{255, 255, 255});
  const std::string path = test::ScratchDir() + "/heatmap.png";
  image.WritePng(path);
  ASSERT_TRUE(std::filesystem::exists(path));
  const std::string bytes = test::ReadFile(path);
  ASSERT_GE(bytes.size(), 8u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

TEST(HeatmapTest, UnwritablePathThrowsAndLeavesNoFile) {
  const RgbImage image = RenderHeatmap({0.0, 1.0}, {}, 2, 1, Options(0.0, 1.0));
  const std::string path = test::ScratchDir() + "/missing/heatmap.png";
  EXPECT_THROW(image.WritePng(path), RuntimeFailure);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

}  // namespace
}  // namespace gf
