#include "guidefield/viz/image.h"

#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "test_util.h"

namespace gf {
namespace {

constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kRed{255, 0, 0};

bool Same(Rgb a, Rgb b) { return a.r == b.r && a.g == b.g && a.b == b.b; }

int CountColour(const RgbImage& image, Rgb colour) {
  int count = 0;
  for (int y = 0; y < image.Height(); ++y) {
    for (int x = 0; x < image.Width(); ++x) count += Same(image.Get(x, y), colour) ? 1 : 0;
  }
  return count;
}

TEST(ImageTest, StartsWithBackground) {
  RgbImage image(5, 3, Rgb{1, 2, 3});
  EXPECT_EQ(image.Width(), 5);
  EXPECT_EQ(image.Height(), 3);
  EXPECT_EQ(image.Pixels().size(), 5u * 3u * 3u);
  EXPECT_EQ(CountColour(image, Rgb{1, 2, 3}), 15);
}

TEST(ImageTest, RejectsNonPositiveSize) {
  EXPECT_THROW(RgbImage(0, 5), InputError);
  EXPECT_THROW(RgbImage(5, -1), InputError);
}

TEST(ImageTest, SetGetRoundTrip) {
  RgbImage image(4, 3);
  image.Set(3, 2, Rgb{10, 20, 30});
  const Rgb got = image.Get(3, 2);
  EXPECT_EQ(got.r, 10);
  EXPECT_EQ(got.g, 20);
  EXPECT_EQ(got.b, 30);
  // Row-major RGB storage.
  const std::size_t i = 3 * (2 * 4 + 3);
  EXPECT_EQ(image.Pixels()[i], 10);
  EXPECT_EQ(image.Pixels()[i + 1], 20);
  EXPECT_EQ(image.Pixels()[i + 2], 30);
  EXPECT_EQ(CountColour(image, kWhite), 11);
}

TEST(ImageTest, OutOfRangeSetIsIgnored) {
  RgbImage image(4, 3);
  image.Set(-1, 0, kRed);
  image.Set(0, -1, kRed);
  image.Set(4, 0, kRed);
  image.Set(0, 3, kRed);
  image.Set(1000000, 1000000, kRed);
  EXPECT_EQ(CountColour(image, kWhite), 12);
}

TEST(ImageTest, FillRectSetsExactlyTheHalfOpenRectangle) {
  RgbImage image(10, 8);
  image.FillRect(2, 1, 5, 4, kRed);  // 3 × 3
  EXPECT_EQ(CountColour(image, kRed), 9);
  EXPECT_TRUE(Same(image.Get(2, 1), kRed));
  EXPECT_TRUE(Same(image.Get(4, 3), kRed));
  EXPECT_TRUE(Same(image.Get(5, 3), kWhite));
  EXPECT_TRUE(Same(image.Get(4, 4), kWhite));
}

TEST(ImageTest, FillRectIsClippedAndEmptyRectsDrawNothing) {
  RgbImage image(10, 8);
  image.FillRect(-5, -5, 2, 3, kRed);  // clipped to [0,2) × [0,3)
  EXPECT_EQ(CountColour(image, kRed), 6);
  image.FillRect(5, 5, 5, 7, Rgb{0, 0, 255});  // empty
  image.FillRect(7, 7, 6, 6, Rgb{0, 0, 255});  // inverted
  EXPECT_EQ(CountColour(image, Rgb{0, 0, 255}), 0);
  image.FillRect(-100, -100, 100, 100, Rgb{0, 255, 0});
  EXPECT_EQ(CountColour(image, Rgb{0, 255, 0}), 80);
}

TEST(ImageTest, DrawRectIsAOnePixelOutline) {
  RgbImage image(10, 8);
  image.DrawRect(1, 1, 6, 5, kRed);  // 5 × 4 outline: 2·5 + 2·2 pixels
  EXPECT_EQ(CountColour(image, kRed), 14);
  EXPECT_TRUE(Same(image.Get(1, 1), kRed));
  EXPECT_TRUE(Same(image.Get(5, 4), kRed));
  EXPECT_TRUE(Same(image.Get(3, 2), kWhite));  // inside
}

TEST(ImageTest, HorizontalLineSetsTheExpectedPixels) {
  RgbImage image(12, 12);
  image.DrawLine(2.0, 5.5, 8.0, 5.5, kRed);
  for (int y = 0; y < 12; ++y) {
    for (int x = 0; x < 12; ++x) {
      const bool expected = y == 5 && x >= 2 && x < 8;
      EXPECT_EQ(Same(image.Get(x, y), kRed), expected) << x << "," << y;
    }
  }
}

TEST(ImageTest, VerticalAndDiagonalLinesAreConnected) {
  RgbImage image(20, 20);
  image.DrawLine(3.5, 2.0, 3.5, 12.0, kRed);
  for (int y = 0; y < 20; ++y) EXPECT_EQ(Same(image.Get(3, y), kRed), y >= 2 && y < 12) << y;
  EXPECT_EQ(CountColour(image, kRed), 10);

  RgbImage diagonal(20, 20);
  diagonal.DrawLine(1.0, 1.0, 15.0, 15.0, kRed);
  // Every column the line crosses has a pixel on it.
  for (int x = 1; x < 15; ++x) {
    bool any = false;
    for (int y = 0; y < 20; ++y) any = any || Same(diagonal.Get(x, y), kRed);
    EXPECT_TRUE(any) << x;
  }
  // And nothing far from it.
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 20; ++x) {
      if (std::abs(x - y) > 2) {
        EXPECT_FALSE(Same(diagonal.Get(x, y), kRed)) << x << "," << y;
      }
    }
  }
}

TEST(ImageTest, ThickLineCoversItsWidth) {
  RgbImage image(30, 30);
  image.DrawLine(5.0, 15.0, 25.0, 15.0, kRed, 4.0);
  for (int x = 6; x < 24; ++x) {
    for (int y = 13; y < 17; ++y) EXPECT_TRUE(Same(image.Get(x, y), kRed)) << x << "," << y;
    EXPECT_FALSE(Same(image.Get(x, 11), kRed));
    EXPECT_FALSE(Same(image.Get(x, 18), kRed));
  }
}

TEST(ImageTest, LinesOffTheImageAreClipped) {
  RgbImage image(10, 10);
  image.DrawLine(-100.0, 4.5, 100.0, 4.5, kRed);
  EXPECT_EQ(CountColour(image, kRed), 10);
  image.DrawLine(std::nan(""), 0.0, 5.0, 5.0, Rgb{0, 0, 255});
  EXPECT_EQ(CountColour(image, Rgb{0, 0, 255}), 0);
}

TEST(ImageTest, FillDiscStaysWithinItsRadius) {
  RgbImage image(40, 40);
  const double cx = 20.3, cy = 18.7, radius = 7.5;
  image.FillDisc(cx, cy, radius, kRed);
  int inside = 0;
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 40; ++x) {
      const double d = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
      const bool set = Same(image.Get(x, y), kRed);
      if (d <= radius) {
        EXPECT_TRUE(set) << x << "," << y;
        ++inside;
      }
      if (d > radius + 1.0) {
        EXPECT_FALSE(set) << x << "," << y;
      }
    }
  }
  EXPECT_GT(inside, 150);  // about π r² ≈ 177
}

TEST(ImageTest, TinyDiscIsStillVisible) {
  RgbImage image(10, 10);
  image.FillDisc(4.2, 6.9, 0.2, kRed);
  EXPECT_EQ(CountColour(image, kRed), 1);
  EXPECT_TRUE(Same(image.Get(4, 6), kRed));
}

TEST(ImageTest, DrawTextStaysInsideItsBox) {
  for (int scale : {1, 2, 3}) {
    const std::string text = "Quality 0.25 gyp";
    RgbImage image(300, 60);
    const int x = 7, y = 9;
    const int drawn = image.DrawText(x, y, text, kRed, scale);
    const int w = RgbImage::TextWidth(text, scale);
    const int h = RgbImage::TextHeight(scale);
    EXPECT_EQ(drawn, w);
    EXPECT_GT(w, 0);
    EXPECT_GT(h, 0);
    int inside = 0;
    for (int py = 0; py < image.Height(); ++py) {
      for (int px = 0; px < image.Width(); ++px) {
        const bool set = Same(image.Get(px, py), kRed);
        const bool in_box = px >= x && px < x + w && py >= y && py < y + h;
        if (set && in_box) ++inside;
        if (!in_box) {
          EXPECT_FALSE(set) << "scale " << scale << " pixel " << px << "," << py;
        }
      }
    }
    EXPECT_GT(inside, 20 * scale * scale);
  }
}

TEST(ImageTest, TextWidthGrowsWithTextAndScale) {
  EXPECT_EQ(RgbImage::TextWidth(""), 0);
  EXPECT_GT(RgbImage::TextWidth("abc"), RgbImage::TextWidth("ab"));
  EXPECT_EQ(RgbImage::TextWidth("abc", 3), 3 * RgbImage::TextWidth("abc", 1));
  EXPECT_EQ(RgbImage::TextHeight(2), 2 * RgbImage::TextHeight(1));
}

TEST(ImageTest, NonAsciiTextIsDrawnSafely) {
  RgbImage image(100, 20);
  const std::string text = "a\x01\x7f\xc3\xa9z";
  EXPECT_EQ(image.DrawText(2, 2, text, kRed), RgbImage::TextWidth(text));
  EXPECT_GT(CountColour(image, kRed), 0);
}

TEST(ImageTest, TextRunningOffTheEdgeIsClipped) {
  RgbImage image(20, 5);
  image.DrawText(10, -3, "WWWWWWWW", kRed, 2);
  EXPECT_GT(CountColour(image, kRed), 0);
}

TEST(ImageTest, WritePngWritesAPngFile) {
  const std::string dir = test::ScratchDir();
  const std::string path = dir + "/picture.png";
  RgbImage image(16, 9, Rgb{10, 200, 30});
  image.DrawText(1, 1, "hi", Rgb{0, 0, 0});
  image.WritePng(path);
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  const std::string bytes = test::ReadFile(path);
  ASSERT_GE(bytes.size(), 8u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

TEST(ImageTest, WritePngToAMissingFolderThrowsAndLeavesNothing) {
  const std::string dir = test::ScratchDir();
  const std::string path = dir + "/no/such/folder/picture.png";
  RgbImage image(4, 4);
  try {
    image.WritePng(path);
    FAIL() << "expected RuntimeFailure";
  } catch (const RuntimeFailure& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

TEST(ImageTest, WritePngOntoAFolderThrowsAndRemovesTheTemporary) {
  // The temporary file is written, but renaming it onto a folder fails.
  const std::string dir = test::ScratchDir();
  const std::string path = dir + "/taken.png";
  std::filesystem::create_directory(path);
  RgbImage image(4, 4);
  EXPECT_THROW(image.WritePng(path), RuntimeFailure);
  EXPECT_TRUE(std::filesystem::is_directory(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

}  // namespace
}  // namespace gf
