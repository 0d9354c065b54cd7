// guidefield — tests of CompareImages against hand-computed images and a
// one-pass brute-force NCC written here.
#include "guidefield/render/image_error.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "guidefield/core/error.h"

namespace gf {
namespace {

// An RGB image in the layout CompareImages reads.
struct Image {
  int width, height;
  std::vector<float> rgb;
  Image(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(3 * w * h), 0.0f) {}
  float* At(int i, int j) { return &rgb[static_cast<std::size_t>(3 * (j * width + i))]; }
  void SetGray(int i, int j, float v) { At(i, j)[0] = At(i, j)[1] = At(i, j)[2] = v; }
};

std::vector<std::uint8_t> AllValid(int w, int h) { return std::vector<std::uint8_t>(static_cast<std::size_t>(w * h), 1); }

struct Lcg {
  std::uint64_t state;
  explicit Lcg(std::uint64_t seed) : state(seed) {}
  double Uniform() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 9007199254740992.0;  // [0, 1)
  }
};

TEST(ImageError, IdenticalImagesHaveNoError) {
  Image a(16, 16);
  Lcg rng(1);
  for (float& v : a.rgb) v = static_cast<float>(rng.Uniform());
  const auto valid = AllValid(16, 16);
  const ImageError e = CompareImages(a.rgb.data(), a.rgb.data(), valid.data(), 16, 16, 8);
  EXPECT_EQ(e.mean_absolute_error, 0.0);
  ASSERT_TRUE(e.ncc_error.has_value());
  EXPECT_NEAR(*e.ncc_error, 0.0, 1e-12);
  EXPECT_EQ(e.pixels, 256u);
  EXPECT_EQ(e.patches, 4u);
  EXPECT_EQ(e.coverage, 1.0);
}

TEST(ImageError, AffineBrightnessChangeKeepsNccButNotMae) {
  // a(i, j, c) = (i + 2 j + c) / 100 on 8 × 8, b = 2 a + 0.1. Luminance is
  // affine in RGB with weights summing to 1, so Y_b = 2 Y_a + 0.1: NCC = 1.
  // |a − b| = a + 0.1, so MAE = mean(a) + 0.1 = (3.5 + 2 · 3.5 + 1) / 100
  // + 0.1 = 0.215.
  Image a(8, 8), b(8, 8);
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i)
      for (int c = 0; c < 3; ++c) {
        const double v = (i + 2 * j + c) / 100.0;
        a.At(i, j)[c] = static_cast<float>(v);
        b.At(i, j)[c] = static_cast<float>(2.0 * v + 0.1);
      }
  const auto valid = AllValid(8, 8);
  for (int patch : {8, 4, 2}) {
    const ImageError e = CompareImages(a.rgb.data(), b.rgb.data(), valid.data(), 8, 8, patch);
    EXPECT_NEAR(e.mean_absolute_error, 0.215, 1e-6) << "patch " << patch;
    ASSERT_TRUE(e.ncc_error.has_value());
    EXPECT_NEAR(*e.ncc_error, 0.0, 1e-6) << "patch " << patch;
    EXPECT_EQ(e.patches, static_cast<std::size_t>((8 / patch) * (8 / patch)));
  }
}

TEST(ImageError, HandMaeWithAnInvalidPixel) {
  // Pixel 0: |(0,0,0) − (0.1,0.2,0.3)| → mean 0.2; pixel 1: |(1,1,1) −
  // (0.7,1,0.4)| → (0.3 + 0 + 0.6) / 3 = 0.3; pixel 2 equal → 0; pixel 3
  // invalid (a huge difference, ignored). MAE = 0.5 / 3 = 1/6.
  const std::vector<float> rendered = {0, 0, 0, 1, 1, 1, 0.5f, 0.5f, 0.5f, 10, 10, 10};
  const std::vector<float> truth = {0.1f, 0.2f, 0.3f, 0.7f, 1, 0.4f, 0.5f, 0.5f, 0.5f, 0, 0, 0};
  const std::vector<std::uint8_t> valid = {1, 1, 1, 0};
  const ImageError e = CompareImages(rendered.data(), truth.data(), valid.data(), 2, 2, 2);
  EXPECT_NEAR(e.mean_absolute_error, 1.0 / 6.0, 1e-7);
  EXPECT_EQ(e.pixels, 3u);
  EXPECT_EQ(e.coverage, 0.75);
  EXPECT_EQ(e.patches, 0u);
  EXPECT_FALSE(e.ncc_error.has_value());  // the only patch has an invalid pixel
}

TEST(ImageError, AnticorrelatedPatchHasNccErrorTwo) {
  Image a(2, 2), b(2, 2);
  const float pattern[4] = {0, 1, 1, 0};
  for (int p = 0; p < 4; ++p) {
    a.SetGray(p % 2, p / 2, pattern[p]);
    b.SetGray(p % 2, p / 2, 1.0f - pattern[p]);
  }
  const auto valid = AllValid(2, 2);
  const ImageError e = CompareImages(a.rgb.data(), b.rgb.data(), valid.data(), 2, 2, 2);
  ASSERT_TRUE(e.ncc_error.has_value());
  EXPECT_NEAR(*e.ncc_error, 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(e.mean_absolute_error, 1.0);
  EXPECT_EQ(e.patches, 1u);
}

TEST(ImageError, CoverageAndPatchCounting) {
  // 5 × 4, patch 2: complete blocks at columns 0–1 and 2–3, rows 0–1 and
  // 2–3; column 4 only forms partial blocks, never used for NCC.
  // Texture t(i, j) = ((7 i + 3 j) mod 5) / 4 (non-flat in every block).
  // rendered = t except: block (2, 2) is 1 − t (anticorrelated → 2),
  // column 4 is t + 0.5 (|diff| 0.5, counted in MAE only), and pixel (1, 0)
  // is invalid (100: ignored), so block (0, 0) is skipped.
  // patches = 3, ncc_error = (0 + 0 + 2) / 3; pixels = 19, coverage 19 / 20.
  // MAE: block (2, 2) t = {0, 0.5, 0.75, 0} → |1 − 2t| = {1, 0, 0.5, 1} = 2.5;
  // column 4: 4 · 0.5 = 2; (2.5 + 2) / 19.
  const int w = 5, h = 4;
  Image rendered(w, h), truth(w, h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const float t = static_cast<float>((7 * i + 3 * j) % 5) / 4.0f;
      truth.SetGray(i, j, t);
      float r = t;
      if (i >= 2 && i < 4 && j >= 2) r = 1.0f - t;
      if (i == 4) r = t + 0.5f;
      rendered.SetGray(i, j, r);
    }
  rendered.SetGray(1, 0, 100.0f);
  auto valid = AllValid(w, h);
  valid[0 * w + 1] = 0;
  const ImageError e = CompareImages(rendered.rgb.data(), truth.rgb.data(), valid.data(), w, h, 2);
  EXPECT_EQ(e.pixels, 19u);
  EXPECT_DOUBLE_EQ(e.coverage, 19.0 / 20.0);
  EXPECT_EQ(e.patches, 3u);
  ASSERT_TRUE(e.ncc_error.has_value());
  EXPECT_NEAR(*e.ncc_error, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(e.mean_absolute_error, 4.5 / 19.0, 1e-12);
}

// One 2 × 2 gray patch pair, its 1 − NCC.
double PatchError(const float (&a)[4], const float (&b)[4]) {
  Image ia(2, 2), ib(2, 2);
  for (int p = 0; p < 4; ++p) {
    ia.SetGray(p % 2, p / 2, a[p]);
    ib.SetGray(p % 2, p / 2, b[p]);
  }
  const auto valid = AllValid(2, 2);
  const ImageError e = CompareImages(ia.rgb.data(), ib.rgb.data(), valid.data(), 2, 2, 2);
  EXPECT_TRUE(e.ncc_error.has_value());
  return e.ncc_error.value_or(-1.0);
}

TEST(ImageError, FlatPatches) {
  const float flat[4] = {0.5f, 0.5f, 0.5f, 0.5f}, other_flat[4] = {0.2f, 0.2f, 0.2f, 0.2f},
              textured[4] = {0.1f, 0.9f, 0.4f, 0.6f};
  EXPECT_EQ(PatchError(flat, flat), 0.0);        // both flat, same mean: NCC 1
  EXPECT_EQ(PatchError(flat, other_flat), 1.0);  // both flat, different means: NCC 0
  EXPECT_EQ(PatchError(flat, textured), 1.0);    // one flat: NCC 0
  EXPECT_EQ(PatchError(textured, flat), 1.0);
  // One-ulp ripples (σ ≈ 3e−8, below 1e−6) are flat: inverted ripples with
  // the same mean count as agreeing, not as anticorrelated.
  const float up = std::nextafter(0.5f, 1.0f);
  const float ripple[4] = {0.5f, up, up, 0.5f}, inverted[4] = {up, 0.5f, 0.5f, up};
  EXPECT_EQ(PatchError(ripple, inverted), 0.0);
}

TEST(ImageError, NoValidPixelsAndPatchesLargerThanTheImage) {
  Image a(3, 3), b(3, 3);
  for (float& v : b.rgb) v = 1.0f;
  const std::vector<std::uint8_t> none(9, 0);
  const ImageError e = CompareImages(a.rgb.data(), b.rgb.data(), none.data(), 3, 3, 2);
  EXPECT_EQ(e.mean_absolute_error, 0.0);
  EXPECT_EQ(e.pixels, 0u);
  EXPECT_EQ(e.coverage, 0.0);
  EXPECT_EQ(e.patches, 0u);
  EXPECT_FALSE(e.ncc_error.has_value());

  const auto valid = AllValid(3, 3);
  const ImageError big = CompareImages(a.rgb.data(), b.rgb.data(), valid.data(), 3, 3, 4);
  EXPECT_EQ(big.mean_absolute_error, 1.0);
  EXPECT_EQ(big.patches, 0u);
  EXPECT_FALSE(big.ncc_error.has_value());
}

TEST(ImageError, MatchesABruteForceReference) {
  const int w = 13, h = 10, s = 4;  // 3 × 2 complete blocks, partial ones at the borders
  Image a(w, h), b(w, h);
  Lcg rng(5);
  std::vector<std::uint8_t> valid(static_cast<std::size_t>(w * h));
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      for (int c = 0; c < 3; ++c) {
        a.At(i, j)[c] = static_cast<float>(rng.Uniform());
        b.At(i, j)[c] = static_cast<float>(0.5 * a.At(i, j)[c] + 0.5 * rng.Uniform());
      }
      valid[static_cast<std::size_t>(j * w + i)] = rng.Uniform() < 0.95 ? 1 : 0;
    }
  // The reference: MAE by definition, NCC by the one-pass formula
  // (n Σab − Σa Σb) / sqrt((n Σa² − (Σa)²)(n Σb² − (Σb)²)).
  double abs_sum = 0.0;
  std::size_t pixels = 0;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      if (!valid[static_cast<std::size_t>(j * w + i)]) continue;
      ++pixels;
      for (int c = 0; c < 3; ++c) abs_sum += std::fabs(double(a.At(i, j)[c]) - double(b.At(i, j)[c])) / 3.0;
    }
  auto y = [](const float* p) { return 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]; };
  double ncc_sum = 0.0;
  std::size_t patches = 0;
  for (int bj = 0; bj < h / s; ++bj)
    for (int bi = 0; bi < w / s; ++bi) {
      bool complete = true;
      double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
      for (int j = bj * s; j < (bj + 1) * s; ++j)
        for (int i = bi * s; i < (bi + 1) * s; ++i) {
          complete = complete && valid[static_cast<std::size_t>(j * w + i)];
          const double ya = y(a.At(i, j)), yb = y(b.At(i, j));
          sa += ya, sb += yb, saa += ya * ya, sbb += yb * yb, sab += ya * yb;
        }
      if (!complete) continue;
      const double n = s * s;
      ncc_sum += 1.0 - (n * sab - sa * sb) / std::sqrt((n * saa - sa * sa) * (n * sbb - sb * sb));
      ++patches;
    }
  ASSERT_GT(patches, 0u);
  ASSERT_LT(patches, 6u);  // the seed leaves at least one block incomplete

  const ImageError e = CompareImages(a.rgb.data(), b.rgb.data(), valid.data(), w, h, s);
  EXPECT_EQ(e.pixels, pixels);
  EXPECT_DOUBLE_EQ(e.coverage, double(pixels) / (w * h));
  EXPECT_NEAR(e.mean_absolute_error, abs_sum / pixels, 1e-12);
  EXPECT_EQ(e.patches, patches);
  ASSERT_TRUE(e.ncc_error.has_value());
  EXPECT_NEAR(*e.ncc_error, ncc_sum / patches, 1e-9);
}

TEST(ImageError, RejectsBadInput) {
  Image a(2, 2);
  auto valid = AllValid(2, 2);
  const float* p = a.rgb.data();
  EXPECT_THROW(CompareImages(p, p, valid.data(), 0, 2), InputError);
  EXPECT_THROW(CompareImages(p, p, valid.data(), 2, -1), InputError);
  EXPECT_THROW(CompareImages(p, p, valid.data(), 2, 2, 1), InputError);
  EXPECT_THROW(CompareImages(nullptr, p, valid.data(), 2, 2), InputError);
  EXPECT_THROW(CompareImages(p, p, nullptr, 2, 2), InputError);
  // A NaN is an error in a valid pixel and ignored in an invalid one.
  a.At(1, 1)[2] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(CompareImages(p, p, valid.data(), 2, 2), InputError);
  valid[3] = 0;
  EXPECT_NO_THROW(CompareImages(p, p, valid.data(), 2, 2));
}

}  // namespace
}  // namespace gf
