#include "guidefield/sources/grid.h"

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "guidefield/sources/direct_field.h"
#include "test_util.h"

namespace gf {
namespace {

GridOptions SmallGrid() {
  GridOptions options;
  options.columns = 5;
  options.rows = 4;
  options.headings = 36;
  options.spacing_m = 0.5;
  return options;
}

// Bilinear in (x, y), so the trilinear interpolant reproduces it exactly;
// cos θ in the heading.
double Bilinear(const Pose& p) {
  return 1.0 + 2.0 * p.x_m + 3.0 * p.y_m + 0.5 * p.x_m * p.y_m + 0.1 * std::cos(p.theta_deg * M_PI / 180.0);
}

const Bounds kBounds{0.0, 0.0, 2.0, 1.5};

TEST(SampledGrid, NodesAreCentredOnTheBoundsAndExact) {
  const FormulaField field("bilinear", Bilinear, [](const Pose&) { return PoseGradient{}; });
  const SampledGrid grid(field, kBounds, SmallGrid(), 7);
  EXPECT_DOUBLE_EQ(grid.NodeX(0), 0.0);  // centre 1.0 − 2 × 0.5
  EXPECT_DOUBLE_EQ(grid.NodeY(0), 0.0);  // centre 0.75 − 1.5 × 0.5
  EXPECT_DOUBLE_EQ(grid.NodeX(4), 2.0);
  for (int h : {0, 7, 35}) {
    const Pose node{grid.NodeX(3), grid.NodeY(2), grid.HeadingDeg(h)};
    EXPECT_DOUBLE_EQ(grid.Value(node).phi, Bilinear(node));
  }
}

TEST(SampledGrid, InterpolantAndItsGradientAreExactForBilinearFields) {
  const FormulaField field("bilinear", Bilinear, [](const Pose&) { return PoseGradient{}; });
  const SampledGrid grid(field, kBounds, SmallGrid(), 7);
  const Pose p{1.3, 0.8, 20.0};  // on a heading node, between position nodes
  const FieldGradient g = grid.Gradient(p);
  EXPECT_NEAR(g.phi, Bilinear(p), 1e-12);
  EXPECT_NEAR(g.gradient.d_dx, 2.0 + 0.5 * p.y_m, 1e-12);
  EXPECT_NEAR(g.gradient.d_dy, 3.0 + 0.5 * p.x_m, 1e-12);
  EXPECT_EQ(g.confidence, Confidence::kHigh);
}

TEST(SampledGrid, HeadingIsPeriodic) {
  const FormulaField field("bilinear", Bilinear, [](const Pose&) { return PoseGradient{}; });
  const SampledGrid grid(field, kBounds, SmallGrid(), 7);
  const double x = grid.NodeX(1), y = grid.NodeY(1);
  // 355° lies halfway between the nodes at 350° and 0° (= 360°).
  const double expected = 0.5 * (Bilinear({x, y, 350.0}) + Bilinear({x, y, 0.0}));
  EXPECT_NEAR(grid.Value({x, y, 355.0}).phi, expected, 1e-12);
  EXPECT_NEAR(grid.Value({x, y, -5.0}).phi, expected, 1e-12);
  EXPECT_NEAR(grid.Value({x, y, 715.0}).phi, expected, 1e-12);
  // ∂/∂θ per degree is the slope between those two nodes.
  EXPECT_NEAR(grid.Gradient({x, y, 355.0}).gradient.d_dtheta,
              (Bilinear({x, y, 0.0}) - Bilinear({x, y, 350.0})) / 10.0, 1e-12);
}

TEST(SampledGrid, OutsideTheGridIsClampedAndSaysSo) {
  const FormulaField field("bilinear", Bilinear, [](const Pose&) { return PoseGradient{}; });
  const SampledGrid grid(field, kBounds, SmallGrid(), 7);
  const FieldGradient g = grid.Gradient({5.0, 0.8, 0.0});
  EXPECT_EQ(g.confidence, Confidence::kOutsideData);
  EXPECT_NEAR(g.phi, Bilinear({2.0, 0.8, 0.0}), 1e-12);
  EXPECT_EQ(g.gradient.d_dx, 0.0);
  EXPECT_NEAR(g.gradient.d_dy, 3.0 + 0.5 * 2.0, 1e-12);
}

TEST(SampledGrid, SavesAndRefusesForeignOrCorruptFiles) {
  const FormulaField field("bilinear", Bilinear, [](const Pose&) { return PoseGradient{}; });
  const SampledGrid grid(field, kBounds, SmallGrid(), 7);
  const std::string dir = test::ScratchDir();
  const std::string path = dir + "/grid.bin";
  grid.Save(path);
  const SampledGrid loaded = SampledGrid::Load(path, 7, SmallGrid());
  EXPECT_EQ(loaded.Value({1.1, 0.3, 123.0}).phi, grid.Value({1.1, 0.3, 123.0}).phi);
  auto message = [&](const std::string& file, std::uint64_t fingerprint, const GridOptions& options) {
    try {
      SampledGrid::Load(file, fingerprint, options);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(path, 8, SmallGrid()).find("another scene"), std::string::npos);
  GridOptions other = SmallGrid();
  other.headings = 18;
  EXPECT_NE(message(path, 7, other).find("other options"), std::string::npos);
  std::string bytes = test::ReadFile(path);
  bytes[bytes.size() / 2] ^= 0x40;
  const std::string corrupt = test::WriteFile(dir, "corrupt.bin", bytes);
  EXPECT_NE(message(corrupt, 7, SmallGrid()).find("checksum"), std::string::npos);
  const std::string text = test::WriteFile(dir, "text.bin", "hello, this is not a grid at all");
  EXPECT_NE(message(text, 7, SmallGrid()).find("not a guidefield grid"), std::string::npos);
}

}  // namespace
}  // namespace gf
