// guidefield — scanning an OFF file before OpenMesh reads it.
#include "scene/io/mesh_scan_common.h"

namespace gf::detail::mesh_scan {
namespace {

// The next line that is not blank. OpenMesh misreads comment lines anywhere
// in an OFF file, so they are refused rather than skipped.
bool ReadOffLine(Source& src, std::string_view& line) {
  while (src.ReadLine(line)) {
    std::string_view first;
    if (!Words(line).Next(first)) continue;
    if (first[0] == '#') src.FailHere("comment lines are not supported inside an OFF file");
    return true;
  }
  return false;
}

}  // namespace

void ValidateOff(Source& src) {
  std::string_view line;
  if (!src.ReadLine(line)) src.Fail("not an OFF file (it is empty)");
  // OpenMesh wants the keyword at the very start of the first line, with the
  // prefixes it knows: ST (texture coordinates), C (colour), N (normal), 4
  // (homogeneous). n (a dimension line) is not supported here.
  const std::string_view keyword = line.substr(0, line.find_first_of(" \t\v\f#"));
  std::string_view rest = keyword;
  if (rest.substr(0, 2) == "ST") rest.remove_prefix(2);
  if (rest.substr(0, 1) == "C") rest.remove_prefix(1);
  if (rest.substr(0, 1) == "N") rest.remove_prefix(1);
  if (rest.substr(0, 1) == "4") rest.remove_prefix(1);
  if (rest == "nOFF") src.FailHere("nOFF (with a dimension line) is not supported");
  if (rest != "OFF") src.FailHere("not an OFF file (the first line must start with 'OFF', not " + Quote(line) + ")");
  {
    Words words(StripComment(line.substr(keyword.size())));
    std::string_view word;
    if (words.Next(word)) {
      if (word == "BINARY") src.FailHere("binary OFF is not supported");
      // OpenMesh ignores them and takes the next line for the counts.
      src.FailHere("counts on the 'OFF' line are not supported (put 'vertices faces edges' on the next line)");
    }
  }

  // "nv nf ne", and nothing else: OpenMesh would read the rest as a vertex.
  if (!ReadOffLine(src, line)) src.Fail("truncated (no 'vertices faces edges' line)");
  std::vector<std::string_view> counts;
  {
    Words words(line);
    for (std::string_view word; counts.size() < 4 && words.Next(word);) counts.push_back(word);
  }
  if (counts.size() != 3) src.FailHere("OFF counts line must hold 3 integers (vertices faces edges)");
  const std::int64_t vertices = HeaderCount(src, counts[0], "vertex count");
  const std::int64_t faces = HeaderCount(src, counts[1], "face count");
  HeaderCount(src, counts[2], "edge count");

  std::string_view word;
  for (std::int64_t v = 0; v < vertices; ++v) {
    if (!ReadOffLine(src, line)) src.Fail(Truncated(vertices, faces));
    Words values(StripComment(line));
    int n = 0;
    for (; values.Next(word); ++n) FiniteNumber(src, word, n < 3 ? "vertex coordinate" : "vertex value", n < 3);
    if (n < 3) src.FailHere("vertex has " + Count(n, "coordinate", "coordinates") + " (need at least 3)");
  }
  for (std::int64_t f = 0; f < faces; ++f) {
    if (!ReadOffLine(src, line)) src.Fail(Truncated(vertices, faces));
    Words values(StripComment(line));
    if (!values.Next(word)) src.FailHere("face line has no vertex count");
    const std::int64_t n = Integer(src, word, "face vertex count");
    if (n < 3) src.FailHere("face has " + Count(n, "vertex", "vertices") + " (need at least 3)");
    for (std::int64_t k = 0; k < n; ++k) {
      if (!values.Next(word)) {
        src.FailHere("face promises " + Count(n, "vertex", "vertices") + " but lists " + std::to_string(k));
      }
      CheckZeroBasedIndex(src, word, vertices);
    }
    // A face colour may follow: 3 or 4 components (RGB or RGBA), each a
    // number in [0, 255] (integers, or reals in [0, 1]). Anything else is
    // refused, a colour-map index (1 value) too: OpenMesh reads what follows
    // as a colour and, for some values (3 0 1 2 4000000000), never returns.
    int components = 0;
    for (; values.Next(word); ++components) {
      double value = 0.0;
      if (components == 4 || ParseDouble(word, &value) != NumberStatus::kOk || value < 0.0 || value > 255.0) {
        src.FailHere("face line has " + Quote(word) + " after its " + Count(n, "vertex", "vertices") +
                     " (only a colour may follow: 3 or 4 numbers in [0, 255])");
      }
    }
    if (components != 0 && components < 3) {
      src.FailHere("face colour has " + Count(components, "component", "components") + " (need 3 or 4)");
    }
  }
}

}  // namespace gf::detail::mesh_scan
