#include "mesh_validate.h"

#include <algorithm>
#include <cctype>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "guidefield/core/error.h"
#include "internal/number.h"

namespace gf::detail {
namespace {

// Element counts (PLY, OFF) above this are refused: OpenMesh indexes vertices
// and faces with int.
constexpr std::int64_t kMaxCount = std::numeric_limits<std::int32_t>::max();
// A longer line is not a mesh file (or not one we can check).
constexpr std::size_t kMaxLineBytes = std::size_t{4} << 20;
constexpr std::size_t kBufferBytes = std::size_t{1} << 16;

// ---------------------------------------------------------------- messages

// A token as it may appear in a one-line message: printable, at most 40 bytes.
std::string Quote(std::string_view token) {
  std::string out = "'";
  const std::size_t shown = std::min<std::size_t>(token.size(), 40);
  for (std::size_t i = 0; i < shown; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    out.push_back(c >= 0x20 && c < 0x7f ? static_cast<char>(c) : '?');
  }
  if (token.size() > shown) out += "...";
  out += "'";
  return out;
}

std::string Count(std::int64_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

std::string FormatValue(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

bool EqualsNoCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) {
      return false;
    }
  }
  return true;
}

bool StartsWithNoCase(std::string_view text, std::string_view prefix) {
  return text.size() >= prefix.size() && EqualsNoCase(text.substr(0, prefix.size()), prefix);
}

// ---------------------------------------------------------------- reading

// The file, read once through one buffer: lines (with their numbers) or raw
// bytes, and the errors that name the file and, where known, the line.
class Source {
 public:
  explicit Source(const std::string& path) : path_(path), in_(path, std::ios::binary), buffer_(kBufferBytes) {
    if (!in_) Fail("cannot open file");
    Fill();
  }

  [[noreturn]] void Fail(const std::string& what) const { throw InputError(path_ + ": " + what); }
  [[noreturn]] void FailAt(std::size_t line, const std::string& what) const {
    throw InputError(path_ + ":" + std::to_string(line) + ": " + what);
  }
  [[noreturn]] void FailHere(const std::string& what) const { FailAt(line_, what); }

  const std::string& Path() const { return path_; }
  std::size_t Line() const { return line_; }
  // Bytes handed out so far (lines with their '\n', and raw bytes).
  std::uint64_t Offset() const { return offset_; }

  // The first bytes of the file (up to 64 KiB), for telling formats apart.
  // Valid only before anything is read.
  std::string_view Prefix() const { return {buffer_.data() + begin_, end_ - begin_}; }

  // The next line, without its '\n' and a trailing '\r'; false at the end of
  // the file. The view lasts until the next read.
  bool ReadLine(std::string_view& line) {
    std::size_t scanned = 0;
    for (;;) {
      const char* start = buffer_.data() + begin_;
      const std::size_t available = end_ - begin_;
      const void* newline = std::memchr(start + scanned, '\n', available - scanned);
      std::size_t length = 0;
      std::size_t take = 0;
      if (newline != nullptr) {
        length = static_cast<std::size_t>(static_cast<const char*>(newline) - start);
        take = length + 1;
      } else if (eof_) {
        if (available == 0) return false;
        length = take = available;
      } else {
        scanned = available;
        if (scanned > kMaxLineBytes) FailAt(line_ + 1, "line is longer than 4 MiB");
        Fill();
        continue;
      }
      begin_ += take;
      offset_ += take;
      ++line_;
      if (length > 0 && start[length - 1] == '\r') --length;
      line = std::string_view(start, length);
      return true;
    }
  }

  // Copies the next `size` bytes to `out`; false if the file ends first.
  bool ReadBytes(unsigned char* out, std::size_t size) {
    while (size > 0) {
      if (begin_ == end_) {
        if (eof_) return false;
        Fill();
        continue;
      }
      const std::size_t n = std::min(size, end_ - begin_);
      std::memcpy(out, buffer_.data() + begin_, n);
      begin_ += n;
      offset_ += n;
      out += n;
      size -= n;
    }
    return true;
  }

  // Skips the next `size` bytes; false if the file ends first.
  bool Skip(std::uint64_t size) {
    while (size > 0) {
      if (begin_ == end_) {
        if (eof_) return false;
        Fill();
        continue;
      }
      const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(size, end_ - begin_));
      begin_ += n;
      offset_ += n;
      size -= n;
    }
    return true;
  }

 private:
  // Moves the unread bytes to the front (growing the buffer if it is full of
  // them) and reads more after them.
  void Fill() {
    if (begin_ > 0) {
      std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
      end_ -= begin_;
      begin_ = 0;
    }
    if (end_ == buffer_.size()) buffer_.resize(buffer_.size() * 2);
    const std::size_t wanted = buffer_.size() - end_;
    in_.read(buffer_.data() + end_, static_cast<std::streamsize>(wanted));
    const std::size_t got = static_cast<std::size_t>(in_.gcount());
    if (in_.bad()) Fail("cannot read file");
    end_ += got;
    if (got < wanted) eof_ = true;
  }

  std::string path_;
  std::ifstream in_;
  std::vector<char> buffer_;
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
  bool eof_ = false;
  std::size_t line_ = 0;
  std::uint64_t offset_ = 0;
};

// Whitespace-separated words of one line.
class Words {
 public:
  explicit Words(std::string_view line) : rest_(line) {}

  bool Next(std::string_view& word) {
    std::size_t i = 0;
    while (i < rest_.size() && IsSpace(rest_[i])) ++i;
    if (i == rest_.size()) {
      rest_ = {};
      return false;
    }
    std::size_t j = i;
    while (j < rest_.size() && !IsSpace(rest_[j])) ++j;
    word = rest_.substr(i, j - i);
    rest_ = rest_.substr(j);
    return true;
  }

 private:
  static bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
  std::string_view rest_;
};

bool IsBlank(std::string_view line) {
  std::string_view word;
  return !Words(line).Next(word);
}

// The line up to a '#' comment.
std::string_view StripComment(std::string_view line) { return line.substr(0, line.find('#')); }

// ---------------------------------------------------------------- numbers
//
// The one grammar of text inputs (internal/number.h): decimal only, which
// OpenMesh's stream reading takes too, to the same value.

// A finite number, or fails at the current line: "WHAT 'word' is not ...".
// A vertex coordinate must also fit in the float the mesh keeps.
double FiniteNumber(const Source& src, std::string_view word, const std::string& what, bool coordinate) {
  double value = 0.0;
  const NumberStatus status = ParseDouble(word, &value);
  if (status == NumberStatus::kNotFinite) src.FailHere(what + " " + Quote(word) + " is not a finite number");
  if (status != NumberStatus::kOk) src.FailHere(what + " " + Quote(word) + " is not a number");
  if (coordinate && std::fabs(value) > FLT_MAX) {
    src.FailHere(what + " " + Quote(word) + " does not fit in a 32-bit float");
  }
  return value;
}

std::int64_t Integer(const Source& src, std::string_view word, const std::string& what) {
  std::int64_t value = 0;
  if (ParseInteger(word, &value) != NumberStatus::kOk) src.FailHere(what + " " + Quote(word) + " is not an integer");
  return value;
}

// A header count: a non-negative integer OpenMesh can index.
std::int64_t HeaderCount(const Source& src, std::string_view word, const std::string& what) {
  std::int64_t value = 0;
  const NumberStatus parsed = ParseInteger(word, 0, kMaxCount, &value);
  if (parsed == NumberStatus::kMalformed || word[0] == '-') {
    src.FailHere(what + " " + Quote(word) + " is not a non-negative integer");
  }
  if (parsed != NumberStatus::kOk) {
    src.FailHere(what + " " + Quote(word) + " is too large (at most " + std::to_string(kMaxCount) + ")");
  }
  return value;
}

// A face's vertex index, 0-based, in [0, vertices).
void CheckZeroBasedIndex(const Source& src, std::string_view word, std::int64_t vertices) {
  const std::int64_t index = Integer(src, word, "face index");
  if (index < 0 || index >= vertices) {
    src.FailHere("face index " + std::to_string(index) + " is out of range (" +
                 Count(vertices, "vertex", "vertices") + ")");
  }
}

std::string Truncated(std::int64_t vertices, std::int64_t faces) {
  return "truncated (header promises " + Count(vertices, "vertex", "vertices") + " and " +
         Count(faces, "face", "faces") + ")";
}

// ---------------------------------------------------------------- PLY

struct PlyType {
  const char* name;
  int size;
  bool is_float;
  bool is_signed;
};

constexpr PlyType kPlyTypes[] = {
    {"char", 1, false, true},     {"uchar", 1, false, false},   {"short", 2, false, true},
    {"ushort", 2, false, false},  {"int", 4, false, true},      {"uint", 4, false, false},
    {"float", 4, true, true},     {"double", 8, true, true},    {"int8", 1, false, true},
    {"uint8", 1, false, false},   {"int16", 2, false, true},    {"uint16", 2, false, false},
    {"int32", 4, false, true},    {"uint32", 4, false, false},  {"float32", 4, true, true},
    {"float64", 8, true, true},
};

const PlyType* FindPlyType(std::string_view name) {
  for (const PlyType& type : kPlyTypes) {
    if (name == type.name) return &type;
  }
  return nullptr;
}

struct PlyProperty {
  std::string name;
  bool is_list = false;
  const PlyType* count_type = nullptr;  // lists only
  const PlyType* type = nullptr;        // the value, or a list's items
  bool is_coordinate = false;           // x, y or z of the vertex element
  bool is_face_indices = false;         // the face element's vertex list
};

struct PlyElement {
  std::string name;
  std::int64_t count = 0;
  std::size_t line = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyFormat { kNone, kAscii, kBinaryLittleEndian, kBinaryBigEndian };

struct PlyHeader {
  PlyFormat format = PlyFormat::kNone;
  std::vector<PlyElement> elements;
  std::size_t vertex = 0;  // index into elements
  std::size_t face = 0;
};

const PlyType& HeaderType(const Source& src, std::string_view word) {
  const PlyType* type = FindPlyType(word);
  if (type == nullptr) src.FailHere("unknown PLY property type " + Quote(word));
  return *type;
}

PlyHeader ReadPlyHeader(Source& src) {
  std::string_view line;
  if (!src.ReadLine(line)) src.Fail("not a PLY file (no 'ply' line)");
  {
    Words words(line);
    std::string_view first, extra;
    if (!words.Next(first) || first != "ply" || words.Next(extra)) src.Fail("not a PLY file (no 'ply' line)");
  }
  PlyHeader header;
  bool ended = false;
  while (!ended && src.ReadLine(line)) {
    Words words(line);
    std::string_view keyword;
    if (!words.Next(keyword) || keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "end_header") {
      ended = true;
      continue;
    }
    std::vector<std::string_view> rest;
    for (std::string_view word; rest.size() < 5 && words.Next(word);) rest.push_back(word);
    if (keyword == "format") {
      if (header.format != PlyFormat::kNone) src.FailHere("second 'format' line in the PLY header");
      if (rest.size() != 2) {
        src.FailHere("malformed format line (expected 'format ascii|binary_little_endian|binary_big_endian 1.0')");
      }
      if (rest[0] == "ascii") {
        header.format = PlyFormat::kAscii;
      } else if (rest[0] == "binary_little_endian") {
        header.format = PlyFormat::kBinaryLittleEndian;
      } else if (rest[0] == "binary_big_endian") {
        header.format = PlyFormat::kBinaryBigEndian;
      } else {
        src.FailHere("unknown PLY format " + Quote(rest[0]));
      }
      if (rest[1] != "1.0") src.FailHere("unsupported PLY version " + Quote(rest[1]) + " (expected 1.0)");
    } else if (keyword == "element") {
      if (rest.size() != 2) src.FailHere("malformed element line (expected 'element NAME COUNT')");
      PlyElement element;
      element.name = std::string(rest[0]);
      element.count = HeaderCount(src, rest[1], "element count");
      element.line = src.Line();
      for (const PlyElement& other : header.elements) {
        if (other.name == element.name) src.FailHere("second " + Quote(element.name) + " element in the PLY header");
      }
      header.elements.push_back(std::move(element));
    } else if (keyword == "property") {
      if (header.elements.empty()) src.FailHere("property line before any element line");
      PlyProperty property;
      if (!rest.empty() && rest[0] == "list") {
        if (rest.size() != 4) src.FailHere("malformed property line (expected 'property list TYPE TYPE NAME')");
        property.is_list = true;
        property.count_type = &HeaderType(src, rest[1]);
        property.type = &HeaderType(src, rest[2]);
        if (property.count_type->is_float) {
          src.FailHere("PLY list count type " + Quote(rest[1]) + " is not an integer type");
        }
        property.name = std::string(rest[3]);
      } else {
        if (rest.size() != 2) src.FailHere("malformed property line (expected 'property TYPE NAME')");
        property.type = &HeaderType(src, rest[0]);
        property.name = std::string(rest[1]);
      }
      header.elements.back().properties.push_back(std::move(property));
    } else {
      src.FailHere("unknown PLY header line " + Quote(line));
    }
  }
  if (!ended) src.Fail("PLY header has no 'end_header' line");
  if (header.format == PlyFormat::kNone) src.Fail("PLY header has no 'format' line");

  const auto find_element = [&](const char* name) {
    for (std::size_t i = 0; i < header.elements.size(); ++i) {
      if (header.elements[i].name == name) return i;
    }
    src.Fail(std::string("PLY header has no '") + name + "' element");
  };
  header.vertex = find_element("vertex");
  header.face = find_element("face");
  if (header.face < header.vertex) {
    src.FailAt(header.elements[header.face].line, "PLY 'face' element before the 'vertex' element is not supported");
  }

  PlyElement& vertex = header.elements[header.vertex];
  for (const char* axis : {"x", "y", "z"}) {
    bool found = false;
    for (PlyProperty& property : vertex.properties) {
      if (property.name == axis && !property.is_list) {
        property.is_coordinate = found = true;
      }
    }
    if (!found) src.FailAt(vertex.line, std::string("PLY vertex element has no '") + axis + "' property");
  }
  PlyElement& face = header.elements[header.face];
  // The face's vertex list: the one named as OpenMesh names it, else the first list.
  PlyProperty* indices = nullptr;
  for (PlyProperty& property : face.properties) {
    if (property.is_list && (property.name == "vertex_indices" || property.name == "vertex_index")) {
      indices = &property;
      break;
    }
  }
  for (PlyProperty& property : face.properties) {
    if (indices == nullptr && property.is_list) indices = &property;
  }
  if (indices == nullptr) src.FailAt(face.line, "PLY face element has no list property (vertex_indices)");
  indices->is_face_indices = true;
  if (indices->type->is_float) {
    src.FailAt(face.line, std::string("PLY face index type '") + indices->type->name + "' is not an integer type");
  }
  return header;
}

// What a value of `element`'s `property` is called in messages.
std::string PlyValueName(const PlyElement& element, const PlyProperty& property) {
  if (property.is_coordinate) return "vertex coordinate";
  return element.name + " property " + Quote(property.name) + " value";
}

// One ASCII record: a value per scalar property, a count and that many values
// per list; integers where the type is an integer type.
void CheckPlyAsciiRecord(const Source& src, std::string_view line, const PlyElement& element,
                         std::int64_t vertices) {
  Words words(line);
  std::string_view word;
  const auto next = [&](const std::string& what) {
    if (!words.Next(word)) src.FailHere(element.name + " line has too few values (missing " + what + ")");
    return word;
  };
  for (const PlyProperty& property : element.properties) {
    if (property.is_list) {
      const std::string what = property.is_face_indices ? "face vertex count" : PlyValueName(element, property) +
                                                                                    " count";
      const std::int64_t n = Integer(src, next(what), what);
      if (property.is_face_indices && n < 3) {
        src.FailHere("face has " + Count(n, "vertex", "vertices") + " (need at least 3)");
      }
      if (n < 0) src.FailHere(what + " " + std::to_string(n) + " is negative");
      for (std::int64_t k = 0; k < n; ++k) {
        if (property.is_face_indices) {
          CheckZeroBasedIndex(src, next("face index"), vertices);
        } else if (property.type->is_float) {
          FiniteNumber(src, next(PlyValueName(element, property)), PlyValueName(element, property), false);
        } else {
          Integer(src, next(PlyValueName(element, property)), PlyValueName(element, property));
        }
      }
    } else if (property.type->is_float) {
      const std::string what = PlyValueName(element, property);
      FiniteNumber(src, next(what), what, property.is_coordinate);
    } else {
      const std::string what = PlyValueName(element, property);
      Integer(src, next(what), what);
    }
  }
  if (words.Next(word)) {
    src.FailHere(element.name + " line has more values than the header declares (" + Quote(word) + " is extra)");
  }
}

void CheckPlyAscii(Source& src, const PlyHeader& header) {
  const std::int64_t vertices = header.elements[header.vertex].count;
  const std::int64_t faces = header.elements[header.face].count;
  std::string_view line;
  for (const PlyElement& element : header.elements) {
    for (std::int64_t r = 0; r < element.count; ++r) {
      do {
        if (!src.ReadLine(line)) {
          if (element.name == "vertex" || element.name == "face") src.Fail(Truncated(vertices, faces));
          src.Fail("truncated (header promises " + std::to_string(element.count) + " " + Quote(element.name) +
                   " elements)");
        }
      } while (IsBlank(line));
      CheckPlyAsciiRecord(src, line, element, vertices);
    }
  }
}

std::uint64_t LoadUnsigned(const unsigned char* bytes, int size, bool big_endian) {
  std::uint64_t value = 0;
  for (int i = 0; i < size; ++i) value = (value << 8) | bytes[big_endian ? i : size - 1 - i];
  return value;
}

double LoadFloat(const unsigned char* bytes, const PlyType& type, bool big_endian) {
  const std::uint64_t bits = LoadUnsigned(bytes, type.size, big_endian);
  if (type.size == 4) {
    const std::uint32_t bits32 = static_cast<std::uint32_t>(bits);
    float value = 0.0f;
    static_assert(sizeof value == 4, "PLY float is 4 bytes");
    std::memcpy(&value, &bits32, 4);
    return value;
  }
  double value = 0.0;
  static_assert(sizeof value == 8, "PLY double is 8 bytes");
  std::memcpy(&value, &bits, 8);
  return value;
}

std::int64_t LoadInteger(const unsigned char* bytes, const PlyType& type, bool big_endian) {
  const std::uint64_t bits = LoadUnsigned(bytes, type.size, big_endian);
  if (type.is_signed && type.size < 8 && (bits >> (8 * type.size - 1)) != 0) {
    return static_cast<std::int64_t>(bits) - (std::int64_t{1} << (8 * type.size));
  }
  return static_cast<std::int64_t>(bits);
}

// a·b + c, saturating (the counts are bounded, the property lists are not).
std::uint64_t MulAdd(std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
  if (b != 0 && a > (kMax - c) / b) return kMax;
  return a * b + c;
}

// The fewest bytes a binary record of `element` can take: every scalar, every
// list's count, and a face's three indices.
std::uint64_t MinRecordBytes(const PlyElement& element) {
  std::uint64_t bytes = 0;
  for (const PlyProperty& property : element.properties) {
    if (property.is_list) {
      bytes = MulAdd(1, bytes, static_cast<std::uint64_t>(property.count_type->size));
      if (property.is_face_indices) bytes = MulAdd(3, static_cast<std::uint64_t>(property.type->size), bytes);
    } else {
      bytes = MulAdd(1, bytes, static_cast<std::uint64_t>(property.type->size));
    }
  }
  return bytes;
}

void CheckPlyBinary(Source& src, const PlyHeader& header) {
  const bool big_endian = header.format == PlyFormat::kBinaryBigEndian;
  const std::int64_t vertices = header.elements[header.vertex].count;
  const std::int64_t faces = header.elements[header.face].count;
  std::uint64_t needed = 0;
  for (const PlyElement& element : header.elements) {
    needed = MulAdd(static_cast<std::uint64_t>(element.count), MinRecordBytes(element), needed);
  }
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(src.Path(), ec);
  if (ec) src.Fail("cannot read file size");
  const std::uint64_t body = size > src.Offset() ? static_cast<std::uint64_t>(size) - src.Offset() : 0;
  if (body < needed) {
    src.Fail(Truncated(vertices, faces) + ": at least " + std::to_string(needed) + " bytes of data, the file has " +
             std::to_string(body));
  }
  // Walk the records up to the end of the vertex and face elements, checking
  // x, y, z and the faces' vertex lists as the ASCII scan does.
  const std::size_t last = std::max(header.vertex, header.face);
  unsigned char bytes[8];
  const auto read = [&](const PlyType& type) {
    if (!src.ReadBytes(bytes, static_cast<std::size_t>(type.size))) src.Fail(Truncated(vertices, faces));
  };
  for (std::size_t e = 0; e <= last; ++e) {
    const PlyElement& element = header.elements[e];
    const bool is_vertex = e == header.vertex;
    for (std::int64_t r = 0; r < element.count; ++r) {
      for (const PlyProperty& property : element.properties) {
        if (property.is_list) {
          read(*property.count_type);
          const std::int64_t n = LoadInteger(bytes, *property.count_type, big_endian);
          if (property.is_face_indices) {
            if (n < 3) {
              src.Fail("face " + std::to_string(r) + " has " + Count(n, "vertex", "vertices") +
                       " (need at least 3)");
            }
            for (std::int64_t k = 0; k < n; ++k) {
              read(*property.type);
              const std::int64_t index = LoadInteger(bytes, *property.type, big_endian);
              if (index < 0 || index >= vertices) {
                src.Fail("face " + std::to_string(r) + ": face index " + std::to_string(index) +
                         " is out of range (" + Count(vertices, "vertex", "vertices") + ")");
              }
            }
            continue;
          }
          if (n < 0) {
            src.Fail(element.name + " " + std::to_string(r) + ": " + Quote(property.name) + " list length " +
                     std::to_string(n) + " is negative");
          }
          if (!src.Skip(static_cast<std::uint64_t>(n) * static_cast<std::uint64_t>(property.type->size))) {
            src.Fail(Truncated(vertices, faces));
          }
        } else if (is_vertex && property.is_coordinate && property.type->is_float) {
          read(*property.type);
          const double value = LoadFloat(bytes, *property.type, big_endian);
          if (!std::isfinite(value)) {
            src.Fail("vertex " + std::to_string(r) + " has a non-finite coordinate (" + property.name + " = " +
                     FormatValue(value) + ")");
          }
          if (std::fabs(value) > FLT_MAX) {
            src.Fail("vertex " + std::to_string(r) + " has a coordinate that does not fit in a 32-bit float (" +
                     property.name + " = " + FormatValue(value) + ")");
          }
        } else if (!src.Skip(static_cast<std::uint64_t>(property.type->size))) {
          src.Fail(Truncated(vertices, faces));
        }
      }
    }
  }
}

void ValidatePly(Source& src) {
  const PlyHeader header = ReadPlyHeader(src);
  if (header.format == PlyFormat::kAscii) {
    CheckPlyAscii(src, header);
  } else {
    CheckPlyBinary(src, header);
  }
}

// ---------------------------------------------------------------- OBJ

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

// ---------------------------------------------------------------- OFF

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
  }
}

// ---------------------------------------------------------------- STL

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

void ValidateStl(Source& src) {
  if (IsAsciiStl(src.Prefix())) {
    ValidateAsciiStl(src);
  } else {
    ValidateBinaryStl(src);
  }
}

}  // namespace

void ValidateMeshFile(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  void (*validate)(Source&) = nullptr;
  if (ext == ".ply") {
    validate = ValidatePly;
  } else if (ext == ".obj") {
    validate = ValidateObj;
  } else if (ext == ".off") {
    validate = ValidateOff;
  } else if (ext == ".stl") {
    validate = ValidateStl;
  } else {
    return;
  }
  Source src(path);
  validate(src);
}

}  // namespace gf::detail
