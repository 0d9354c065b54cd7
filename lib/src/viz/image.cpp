// guidefield — a small RGB raster (lines, discs, text) written as PNG.
#include "guidefield/viz/image.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "guidefield/core/error.h"
#include "internal/check.h"
#include "internal/files.h"

// The stb headers are C written for many compilers; keep their warnings out of
// ours. stb_easy_font.h is all static functions, some of which we never call.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wcast-qual"
#pragma GCC diagnostic ignored "-Wold-style-cast"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>
#define STB_IMAGE_IMPLEMENTATION
#define STBI_NO_STDIO
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#include <stb_image.h>
#include <stb_easy_font.h>
#pragma GCC diagnostic pop

namespace gf {

namespace {

// Largest side accepted: far beyond any diagram, and small enough that the
// byte count and the PNG stride (an int in stb) cannot overflow.
constexpr int kMaxSide = 1 << 15;

// Glyphs of stb_easy_font occupy rows [0, 9) of a line (descenders included);
// lines are 12 units apart.
constexpr int kGlyphHeight = 9;
constexpr int kLineAdvance = 12;

// stb_easy_font indexes its tables with (c - 32) and reads one entry past the
// character, so only printable ASCII (32..126) and newlines may reach it.
std::string SanitiseText(const std::string& text) {
  std::string clean = text;
  for (char& c : clean) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c != '\n' && (u < 32 || u > 126)) c = '?';
  }
  return clean;
}

}  // namespace

RgbImage::RgbImage(int width, int height, Rgb background) : width_(width), height_(height) {
  if (width <= 0 || height <= 0) {
    throw InputError("image: size " + std::to_string(width) + " x " + std::to_string(height) +
                     " is not positive");
  }
  if (width > kMaxSide || height > kMaxSide) {
    throw InputError("image: size " + std::to_string(width) + " x " + std::to_string(height) +
                     " is too large (at most " + std::to_string(kMaxSide) + " per side)");
  }
  const std::size_t count = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  pixels_.resize(count * 3);
  for (std::size_t i = 0; i < count; ++i) {
    pixels_[3 * i + 0] = background.r;
    pixels_[3 * i + 1] = background.g;
    pixels_[3 * i + 2] = background.b;
  }
}

void RgbImage::Set(int x, int y, Rgb colour) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  const std::size_t i =
      3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x));
  pixels_[i + 0] = colour.r;
  pixels_[i + 1] = colour.g;
  pixels_[i + 2] = colour.b;
}

Rgb RgbImage::Get(int x, int y) const {
  GF_CHECK(x >= 0 && y >= 0 && x < width_ && y < height_);
  const std::size_t i =
      3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x));
  return Rgb{pixels_[i + 0], pixels_[i + 1], pixels_[i + 2]};
}

void RgbImage::FillRect(int x0, int y0, int x1, int y1, Rgb colour) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, width_);
  y1 = std::min(y1, height_);
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) Set(x, y, colour);
  }
}

void RgbImage::DrawRect(int x0, int y0, int x1, int y1, Rgb colour) {
  if (x1 <= x0 || y1 <= y0) return;
  FillRect(x0, y0, x1, y0 + 1, colour);      // top
  FillRect(x0, y1 - 1, x1, y1, colour);      // bottom
  FillRect(x0, y0, x0 + 1, y1, colour);      // left
  FillRect(x1 - 1, y0, x1, y1, colour);      // right
}

// Coordinates are continuous: pixel (i, j) covers [i, i+1) × [j, j+1), so its
// centre is (i + 0.5, j + 0.5). The line is the rectangle of width
// `thickness` around the segment; a pixel is set if its centre lies in it,
// with half-open bounds (along the segment [0, length), across it
// [-t/2, t/2)) so that a line from (2, 10.5) to (8, 10.5) sets exactly
// x = 2..7 of row 10, in the manner of FillRect. Thick lines (> 1.5 px) get
// round caps, so that polylines join without notches.
void RgbImage::DrawLine(double x0, double y0, double x1, double y1, Rgb colour, double thickness) {
  if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) return;
  if (!(thickness > 0.0)) return;
  const double t = std::max(thickness, 1.0);
  const double half = 0.5 * t;
  const double dx = x1 - x0, dy = y1 - y0;
  const double length = std::hypot(dx, dy);
  if (length <= 0.0) {
    if (t > 1.5) {
      FillDisc(x0, y0, half, colour);
    } else if (std::abs(x0) < INT_MAX && std::abs(y0) < INT_MAX) {
      Set(static_cast<int>(std::floor(x0)), static_cast<int>(std::floor(y0)), colour);
    }
    return;
  }
  const double ux = dx / length, uy = dy / length;  // along the segment
  const double nx = -uy, ny = ux;                    // across it
  // Bounding box, clipped to the image (this also keeps the int casts safe).
  const double pad = half + 1.0;
  const double bx0 = std::max(std::min(x0, x1) - pad, 0.0);
  const double by0 = std::max(std::min(y0, y1) - pad, 0.0);
  const double bx1 = std::min(std::max(x0, x1) + pad, static_cast<double>(width_));
  const double by1 = std::min(std::max(y0, y1) + pad, static_cast<double>(height_));
  if (bx0 >= bx1 || by0 >= by1) return;
  const int ix0 = static_cast<int>(std::floor(bx0)), iy0 = static_cast<int>(std::floor(by0));
  const int ix1 = static_cast<int>(std::ceil(bx1)), iy1 = static_cast<int>(std::ceil(by1));
  for (int y = iy0; y < iy1; ++y) {
    for (int x = ix0; x < ix1; ++x) {
      const double px = x + 0.5 - x0, py = y + 0.5 - y0;
      const double along = px * ux + py * uy;
      const double across = px * nx + py * ny;
      if (along >= 0.0 && along < length && across >= -half && across < half) Set(x, y, colour);
    }
  }
  if (t > 1.5) {
    FillDisc(x0, y0, half, colour);
    FillDisc(x1, y1, half, colour);
  }
}

// A pixel is set if its centre is within `radius` of (cx, cy); the pixel
// holding the centre is always set, so that tiny markers never vanish.
void RgbImage::FillDisc(double cx, double cy, double radius, Rgb colour) {
  if (!std::isfinite(cx) || !std::isfinite(cy) || !(radius > 0.0) || !std::isfinite(radius)) return;
  const double bx0 = std::max(cx - radius - 1.0, 0.0);
  const double by0 = std::max(cy - radius - 1.0, 0.0);
  const double bx1 = std::min(cx + radius + 1.0, static_cast<double>(width_));
  const double by1 = std::min(cy + radius + 1.0, static_cast<double>(height_));
  if (bx0 >= bx1 || by0 >= by1) return;
  const int ix0 = static_cast<int>(std::floor(bx0)), iy0 = static_cast<int>(std::floor(by0));
  const int ix1 = static_cast<int>(std::ceil(bx1)), iy1 = static_cast<int>(std::ceil(by1));
  const double r2 = radius * radius;
  for (int y = iy0; y < iy1; ++y) {
    for (int x = ix0; x < ix1; ++x) {
      const double ddx = x + 0.5 - cx, ddy = y + 0.5 - cy;
      if (ddx * ddx + ddy * ddy <= r2) Set(x, y, colour);
    }
  }
  if (cx >= 0.0 && cy >= 0.0 && cx < width_ && cy < height_) {
    Set(static_cast<int>(std::floor(cx)), static_cast<int>(std::floor(cy)), colour);
  }
}

int RgbImage::DrawText(int x, int y, const std::string& text, Rgb colour, int scale) {
  if (text.empty()) return 0;
  scale = std::max(scale, 1);
  std::string clean = SanitiseText(text);
  // At most ~15 segments per glyph, 64 bytes per quad.
  std::vector<char> buffer(clean.size() * 1024 + 64);
  const int quads = stb_easy_font_print(0.0f, 0.0f, clean.data(), nullptr, buffer.data(),
                                        static_cast<int>(std::min<std::size_t>(buffer.size(), INT_MAX)));
  for (int q = 0; q < quads; ++q) {
    // Four vertices of 16 bytes: x, y, z (floats) and an RGBA colour. The
    // quads are axis-aligned, so the first and third vertices are opposite.
    float v0[2], v2[2];
    std::copy_n(reinterpret_cast<const unsigned char*>(buffer.data() + 64 * q),
                sizeof(v0), reinterpret_cast<unsigned char*>(v0));
    std::copy_n(reinterpret_cast<const unsigned char*>(buffer.data() + 64 * q + 32),
                sizeof(v2), reinterpret_cast<unsigned char*>(v2));
    const int qx0 = static_cast<int>(std::lround(std::min(v0[0], v2[0])));
    const int qy0 = static_cast<int>(std::lround(std::min(v0[1], v2[1])));
    const int qx1 = static_cast<int>(std::lround(std::max(v0[0], v2[0])));
    const int qy1 = static_cast<int>(std::lround(std::max(v0[1], v2[1])));
    FillRect(x + qx0 * scale, y + qy0 * scale, x + qx1 * scale, y + qy1 * scale, colour);
  }
  return TextWidth(text, scale);
}

int RgbImage::TextWidth(const std::string& text, int scale) {
  if (text.empty()) return 0;
  std::string clean = SanitiseText(text);
  return stb_easy_font_width(clean.data()) * std::max(scale, 1);
}

// The height of one line of glyphs, descenders included (lines of a
// multi-line string are 12 × scale apart).
int RgbImage::TextHeight(int scale) {
  static_assert(kGlyphHeight <= kLineAdvance, "glyphs fit in a line");
  return kGlyphHeight * std::max(scale, 1);
}

void RgbImage::WritePng(const std::string& path) const {
  if (path.empty()) throw RuntimeFailure("(empty path): cannot write PNG");
  // Encoded in memory, then written as any other file (internal/files.h).
  std::string png;
  const auto append = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
  };
  if (stbi_write_png_to_func(append, &png, width_, height_, 3, pixels_.data(), width_ * 3) == 0) {
    throw RuntimeFailure(path + ": cannot encode PNG");
  }
  WriteFileAtomically(path, png);
}

RgbImage RgbImage::Load(const std::string& path) {
  const std::string bytes = ReadTextFile(path);  // names the file if it is missing or unreadable
  if (bytes.size() > static_cast<std::size_t>(INT_MAX)) throw InputError(path + ": image file too large");
  int width = 0, height = 0, channels = 0;
  const auto* data = reinterpret_cast<const stbi_uc*>(bytes.data());
  if (!stbi_info_from_memory(data, static_cast<int>(bytes.size()), &width, &height, &channels)) {
    throw InputError(path + ": not a PNG or JPEG image (" + stbi_failure_reason() + ")");
  }
  if (width < 1 || height < 1 || width > kMaxSide || height > kMaxSide) {
    throw InputError(path + ": image size " + std::to_string(width) + " x " + std::to_string(height) +
                     " is outside [1, 32768]");
  }
  stbi_uc* pixels = stbi_load_from_memory(data, static_cast<int>(bytes.size()), &width, &height, &channels, 3);
  if (pixels == nullptr) throw InputError(path + ": cannot decode image (" + stbi_failure_reason() + ")");
  RgbImage image(width, height);
  std::copy(pixels, pixels + 3 * static_cast<std::size_t>(width) * height, image.pixels_.begin());
  stbi_image_free(pixels);
  return image;
}

}  // namespace gf
