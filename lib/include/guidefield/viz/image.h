// guidefield — a small RGB raster for the pictures guidefield writes
// (heatmaps, colour bars, overlays, rendered views), saved as PNG through
// stb_image_write; photographs are read through stb_image.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace gf {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

class RgbImage {
 public:
  // A width × height image filled with `background`. Throws InputError if a
  // size is not positive.
  RgbImage(int width, int height, Rgb background = {255, 255, 255});

  int Width() const { return width_; }
  int Height() const { return height_; }
  // Pixel (x, y), y = 0 the top row. Out-of-range writes are ignored (so
  // overlays may run off the edge); out-of-range reads are a GF_CHECK failure.
  void Set(int x, int y, Rgb colour);
  Rgb Get(int x, int y) const;

  void FillRect(int x0, int y0, int x1, int y1, Rgb colour);  // [x0, x1) × [y0, y1)
  void DrawRect(int x0, int y0, int x1, int y1, Rgb colour);  // 1-pixel outline
  // Anti-aliasing is not needed for these diagrams; lines are `thickness` px.
  void DrawLine(double x0, double y0, double x1, double y1, Rgb colour, double thickness = 1.0);
  void FillDisc(double cx, double cy, double radius, Rgb colour);
  // Text with stb_easy_font (ASCII), top-left at (x, y); `scale` is an integer
  // magnification of the ~7-pixel font. Returns the width drawn, in pixels.
  int DrawText(int x, int y, const std::string& text, Rgb colour, int scale = 1);
  static int TextWidth(const std::string& text, int scale = 1);
  static int TextHeight(int scale = 1);

  // Reads a PNG or JPEG (8 bits per channel; grey and alpha are converted to
  // RGB). Throws InputError naming the file if it is missing, not an image,
  // or larger than 32768 pixels a side.
  static RgbImage Load(const std::string& path);

  // Writes a PNG. Throws RuntimeFailure naming the path if it cannot. The
  // file is written to a temporary name and renamed, so a failure never
  // leaves a half-written picture.
  void WritePng(const std::string& path) const;

  const std::vector<std::uint8_t>& Pixels() const { return pixels_; }  // RGB, row-major

 private:
  int width_, height_;
  std::vector<std::uint8_t> pixels_;
};

}  // namespace gf
