// guidefield — scanning a PLY file (ASCII or binary) before OpenMesh reads it.
#include "scene/io/mesh_scan_common.h"

namespace gf::detail::mesh_scan {
namespace {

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

}  // namespace

void ValidatePly(Source& src) {
  const PlyHeader header = ReadPlyHeader(src);
  if (header.format == PlyFormat::kAscii) {
    CheckPlyAscii(src, header);
  } else {
    CheckPlyBinary(src, header);
  }
}

}  // namespace gf::detail::mesh_scan
