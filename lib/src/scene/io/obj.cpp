// guidefield — scanning a Wavefront OBJ file before OpenMesh reads it.
#include "scene/io/mesh_scan_common.h"

namespace gf::detail::mesh_scan {

void ValidateObj(Source& src) {
  std::int64_t vertices = 0;
  std::string_view line;
  while (src.ReadLine(line)) {
    Words words(StripComment(line));
    std::string_view keyword, word;
    if (!words.Next(keyword)) continue;
    if (keyword == "v" || keyword == "f") {
      // OpenMesh does not join a line ending in '\\' with the next one; it
      // drops the vertex or face, or reads part of it.
      const std::string_view content = StripComment(line);
      const std::size_t last = content.find_last_not_of(" \t\r\v\f");
      if (last != std::string_view::npos && content[last] == '\\') {
        src.FailHere("line continuation with '\\' is not supported");
      }
    }
    if (keyword == "v") {
      int n = 0;
      for (; words.Next(word); ++n) {
        FiniteNumber(src, word, n < 3 ? "vertex coordinate" : "vertex value", n < 3);
      }
      if (n < 3) src.FailHere("vertex has " + Count(n, "coordinate", "coordinates") + " (need at least 3)");
      ++vertices;
    } else if (keyword == "f") {
      int n = 0;
      for (; words.Next(word); ++n) {
        const std::string_view reference = word.substr(0, word.find('/'));
        std::int64_t index = 0;
        if (ParseInteger(reference, &index) != NumberStatus::kOk) {
          src.FailHere("face vertex " + Quote(word) + " does not start with an integer index");
        }
        if (index == 0) src.FailHere("face index 0 is not valid (OBJ indices start at 1)");
        if (index > vertices || index < -vertices) {
          src.FailHere("face index " + std::to_string(index) + " is out of range (" +
                       Count(vertices, "vertex", "vertices") + " so far)");
        }
      }
      if (n < 3) src.FailHere("face has " + Count(n, "vertex", "vertices") + " (need at least 3)");
    }
  }
}

}  // namespace gf::detail::mesh_scan
