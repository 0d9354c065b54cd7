#include "guidefield/viz/colormap.h"

#include <cmath>
#include <cstdlib>
#include <limits>

#include <gtest/gtest.h>

namespace gf {
namespace {

void ExpectNear(Rgb got, int r, int g, int b, int tolerance) {
  EXPECT_LE(std::abs(got.r - r), tolerance) << int(got.r) << " vs " << r;
  EXPECT_LE(std::abs(got.g - g), tolerance) << int(got.g) << " vs " << g;
  EXPECT_LE(std::abs(got.b - b), tolerance) << int(got.b) << " vs " << b;
}

bool Same(Rgb a, Rgb b) { return a.r == b.r && a.g == b.g && a.b == b.b; }

double Luminance(Rgb c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }

TEST(ViridisTest, EndpointsAreViridisEndpoints) {
  ExpectNear(Viridis(0.0), 0x44, 0x01, 0x54, 2);  // #440154
  ExpectNear(Viridis(1.0), 0xFD, 0xE7, 0x25, 2);  // #FDE725
}

TEST(ViridisTest, MiddleIsTeal) {
  // matplotlib: viridis(0.5) = #21918C.
  ExpectNear(Viridis(0.5), 0x21, 0x91, 0x8C, 2);
}

TEST(ViridisTest, LuminanceStrictlyIncreases) {
  double previous = -1.0;
  for (int i = 0; i < 64; ++i) {
    const double lum = Luminance(Viridis(i / 63.0));
    EXPECT_GT(lum, previous) << "sample " << i;
    previous = lum;
  }
}

TEST(ViridisTest, ClampsOutsideTheUnitInterval) {
  EXPECT_TRUE(Same(Viridis(-0.5), Viridis(0.0)));
  EXPECT_TRUE(Same(Viridis(-1e300), Viridis(0.0)));
  EXPECT_TRUE(Same(Viridis(1.5), Viridis(1.0)));
  EXPECT_TRUE(Same(Viridis(std::numeric_limits<double>::infinity()), Viridis(1.0)));
  EXPECT_TRUE(Same(Viridis(-std::numeric_limits<double>::infinity()), Viridis(0.0)));
}

TEST(ViridisTest, NanIsTheLowEnd) {
  EXPECT_TRUE(Same(Viridis(std::nan("")), Viridis(0.0)));
}

}  // namespace
}  // namespace gf
