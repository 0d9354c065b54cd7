// Tests of the procedural surface materials against their contract
// (surface_texture.h): where the grout lines and plank joints are (from the
// stated tile pitch, plank width and line widths, not from a previous run),
// the range of the colours, determinism, and plaster's low contrast.

#include "guidefield/render/surface_texture.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include <glm/vec3.hpp>
#include <gtest/gtest.h>

#include "guidefield/core/error.h"

namespace gf {
namespace {

constexpr SurfaceMaterial kAll[] = {SurfaceMaterial::kPlaster, SurfaceMaterial::kTiles,
                                    SurfaceMaterial::kWood};

// The contract's scales, metres.
constexpr double kTile = 0.15;        // tile pitch
constexpr double kGroutHalf = 0.005;  // 1 cm grout lines
constexpr double kPlank = 0.12;       // plank width
constexpr double kJointHalf = 0.002;  // 4 mm joints

// Rec. 709 luminance of a linear-RGB colour.
double Luminance(const glm::vec3& c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; }

// Dark grey: dark, and the three channels nearly equal.
bool IsDarkGrey(const glm::vec3& c) {
  const double spread = std::max({c.x, c.y, c.z}) - std::min({c.x, c.y, c.z});
  return Luminance(c) < 0.15 && spread < 0.02;
}

// Standard deviation of the luminance over a square patch, side `side_m`,
// sampled on an n × n grid (offset from the lattices so as not to sample
// only lattice points).
double LuminanceSpread(SurfaceMaterial material, double u0, double v0, double side_m, int n) {
  double sum = 0.0, sum_sq = 0.0;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double l = Luminance(MaterialAlbedo(material, u0 + side_m * (i + 0.37) / n,
                                                v0 + side_m * (j + 0.61) / n));
      sum += l;
      sum_sq += l * l;
    }
  }
  const double count = static_cast<double>(n) * n;
  const double mean = sum / count;
  return std::sqrt(std::max(0.0, sum_sq / count - mean * mean));
}

TEST(SurfaceTexture, GroutLinesLieOnTheTileBoundaries) {
  // Tile grid lines at u, v = k · 0.15 m, negative k included; v (or u) in
  // the middle of a tile so that only the one line is crossed.
  for (int k = -4; k <= 42; ++k) {
    for (int m : {-2, 0, 3, 17}) {
      const double line = k * kTile;
      const double middle = (m + 0.5) * kTile;
      const double inside = kGroutHalf - 0.0005, outside = kGroutHalf + 0.0015;
      for (double offset : {-inside, -0.002, 0.0, 0.002, inside}) {
        EXPECT_TRUE(IsDarkGrey(MaterialAlbedo(SurfaceMaterial::kTiles, line + offset, middle)))
            << "u = " << line + offset;
        EXPECT_TRUE(IsDarkGrey(MaterialAlbedo(SurfaceMaterial::kTiles, middle, line + offset)))
            << "v = " << line + offset;
      }
      // Just beyond the 5 mm half-width, and at the tile's centre: glaze.
      for (double offset : {-outside, outside}) {
        EXPECT_GT(Luminance(MaterialAlbedo(SurfaceMaterial::kTiles, line + offset, middle)), 0.3)
            << "u = " << line + offset;
        EXPECT_GT(Luminance(MaterialAlbedo(SurfaceMaterial::kTiles, middle, line + offset)), 0.3)
            << "v = " << line + offset;
      }
    }
  }
}

TEST(SurfaceTexture, TileCentresAreBlueWhiteCeramicOfVaryingColour) {
  double sum = 0.0, sum_sq = 0.0, min_blue_excess = 1.0;
  int count = 0;
  for (int i = -5; i < 40; ++i) {
    for (int j = -5; j < 20; ++j) {
      const glm::vec3 c =
          MaterialAlbedo(SurfaceMaterial::kTiles, (i + 0.5) * kTile, (j + 0.5) * kTile);
      const double l = Luminance(c);
      EXPECT_GT(l, 0.3);
      EXPECT_FALSE(IsDarkGrey(c));
      min_blue_excess = std::min(min_blue_excess, static_cast<double>(c.z - c.x));
      sum += l;
      sum_sq += l * l;
      ++count;
    }
  }
  EXPECT_GE(min_blue_excess, 0.0);  // never warmer than neutral
  // Per-tile jitter: the tiles' centres are not all one colour.
  const double mean = sum / count;
  EXPECT_GT(std::sqrt(sum_sq / count - mean * mean), 0.02);
}

TEST(SurfaceTexture, PlankJointsLieOnThePlankBoundaries) {
  for (int k = -3; k <= 50; ++k) {
    for (double v : {-1.3, 0.0, 0.4, 2.75, 5.9}) {
      const double joint = k * kPlank;
      for (double offset : {-0.85 * kJointHalf, 0.0, 0.85 * kJointHalf}) {
        EXPECT_LT(Luminance(MaterialAlbedo(SurfaceMaterial::kWood, joint + offset, v)), 0.05)
            << "u = " << joint + offset << ", v = " << v;
      }
      // Outside the 4 mm joint, and in the middle of the plank: wood.
      for (double u : {joint - 2.5 * kJointHalf, joint + 2.5 * kJointHalf, joint + kPlank / 2}) {
        EXPECT_GT(Luminance(MaterialAlbedo(SurfaceMaterial::kWood, u, v)), 0.1)
            << "u = " << u << ", v = " << v;
      }
    }
  }
}

TEST(SurfaceTexture, PlanksDifferInTone) {
  // Mean luminance along each plank's middle: the planks are not one tone.
  std::vector<double> means;
  for (int k = 0; k < 30; ++k) {
    double sum = 0.0;
    for (int s = 0; s < 200; ++s) {
      sum += Luminance(MaterialAlbedo(SurfaceMaterial::kWood, (k + 0.5) * kPlank, 0.013 * s));
    }
    means.push_back(sum / 200);
  }
  const auto [lo, hi] = std::minmax_element(means.begin(), means.end());
  EXPECT_GT(*hi - *lo, 0.03);
}

TEST(SurfaceTexture, ColoursAreInTheUnitCube) {
  for (SurfaceMaterial material : kAll) {
    for (int j = 0; j < 300; ++j) {
      for (int i = 0; i < 300; ++i) {
        // 12 m × 12 m around the room, 4 cm apart, off every lattice.
        const double u = -3.0 + 0.04 * i + 0.0013, v = -3.0 + 0.04 * j + 0.0029;
        const glm::vec3 c = MaterialAlbedo(material, u, v);
        for (int channel = 0; channel < 3; ++channel) {
          ASSERT_TRUE(c[channel] >= 0.0f && c[channel] <= 1.0f)
              << MaterialName(material) << " at (" << u << ", " << v << "): " << c[channel];
        }
      }
    }
    // And densely, at 1 mm, over a small patch (speckle, grain, fibres).
    for (int j = 0; j < 200; ++j) {
      for (int i = 0; i < 200; ++i) {
        const glm::vec3 c = MaterialAlbedo(material, 1.0 + 0.001 * i, 2.0 + 0.001 * j);
        for (int channel = 0; channel < 3; ++channel) {
          ASSERT_TRUE(c[channel] >= 0.0f && c[channel] <= 1.0f) << MaterialName(material);
        }
      }
    }
  }
}

// Samples of every material along a fixed set of points.
std::vector<glm::vec3> Samples(bool reversed) {
  std::vector<glm::vec3> samples(3 * 1000);
  for (int n = 0; n < 1000; ++n) {
    const int k = reversed ? 999 - n : n;
    const double u = -2.0 + 0.0123 * k, v = 5.0 - 0.0071 * k;
    for (int m = 0; m < 3; ++m) {
      const int mm = reversed ? 2 - m : m;
      samples[3 * k + mm] = MaterialAlbedo(kAll[mm], u, v);
    }
  }
  return samples;
}

TEST(SurfaceTexture, DeterministicWhateverTheOrderOfCalls) {
  const std::vector<glm::vec3> forward = Samples(false);
  // Again, in the other order (other points and materials in between).
  const std::vector<glm::vec3> backward = Samples(true);
  ASSERT_EQ(forward.size(), backward.size());
  for (std::size_t k = 0; k < forward.size(); ++k) {
    EXPECT_EQ(forward[k], backward[k]) << k;  // bit for bit: exact comparison on purpose
  }
  // And from two threads at once.
  std::vector<glm::vec3> first, second;
  std::thread a([&] { first = Samples(false); });
  std::thread b([&] { second = Samples(true); });
  a.join();
  b.join();
  EXPECT_EQ(first, forward);
  EXPECT_EQ(second, forward);
  // Same point, same colour, however often.
  for (SurfaceMaterial material : kAll) {
    const glm::vec3 once = MaterialAlbedo(material, 1.234, 0.567);
    for (int k = 0; k < 10; ++k) EXPECT_EQ(MaterialAlbedo(material, 1.234, 0.567), once);
  }
}

TEST(SurfaceTexture, PlasterIsFarPlainerThanTiles) {
  // 1 m patches sampled every 4 mm.
  const double plaster = LuminanceSpread(SurfaceMaterial::kPlaster, 1.0, 2.0, 1.0, 250);
  const double tiles = LuminanceSpread(SurfaceMaterial::kTiles, 1.0, 2.0, 1.0, 250);
  const double wood = LuminanceSpread(SurfaceMaterial::kWood, 1.0, 2.0, 1.0, 250);
  EXPECT_LT(plaster, 0.2 * tiles) << "plaster " << plaster << ", tiles " << tiles;
  EXPECT_LT(plaster, 0.5 * wood) << "plaster " << plaster << ", wood " << wood;
  // Plain, but not flat.
  EXPECT_GT(plaster, 0.002);
}

TEST(SurfaceTexture, PlasterIsWarmOffWhiteWithDetailAtSeveralScales) {
  double sum_l = 0.0, fine = 0.0, coarse = 0.0;
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    const double u = 0.5 + 0.0029 * k, v = 1.0 + 0.0017 * k;
    const glm::vec3 c = MaterialAlbedo(SurfaceMaterial::kPlaster, u, v);
    EXPECT_GT(c.x, c.y);  // warm: red above green above blue
    EXPECT_GT(c.y, c.z);
    const double l = Luminance(c);
    sum_l += l;
    // Luminance differences over 2 cm and over 0.5 m.
    fine += std::abs(Luminance(MaterialAlbedo(SurfaceMaterial::kPlaster, u + 0.02, v)) - l);
    coarse += std::abs(Luminance(MaterialAlbedo(SurfaceMaterial::kPlaster, u + 0.5, v)) - l);
  }
  const double mean = sum_l / n;
  EXPECT_GT(mean, 0.6);  // off-white
  EXPECT_LT(mean, 0.95);
  EXPECT_GT(fine / n, 1e-4);      // detail at centimetres
  EXPECT_GT(coarse / n, fine / n);  // and more of it at the metre scale
}

TEST(SurfaceTexture, Names) {
  EXPECT_EQ(std::string(MaterialName(SurfaceMaterial::kPlaster)), "plaster");
  EXPECT_EQ(std::string(MaterialName(SurfaceMaterial::kTiles)), "tiles");
  EXPECT_EQ(std::string(MaterialName(SurfaceMaterial::kWood)), "wood");
}

TEST(SurfaceTexture, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (SurfaceMaterial material : kAll) {
    EXPECT_THROW(MaterialAlbedo(material, nan, 0.0), InputError);
    EXPECT_THROW(MaterialAlbedo(material, 0.0, nan), InputError);
    EXPECT_THROW(MaterialAlbedo(material, inf, 0.0), InputError);
    EXPECT_THROW(MaterialAlbedo(material, 0.0, -inf), InputError);
    EXPECT_THROW(MaterialAlbedo(material, 2e6, 0.0), InputError);
    EXPECT_NO_THROW(MaterialAlbedo(material, -1e6, 1e6));
  }
  const auto bad = static_cast<SurfaceMaterial>(7);
  EXPECT_THROW(MaterialAlbedo(bad, 0.0, 0.0), InputError);
  EXPECT_THROW(MaterialName(bad), InputError);
}

}  // namespace
}  // namespace gf
