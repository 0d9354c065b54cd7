// guidefield — scanning an STL file (ASCII or binary) before OpenMesh reads it.
#include "scene/io/mesh_scan_common.h"

namespace gf::detail::mesh_scan {
namespace {

// As OpenMesh tells them apart: ASCII starts with "solid" and has "facet"
// after its first line.
bool IsAsciiStl(std::string_view prefix) {
  const std::size_t start = prefix.find_first_not_of(" \t\r\n");
  if (start == std::string_view::npos || !StartsWithNoCase(prefix.substr(start), "solid")) return false;
  const std::size_t newline = prefix.find('\n', start);
  if (newline == std::string_view::npos) return false;
  for (std::size_t i = newline; i + 5 <= prefix.size(); ++i) {
    if (StartsWithNoCase(prefix.substr(i), "facet")) return true;
  }
  return false;
}

void ValidateAsciiStl(Source& src) {
  std::string_view line;
  while (src.ReadLine(line)) {
    Words words(line);
    std::string_view keyword, word;
    if (!words.Next(keyword) || !EqualsNoCase(keyword, "vertex")) continue;
    int n = 0;
    for (; words.Next(word); ++n) {
      if (n == 3) src.FailHere("vertex line has more than 3 coordinates (" + Quote(word) + " is extra)");
      FiniteNumber(src, word, "vertex coordinate", true);
    }
    if (n < 3) src.FailHere("vertex line has " + Count(n, "coordinate", "coordinates") + " (need 3)");
  }
}

void ValidateBinaryStl(Source& src) {
  unsigned char header[84];
  if (!src.ReadBytes(header, sizeof header)) {
    src.Fail("truncated (shorter than the 84-byte header of a binary STL)");
  }
  const std::uint64_t triangles = LoadUnsigned(header + 80, 4, false);
  const std::uint64_t expected = 84 + 50 * triangles;
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(src.Path(), ec);
  if (ec) src.Fail("cannot read file size");
  if (size < expected) {
    src.Fail("truncated (header promises " + Count(static_cast<std::int64_t>(triangles), "triangle", "triangles") +
             ", " + std::to_string(expected) + " bytes; the file has " + std::to_string(size) + ")");
  }
  if (size > expected) {
    src.Fail("binary STL has " + std::to_string(size) + " bytes, but its header's " +
             Count(static_cast<std::int64_t>(triangles), "triangle", "triangles") + " take exactly " +
             std::to_string(expected));
  }
  unsigned char record[50];
  for (std::uint64_t t = 0; t < triangles; ++t) {
    if (!src.ReadBytes(record, sizeof record)) src.Fail("truncated (file ended while being read)");
    for (int c = 0; c < 9; ++c) {  // the three corners, after the normal
      const std::uint32_t bits = static_cast<std::uint32_t>(LoadUnsigned(record + 12 + 4 * c, 4, false));
      float value = 0.0f;
      std::memcpy(&value, &bits, 4);
      if (!std::isfinite(value)) {
        src.Fail("triangle " + std::to_string(t) + " has a non-finite vertex coordinate (" + FormatValue(value) +
                 ")");
      }
    }
  }
}

}  // namespace

void ValidateStl(Source& src) {
  if (IsAsciiStl(src.Prefix())) {
    ValidateAsciiStl(src);
  } else {
    ValidateBinaryStl(src);
  }
}

}  // namespace gf::detail::mesh_scan
