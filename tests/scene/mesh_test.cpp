#include "guidefield/scene/mesh.h"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "scene_fixtures.h"
#include "test_util.h"

namespace gf {
namespace {

using test::InputErrorMessage;


// The triangle (0,0,0), (2,0,0), (0,1,0): counter-clockwise seen from +z, so
// by hand n = (b − a) × (c − a) / |…| = (2,0,0) × (0,1,0) / 2 = (0,0,1);
// area = ½·|(0,0,2)| = 1 m²; centroid = ((0+2+0)/3, (0+0+1)/3, 0) = (⅔, ⅓, 0).
void ExpectTheHandTriangle(const Mesh& mesh) {
  ASSERT_EQ(mesh.FaceCount(), 1u);
  EXPECT_EQ(mesh.VertexCount(), 3u);
  EXPECT_EQ(mesh.DroppedFaceCount(), 0u);
  const glm::dvec3 n = mesh.FaceNormals()[0];
  EXPECT_NEAR(n.x, 0.0, 1e-12);
  EXPECT_NEAR(n.y, 0.0, 1e-12);
  EXPECT_NEAR(n.z, 1.0, 1e-12);
  EXPECT_NEAR(mesh.FaceAreas()[0], 1.0, 1e-12);
  const glm::dvec3 c = mesh.FaceCentres()[0];
  EXPECT_NEAR(c.x, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(c.y, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(c.z, 0.0, 1e-12);
  EXPECT_EQ(mesh.BoundsMin(), glm::dvec3(0.0, 0.0, 0.0));
  EXPECT_EQ(mesh.BoundsMax(), glm::dvec3(2.0, 1.0, 0.0));
}

const char* const kObjTriangle = "# one triangle\nv 0 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\n";

TEST(MeshLoad, ObjTriangleNormalAreaCentroidByHand) {
  const std::string dir = test::ScratchDir();
  ExpectTheHandTriangle(Mesh::Load(test::WriteFile(dir, "t.obj", kObjTriangle)));
}

TEST(MeshLoad, ANonManifoldEdgeIsReadWithoutOpenMeshPrintingAnything) {
  // Three triangles on one edge (1–2): OpenMesh's reader complains
  // ("complex edge") on its error stream and duplicates vertices to add the
  // third. The library prints nothing; all three faces are kept.
  const std::string dir = test::ScratchDir();
  const std::string path = test::WriteFile(dir, "fan.obj",
                                           "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\n"
                                           "f 1 2 3\nf 2 1 4\nf 1 2 5\n");
  testing::internal::CaptureStderr();
  const Mesh mesh = Mesh::Load(path);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(mesh.FaceCount(), 3u);
}

TEST(MeshLoad, AVertexBeyondTheCoordinateLimitIsRefused) {
  EXPECT_CONTAINS(test::InputErrorMessage("far", [] {
                    Mesh::FromTriangles({{0, 0, 0}, {1, 0, 0}, {0, 1.9e18f, 0}}, {{0, 1, 2}}, "far");
                  }),
                  "vertex 2 has a non-finite coordinate or one beyond 1e6 m");
  EXPECT_EQ(Mesh::FromTriangles({{0, 0, 0}, {1e6f, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}, "at the limit").FaceCount(), 1u);
}

TEST(MeshLoad, ClockwiseWindingFlipsTheNormal) {
  // The same three points listed a, c, b: seen from +z they run clockwise,
  // so the front is −z.
  const std::string dir = test::ScratchDir();
  const Mesh mesh = Mesh::Load(test::WriteFile(dir, "t.obj", "v 0 0 0\nv 2 0 0\nv 0 1 0\nf 1 3 2\n"));
  ASSERT_EQ(mesh.FaceCount(), 1u);
  EXPECT_NEAR(mesh.FaceNormals()[0].z, -1.0, 1e-12);
  EXPECT_NEAR(mesh.FaceAreas()[0], 1.0, 1e-12);
}

TEST(MeshLoad, PlyAsciiTriangleSameAsObj) {
  const std::string dir = test::ScratchDir();
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n2 0 0\n0 1 0\n3 0 1 2\n";
  ExpectTheHandTriangle(Mesh::Load(test::WriteFile(dir, "t.ply", ply)));
}

TEST(MeshLoad, OffTriangleSameAsObj) {
  const std::string dir = test::ScratchDir();
  ExpectTheHandTriangle(Mesh::Load(test::WriteFile(dir, "t.off", "OFF\n3 1 0\n0 0 0\n2 0 0\n0 1 0\n3 0 1 2\n")));
}

TEST(MeshLoad, StlAsciiTriangleSameAsObj) {
  const std::string dir = test::ScratchDir();
  const std::string stl =
      "solid t\n"
      "  facet normal 0 0 1\n"
      "    outer loop\n"
      "      vertex 0 0 0\n"
      "      vertex 2 0 0\n"
      "      vertex 0 1 0\n"
      "    endloop\n"
      "  endfacet\n"
      "endsolid t\n";
  ExpectTheHandTriangle(Mesh::Load(test::WriteFile(dir, "t.stl", stl)));
}

TEST(MeshLoad, UpperCaseExtensionIsAccepted) {
  const std::string dir = test::ScratchDir();
  ExpectTheHandTriangle(Mesh::Load(test::WriteFile(dir, "T.OBJ", kObjTriangle)));
}

TEST(MeshLoad, QuadIsTriangulatedIntoTwoFacesWithTheQuadsArea) {
  // A 2 m × 3 m rectangle in z = 0, counter-clockwise from +z: 6 m² by hand.
  const std::string dir = test::ScratchDir();
  const Mesh mesh = Mesh::Load(test::WriteFile(dir, "q.obj", "v 0 0 0\nv 2 0 0\nv 2 3 0\nv 0 3 0\nf 1 2 3 4\n"));
  ASSERT_EQ(mesh.FaceCount(), 2u);
  EXPECT_NEAR(mesh.FaceAreas()[0] + mesh.FaceAreas()[1], 6.0, 1e-12);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_NEAR(mesh.FaceNormals()[k].z, 1.0, 1e-12) << "face " << k;
    EXPECT_NEAR(mesh.FaceAreas()[k], 3.0, 1e-12) << "face " << k;  // either diagonal halves the rectangle
  }
}

TEST(MeshLoad, ZeroAreaFacesAreDroppedAndCounted) {
  // One good triangle and one whose three (distinct) corners are collinear.
  const std::string dir = test::ScratchDir();
  const Mesh mesh = Mesh::Load(test::WriteFile(
      dir, "d.obj", "v 0 0 0\nv 2 0 0\nv 0 1 0\nv 5 5 0\nv 6 5 0\nv 7 5 0\nf 1 2 3\nf 4 5 6\n"));
  EXPECT_EQ(mesh.FaceCount(), 1u);
  EXPECT_EQ(mesh.DroppedFaceCount(), 1u);
  EXPECT_NEAR(mesh.FaceAreas()[0], 1.0, 1e-12);
}

TEST(MeshLoad, OnlyDegenerateFacesIsNoFaces) {
  const std::string dir = test::ScratchDir();
  const std::string path = test::WriteFile(dir, "d.obj", "v 5 5 0\nv 6 5 0\nv 7 5 0\nf 1 2 3\n");
  EXPECT_CONTAINS(InputErrorMessage(path, [&] { Mesh::Load(path); }), "no faces");
}

TEST(MeshLoad, NoFacesAtAllIsNoFaces) {
  const std::string dir = test::ScratchDir();
  const std::string path = test::WriteFile(dir, "v.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  EXPECT_CONTAINS(InputErrorMessage(path, [&] { Mesh::Load(path); }), "no faces");
}

TEST(MeshLoad, NanCoordinateInObjIsAnInputErrorNamingTheFile) {
  const std::string dir = test::ScratchDir();
  const std::string path = test::WriteFile(dir, "n.obj", "v nan 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\n");
  InputErrorMessage(path, [&] { Mesh::Load(path); });
}

TEST(MeshLoad, NanCoordinateInPlyIsAnInputErrorNamingTheFile) {
  const std::string dir = test::ScratchDir();
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n2 nan 0\n0 1 0\n3 0 1 2\n";
  const std::string path = test::WriteFile(dir, "n.ply", ply);
  InputErrorMessage(path, [&] { Mesh::Load(path); });
}

TEST(MeshLoad, NanCoordinateInBinaryPlyIsAnInputErrorNamingTheFile) {
  // A binary PLY carries the NaN bit pattern itself, with no text parsing in
  // between: the check after reading must catch it.
  const std::string dir = test::ScratchDir();
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const float coordinates[9] = {0.0f, 0.0f, 0.0f, 2.0f, std::nanf(""), 0.0f, 0.0f, 1.0f, 0.0f};
  ply.append(reinterpret_cast<const char*>(coordinates), sizeof coordinates);
  ply.push_back(3);
  const std::int32_t indices[3] = {0, 1, 2};
  ply.append(reinterpret_cast<const char*>(indices), sizeof indices);
  const std::string path = test::WriteFile(dir, "n.ply", ply);
  InputErrorMessage(path, [&] { Mesh::Load(path); });
}

TEST(MeshLoad, MissingFile) {
  const std::string path = test::ScratchDir() + "/nothere.ply";
  EXPECT_CONTAINS(InputErrorMessage(path, [&] { Mesh::Load(path); }), "not found");
}

TEST(MeshLoad, UnsupportedExtension) {
  // A perfectly good OBJ under a name no reader is chosen for.
  const std::string dir = test::ScratchDir();
  const std::string path = test::WriteFile(dir, "t.xyz", kObjTriangle);
  EXPECT_CONTAINS(InputErrorMessage(path, [&] { Mesh::Load(path); }), "unsupported");
}

TEST(MeshLoad, GarbageBytesInAPlyAreAnInputErrorNotACrash) {
  const std::string dir = test::ScratchDir();
  // Deterministic pseudo-random bytes (a 32-bit LCG).
  std::string noise;
  std::uint32_t state = 12345u;
  for (int n = 0; n < 4096; ++n) {
    state = state * 1664525u + 1013904223u;
    noise.push_back(static_cast<char>(state >> 24));
  }
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"noise.ply", noise},
      {"ply_then_noise.ply", "ply\n" + noise},
      {"truncated_body.ply", header + std::string("\x01\x02\x03", 3)},
      {"header_only.ply", header},
      {"empty.ply", ""},
  };
  for (const auto& [name, bytes] : cases) {
    SCOPED_TRACE(name);
    const std::string path = test::WriteFile(dir, name, bytes);
    InputErrorMessage(path, [&] { Mesh::Load(path); });
  }
}

TEST(MeshLoad, PlyHeaderWithAWordForACountIsAnInputError) {
  const std::string dir = test::ScratchDir();
  const std::string path =
      test::WriteFile(dir, "bad_header.ply", "ply\nformat ascii 1.0\nelement vertex three\nend_header\n");
  InputErrorMessage(path, [&] { Mesh::Load(path); });
}

TEST(MeshLoad, NonFiniteVertexBesideAGoodFaceIsAnInputError) {
  const std::string dir = test::ScratchDir();
  for (const std::string bad : {"v nan 0 0", "v 1e999 0 0", "v 0 -nan 0"}) {
    SCOPED_TRACE(bad);
    const std::string unused = test::WriteFile(dir, "u.obj", "v 0 0 0\nv 2 0 0\nv 0 1 0\n" + bad + "\nf 1 2 3\n");
    InputErrorMessage(unused, [&] { Mesh::Load(unused); });
    const std::string in_second_face =
        test::WriteFile(dir, "s.obj", "v 0 0 0\nv 2 0 0\nv 0 1 0\n" + bad + "\nf 1 2 3\nf 2 3 4\n");
    InputErrorMessage(in_second_face, [&] { Mesh::Load(in_second_face); });
  }
}

TEST(MeshLoad, NanCoordinateInAsciiStlIsAnInputError) {
  const std::string dir = test::ScratchDir();
  const std::string stl =
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex nan 0 0\nvertex 2 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nendsolid t\n";
  const std::string path = test::WriteFile(dir, "n.stl", stl);
  InputErrorMessage(path, [&] { Mesh::Load(path); });
}

TEST(MeshLoad, NanCoordinateInOffIsAnInputError) {
  const std::string dir = test::ScratchDir();
  const std::string path = test::WriteFile(dir, "n.off", "OFF\n3 1 0\nnan 0 0\n2 0 0\n0 1 0\n3 0 1 2\n");
  InputErrorMessage(path, [&] { Mesh::Load(path); });
}

TEST(MeshLoad, PlyWhoseFaceNamesAMissingVertexIsAnInputError) {
  const std::string dir = test::ScratchDir();
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n2 0 0\n0 1 0\n3 0 1 7\n";
  const std::string path = test::WriteFile(dir, "i.ply", ply);
  InputErrorMessage(path, [&] { Mesh::Load(path); });
}

// ---------------------------------------------------------------------------
// The check before OpenMesh reads a file (lib/src/scene/io/): a bad
// file is an InputError "PATH:LINE: what" ("PATH: what" where no line
// applies), at once.

// Writes `bytes` to dir/name, loads it and expects, within half a second, an
// InputError that starts "PATH:LINE: " (or "PATH: " for line 0) and contains
// `needle`.
void ExpectLoadFails(const std::string& dir, const std::string& name, const std::string& bytes, int line,
                     const std::string& needle) {
  SCOPED_TRACE(name + " (line " + std::to_string(line) + ")");
  const std::string path = test::WriteFile(dir, name, bytes);
  const std::string prefix = path + (line > 0 ? ":" + std::to_string(line) + ": " : ": ");
  const auto start = std::chrono::steady_clock::now();
  const std::string message = InputErrorMessage(prefix, [&] { Mesh::Load(path); });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 0.5) << message;
  EXPECT_CONTAINS(message, needle);
}

// `text` with the first `from` replaced by `to` (which must be there).
std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// An ASCII PLY header of 9 lines, so body line k is file line 9 + k.
std::string AsciiPlyHeader(int vertices, int faces) {
  return "ply\nformat ascii 1.0\nelement vertex " + std::to_string(vertices) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(faces) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
}

const char* const kAsciiPlyBody = "0 0 0\n2 0 0\n0 1 0\n3 0 1 2\n";

// Bytes of a binary PLY body, in either byte order.
struct Bytes {
  std::string data;
  bool big_endian = false;
  void Raw(const void* value, std::size_t size) {
    const auto* bytes = static_cast<const char*>(value);
    for (std::size_t i = 0; i < size; ++i) data.push_back(bytes[big_endian ? size - 1 - i : i]);
  }
  void Float(float value) { Raw(&value, 4); }
  void FloatBits(std::uint32_t bits) { Raw(&bits, 4); }
  void Double(double value) { Raw(&value, 8); }
  void Int(std::int32_t value) { Raw(&value, 4); }
  void U8(unsigned value) { data.push_back(static_cast<char>(value)); }
  void U16(std::uint16_t value) { Raw(&value, 2); }
  void U32(std::uint32_t value) { Raw(&value, 4); }
};

std::string BinaryPlyHeader(const char* format, int vertices, int faces) {
  return std::string("ply\nformat ") + format + " 1.0\nelement vertex " + std::to_string(vertices) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(faces) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
}

// The hand triangle's body, with y of vertex 1 given as raw float bits.
std::string HandTriangleBody(bool big_endian, std::uint32_t y1_bits, std::int32_t last_index = 2) {
  Bytes b;
  b.big_endian = big_endian;
  b.Float(0);
  b.Float(0);
  b.Float(0);
  b.Float(2);
  b.FloatBits(y1_bits);
  b.Float(0);
  b.Float(0);
  b.Float(1);
  b.Float(0);
  b.U8(3);
  b.Int(0);
  b.Int(1);
  b.Int(last_index);
  return b.data;
}

TEST(MeshValidate, PlyHeaderProblemsNameTheLine) {
  const std::string dir = test::ScratchDir();
  const std::string good = AsciiPlyHeader(3, 1) + kAsciiPlyBody;
  ExpectLoadFails(dir, "count_word.ply", Replaced(good, "vertex 3", "vertex three"), 3,
                  "element count 'three' is not a non-negative integer");
  ExpectLoadFails(dir, "count_negative.ply", Replaced(good, "vertex 3", "vertex -3"), 3,
                  "element count '-3' is not a non-negative integer");
  ExpectLoadFails(dir, "count_fraction.ply", Replaced(good, "face 1", "face 1.5"), 7,
                  "element count '1.5' is not a non-negative integer");
  ExpectLoadFails(dir, "count_33_bits.ply", Replaced(good, "vertex 3", "vertex 4294967296"), 3, "too large");
  ExpectLoadFails(dir, "count_overflow.ply", Replaced(good, "vertex 3", "vertex 99999999999999999999999"), 3,
                  "too large");
  ExpectLoadFails(dir, "no_ply.ply", Replaced(good, "ply\n", "plx\n"), 0, "not a PLY file (no 'ply' line)");
  ExpectLoadFails(dir, "no_format.ply", Replaced(good, "format ascii 1.0\n", ""), 0, "no 'format' line");
  ExpectLoadFails(dir, "format_name.ply", Replaced(good, "ascii 1.0", "text 1.0"), 2, "unknown PLY format 'text'");
  ExpectLoadFails(dir, "format_version.ply", Replaced(good, "ascii 1.0", "ascii 2.0"), 2,
                  "unsupported PLY version '2.0'");
  ExpectLoadFails(dir, "type.ply", Replaced(good, "float y", "float3 y"), 5, "unknown PLY property type 'float3'");
  ExpectLoadFails(dir, "list_type.ply", Replaced(good, "uchar int", "uchar integer"), 8,
                  "unknown PLY property type 'integer'");
  ExpectLoadFails(dir, "list_count_float.ply", Replaced(good, "uchar int", "float int"), 8,
                  "count type 'float' is not an integer type");
  ExpectLoadFails(dir, "malformed_element.ply", Replaced(good, "vertex 3", "vertex 3 4"), 3,
                  "malformed element line");
  ExpectLoadFails(dir, "unknown_line.ply", Replaced(good, "element face", "elemnt face"), 7,
                  "unknown PLY header line");
  ExpectLoadFails(dir, "no_end_header.ply", Replaced(AsciiPlyHeader(3, 1), "end_header\n", ""), 0,
                  "no 'end_header' line");
  // Without end_header the body is read as header lines.
  ExpectLoadFails(dir, "body_in_header.ply", Replaced(good, "end_header\n", ""), 9, "unknown PLY header line '0 0 0'");
  ExpectLoadFails(dir, "property_first.ply", "ply\nformat ascii 1.0\nproperty float x\nend_header\n", 3,
                  "property line before any element line");
  ExpectLoadFails(dir, "no_z.ply", Replaced(good, "property float z\n", "property float w\n"), 3,
                  "PLY vertex element has no 'z' property");
  ExpectLoadFails(dir, "no_face.ply",
                  "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                  "property float z\nend_header\n0 0 0\n2 0 0\n0 1 0\n",
                  0, "no 'face' element");
  ExpectLoadFails(dir, "face_no_list.ply", Replaced(good, "property list uchar int vertex_indices", "property int a"),
                  7, "face element has no list property");
  ExpectLoadFails(dir, "float_indices.ply", Replaced(good, "uchar int", "uchar float"), 7,
                  "face index type 'float' is not an integer type");
}

TEST(MeshValidate, PlyAsciiBodyProblemsNameTheLine) {
  const std::string dir = test::ScratchDir();
  const std::string header = AsciiPlyHeader(3, 1);
  // Body line 2 (file line 11) is the vertex "2 0 0", line 4 (13) the face.
  for (const std::string bad : {"nan", "-nan", "inf", "-inf", "1e999", "-1e999"}) {
    ExpectLoadFails(dir, "nan.ply", header + Replaced(kAsciiPlyBody, "2 0 0", "2 " + bad + " 0"), 11,
                    "vertex coordinate '" + bad + "' is not a finite number");
  }
  ExpectLoadFails(dir, "float_range.ply", header + Replaced(kAsciiPlyBody, "2 0 0", "2 1e39 0"), 11,
                  "vertex coordinate '1e39' does not fit in a 32-bit float");
  ExpectLoadFails(dir, "word.ply", header + Replaced(kAsciiPlyBody, "2 0 0", "2 abc 0"), 11,
                  "vertex coordinate 'abc' is not a number");
  ExpectLoadFails(dir, "comma.ply", header + Replaced(kAsciiPlyBody, "2 0 0", "2,5 0 0"), 11, "is not a number");
  ExpectLoadFails(dir, "few.ply", header + Replaced(kAsciiPlyBody, "2 0 0", "2 0"), 11, "too few values");
  ExpectLoadFails(dir, "many.ply", header + Replaced(kAsciiPlyBody, "2 0 0", "2 0 0 4"), 11, "more values");
  ExpectLoadFails(dir, "two_corners.ply", header + Replaced(kAsciiPlyBody, "3 0 1 2", "2 0 1"), 13,
                  "face has 2 vertices (need at least 3)");
  ExpectLoadFails(dir, "negative_index.ply", header + Replaced(kAsciiPlyBody, "3 0 1 2", "3 0 1 -1"), 13,
                  "face index -1 is out of range (3 vertices)");
  ExpectLoadFails(dir, "fraction_index.ply", header + Replaced(kAsciiPlyBody, "3 0 1 2", "3 0 1 1.5"), 13,
                  "face index '1.5' is not an integer");
  ExpectLoadFails(dir, "short_face.ply", header + Replaced(kAsciiPlyBody, "3 0 1 2", "4 0 1 2"), 13,
                  "too few values");
  ExpectLoadFails(dir, "count_word.ply", header + Replaced(kAsciiPlyBody, "3 0 1 2", "three 0 1 2"), 13,
                  "face vertex count 'three' is not an integer");

  // The cube's 8 corners, then a face naming vertex 17: body line 9, file line 18.
  const std::string corners = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n";
  ExpectLoadFails(dir, "index.ply", AsciiPlyHeader(8, 1) + corners + "3 0 1 17\n", 18,
                  "face index 17 is out of range (8 vertices)");
  ExpectLoadFails(dir, "truncated.ply", AsciiPlyHeader(8, 12) + corners + "3 0 1 2\n", 0,
                  "truncated (header promises 8 vertices and 12 faces)");
  ExpectLoadFails(dir, "truncated_vertices.ply", AsciiPlyHeader(8, 12) + "0 0 0\n", 0, "truncated");
  // A count OpenMesh would try to allocate for, against a 3-line body.
  ExpectLoadFails(dir, "huge_count.ply", AsciiPlyHeader(2000000000, 1) + "0 0 0\n2 0 0\n0 1 0\n", 0,
                  "truncated (header promises 2000000000 vertices and 1 face)");
  ExpectLoadFails(dir, "header_only.ply", header, 0, "truncated (header promises 3 vertices and 1 face)");

  // Other properties are checked by their type: a number, finite; an integer.
  const std::string coloured =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty uchar red\nelement face 1\nproperty list uchar int vertex_indices\n"
      "end_header\n0 0 0 0.5 255\n2 0 0 1 0\n0 1 0 1 0\n3 0 1 2\n";
  ExpectLoadFails(dir, "normal.ply", Replaced(coloured, "0.5 255", "nan 255"), 12,
                  "vertex property 'nx' value 'nan' is not a finite number");
  ExpectLoadFails(dir, "red.ply", Replaced(coloured, "0.5 255", "0.5 2.5"), 12,
                  "vertex property 'red' value '2.5' is not an integer");
}

TEST(MeshValidate, BinaryPlyProblems) {
  const std::string dir = test::ScratchDir();
  const std::uint32_t zero = 0u;  // 0.0f
  const std::uint32_t nan = 0x7fc00000u;
  const std::uint32_t inf = 0x7f800000u;
  const std::string le = BinaryPlyHeader("binary_little_endian", 3, 1);
  ExpectLoadFails(dir, "nan.ply", le + HandTriangleBody(false, nan), 0,
                  "vertex 1 has a non-finite coordinate (y = nan)");
  ExpectLoadFails(dir, "inf.ply", le + HandTriangleBody(false, inf), 0,
                  "vertex 1 has a non-finite coordinate (y = inf)");
  // NaN written big-endian reads as a tiny finite number little-endian, so
  // only a check that honours the byte order catches it.
  ExpectLoadFails(dir, "nan_be.ply", BinaryPlyHeader("binary_big_endian", 3, 1) + HandTriangleBody(true, nan), 0,
                  "vertex 1 has a non-finite coordinate (y = nan)");
  ExpectLoadFails(dir, "index.ply", le + HandTriangleBody(false, zero, 7), 0,
                  "face 0: face index 7 is out of range (3 vertices)");
  ExpectLoadFails(dir, "negative_index.ply", le + HandTriangleBody(false, zero, -1), 0,
                  "face index -1 is out of range");
  {
    std::string body = HandTriangleBody(false, zero);
    body[36] = 2;  // the face's count byte, after 9 floats
    ExpectLoadFails(dir, "two_corners.ply", le + body, 0, "face 0 has 2 vertices (need at least 3)");
  }
  // 8 vertices × 12 bytes + 12 faces × 13 bytes at the least; 10 are there.
  ExpectLoadFails(dir, "truncated.ply", BinaryPlyHeader("binary_little_endian", 8, 12) + std::string(10, '\0'), 0,
                  "truncated (header promises 8 vertices and 12 faces)");
  ExpectLoadFails(dir, "huge_count.ply",
                  BinaryPlyHeader("binary_little_endian", 2000000000, 1) + HandTriangleBody(false, zero), 0,
                  "truncated (header promises 2000000000 vertices and 1 face)");
  // Large enough for the minimum, but a face lists more corners than remain.
  {
    std::string body = HandTriangleBody(false, zero);
    body[36] = 100;
    ExpectLoadFails(dir, "long_face.ply", le + body, 0, "truncated");
  }
  // Double coordinates, big-endian: inf in z of vertex 2.
  {
    const std::string header =
        "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
        "property double z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    Bytes b;
    b.big_endian = true;
    for (const double v : {0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 1.0, double(INFINITY)}) b.Double(v);
    b.U8(3);
    b.Int(0);
    b.Int(1);
    b.Int(2);
    ExpectLoadFails(dir, "double_inf.ply", header + b.data, 0, "vertex 2 has a non-finite coordinate (z = inf)");
  }
}

TEST(MeshValidate, ValidPlysStillLoad) {
  const std::string dir = test::ScratchDir();
  // ASCII with blank lines, comments, CRLF line ends and extra properties.
  const std::string ascii =
      "ply\r\nformat ascii 1.0\r\ncomment made by hand\r\nelement vertex 4\r\nproperty float x\r\n"
      "property float y\r\nproperty float z\r\nproperty float nx\r\nproperty uchar red\r\n"
      "element face 2\r\nproperty list uchar int vertex_indices\r\nproperty uchar flags\r\nend_header\r\n"
      "0 0 0 0.5 255\r\n\r\n2 0 0 1 0\r\n2 3 0 1e-50 0\r\n0 3 0 -1 0\r\n3 0 1 2 7\r\n3 0 2 3 7\r\n";
  const Mesh a = Mesh::Load(test::WriteFile(dir, "a.ply", ascii));
  EXPECT_EQ(a.FaceCount(), 2u);
  EXPECT_NEAR(a.FaceAreas()[0] + a.FaceAreas()[1], 6.0, 1e-12);

  // A quad in ASCII is triangulated.
  const Mesh q = Mesh::Load(
      test::WriteFile(dir, "q.ply", AsciiPlyHeader(4, 1) + "0 0 0\n2 0 0\n2 3 0\n0 3 0\n4 0 1 2 3\n"));
  EXPECT_EQ(q.FaceCount(), 2u);

  // Binary little endian, by hand: the hand triangle.
  ExpectTheHandTriangle(Mesh::Load(test::WriteFile(
      dir, "le.ply", BinaryPlyHeader("binary_little_endian", 3, 1) + HandTriangleBody(false, 0u))));

  // Binary big endian with y of vertex 1 = 0x3f80807f (1.0039…): read
  // little-endian, those bytes are a NaN, so a check that ignored the byte
  // order would refuse this good file.
  const Mesh be = Mesh::Load(test::WriteFile(
      dir, "be.ply", BinaryPlyHeader("binary_big_endian", 3, 1) + HandTriangleBody(true, 0x3f80807fu)));
  ASSERT_EQ(be.FaceCount(), 1u);
  float y1 = 0.0f;
  const std::uint32_t bits = 0x3f80807fu;
  std::memcpy(&y1, &bits, 4);
  EXPECT_EQ(be.Vertices()[1], glm::vec3(2.0f, y1, 0.0f));

  // Binary with double coordinates, colours and a uint index list.
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
      "property double z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nelement face 1\n"
      "property list uint8 uint32 vertex_indices\nend_header\n";
  Bytes b;
  for (const glm::dvec3 p : {glm::dvec3(0, 0, 0), glm::dvec3(2, 0, 0), glm::dvec3(0, 1, 0)}) {
    b.Double(p.x);
    b.Double(p.y);
    b.Double(p.z);
    for (const unsigned colour : {10u, 20u, 30u}) b.U8(colour);
  }
  b.U8(3);
  for (const std::uint32_t index : {0u, 1u, 2u}) b.U32(index);
  ExpectTheHandTriangle(Mesh::Load(test::WriteFile(dir, "double.ply", header + b.data)));
}

TEST(MeshValidate, ObjProblemsNameTheLine) {
  const std::string dir = test::ScratchDir();
  const std::string good = "# a triangle\nv 0 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\n";
  ExpectLoadFails(dir, "nan.obj", Replaced(good, "v 2 0 0", "v nan 0 0"), 3,
                  "vertex coordinate 'nan' is not a finite number");
  ExpectLoadFails(dir, "huge.obj", Replaced(good, "v 2 0 0", "v 1e999 0 0"), 3,
                  "vertex coordinate '1e999' is not a finite number");
  ExpectLoadFails(dir, "float_range.obj", Replaced(good, "v 2 0 0", "v 2 -4e38 0"), 3,
                  "vertex coordinate '-4e38' does not fit in a 32-bit float");
  ExpectLoadFails(dir, "word.obj", Replaced(good, "v 2 0 0", "v 2 x 0"), 3, "vertex coordinate 'x' is not a number");
  ExpectLoadFails(dir, "two.obj", Replaced(good, "v 2 0 0", "v 2 0"), 3, "vertex has 2 coordinates (need at least 3)");
  ExpectLoadFails(dir, "colour.obj", Replaced(good, "v 2 0 0", "v 2 0 0 1 nan 1"), 3,
                  "vertex value 'nan' is not a finite number");
  ExpectLoadFails(dir, "face_two.obj", Replaced(good, "f 1 2 3", "f 1 2"), 5, "face has 2 vertices (need at least 3)");
  ExpectLoadFails(dir, "face_zero.obj", Replaced(good, "f 1 2 3", "f 1 2 0"), 5, "face index 0 is not valid");
  ExpectLoadFails(dir, "face_range.obj", Replaced(good, "f 1 2 3", "f 1 2 17"), 5,
                  "face index 17 is out of range (3 vertices so far)");
  ExpectLoadFails(dir, "face_negative.obj", Replaced(good, "f 1 2 3", "f -1 -2 -4"), 5,
                  "face index -4 is out of range (3 vertices so far)");
  // A face may only name the vertices above it.
  ExpectLoadFails(dir, "face_forward.obj", Replaced(good, "f 1 2 3", "f 1 2 4\nv 0 0 1"), 5,
                  "face index 4 is out of range (3 vertices so far)");
  ExpectLoadFails(dir, "face_word.obj", Replaced(good, "f 1 2 3", "f 1 2/1 x/1"), 5,
                  "face vertex 'x/1' does not start with an integer index");
  ExpectLoadFails(dir, "face_slash.obj", Replaced(good, "f 1 2 3", "f 1 2 /3"), 5,
                  "face vertex '/3' does not start with an integer index");
  // OpenMesh does not join continued lines: it would drop this vertex.
  ExpectLoadFails(dir, "continued.obj", Replaced(good, "v 2 0 0", "v 2 0 \\\n 0"), 3,
                  "line continuation with '\\' is not supported");
}

TEST(MeshValidate, ValidObjStillLoads) {
  // Texture and normal references, a w coordinate, relative indices, tabs
  // and trailing comments. Normals ('vn') are not checked: Mesh ignores them.
  const std::string dir = test::ScratchDir();
  const std::string obj =
      "o thing\nv 0 0 0 1\nv\t2 0 0 # a comment\nv 2 3 0\nv 0 3 0\nvt 0 0\nvn 0 0 1\n"
      "vn nan 0 0\ng side\ns off\nf 1/1/1 2/1/1 3/1/1\nf -4//1 -2//1 -1//1 # a comment\n";
  const Mesh mesh = Mesh::Load(test::WriteFile(dir, "ok.obj", obj));
  EXPECT_EQ(mesh.VertexCount(), 4u);
  EXPECT_EQ(mesh.FaceCount(), 2u);
  EXPECT_NEAR(mesh.FaceAreas()[0] + mesh.FaceAreas()[1], 6.0, 1e-12);
}

TEST(MeshValidate, NumbersFollowTheTextGrammar) {
  // docs/scenes.md, "Numbers in text files and arguments": decimal, a sign
  // '+' or '-' allowed; hexadecimal, inf and nan are not numbers.
  const std::string dir = test::ScratchDir();
  ExpectTheHandTriangle(
      Mesh::Load(test::WriteFile(dir, "signs.obj", "v +0 -0. 0e0\nv +2.0 .0 0\nv 0 +1E0 -0\nf 1 2 3\n")));
  const std::string good = "v 0 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\n";
  ExpectLoadFails(dir, "hex.obj", Replaced(good, "v 2 0 0", "v 0x10 0 0"), 2,
                  "vertex coordinate '0x10' is not a number");
  ExpectLoadFails(dir, "inf.obj", Replaced(good, "v 2 0 0", "v 2 Infinity 0"), 2,
                  "vertex coordinate 'Infinity' is not a finite number");
  ExpectLoadFails(dir, "hex_count.off", "OFF\n0x3 1 0\n0 0 0\n2 0 0\n0 1 0\n3 0 1 2\n", 2,
                  "vertex count '0x3' is not a non-negative integer");
}

TEST(MeshValidate, OffProblemsNameTheLine) {
  const std::string dir = test::ScratchDir();
  const std::string good = "OFF\n3 1 0\n0 0 0\n2 0 0\n0 1 0\n3 0 1 2\n";
  ExpectLoadFails(dir, "nan.off", Replaced(good, "2 0 0", "2 nan 0"), 4,
                  "vertex coordinate 'nan' is not a finite number");
  ExpectLoadFails(dir, "huge.off", Replaced(good, "2 0 0", "2 0 1e999"), 4,
                  "vertex coordinate '1e999' is not a finite number");
  ExpectLoadFails(dir, "two.off", Replaced(good, "2 0 0", "2 0"), 4, "vertex has 2 coordinates (need at least 3)");
  ExpectLoadFails(dir, "count_word.off", Replaced(good, "3 1 0", "three 1 0"), 2,
                  "vertex count 'three' is not a non-negative integer");
  ExpectLoadFails(dir, "count_negative.off", Replaced(good, "3 1 0", "3 -1 0"), 2,
                  "face count '-1' is not a non-negative integer");
  ExpectLoadFails(dir, "count_huge.off", Replaced(good, "3 1 0", "3 99999999999 0"), 2, "too large");
  ExpectLoadFails(dir, "count_two.off", Replaced(good, "3 1 0", "3 1"), 2, "must hold 3 integers");
  ExpectLoadFails(dir, "count_comment.off", Replaced(good, "3 1 0", "3 1 0 # edges"), 2, "must hold 3 integers");
  ExpectLoadFails(dir, "counts_on_off_line.off", "OFF 3 1 0\n0 0 0\n2 0 0\n0 1 0\n3 0 1 2\n", 1,
                  "counts on the 'OFF' line are not supported");
  ExpectLoadFails(dir, "truncated.off", "OFF\n8 12 0\n0 0 0\n1 0 0\n", 0,
                  "truncated (header promises 8 vertices and 12 faces)");
  ExpectLoadFails(dir, "huge_count.off", "OFF\n2000000000 1 0\n0 0 0\n", 0, "truncated");
  ExpectLoadFails(dir, "no_counts.off", "OFF\n", 0, "truncated");
  ExpectLoadFails(dir, "face_range.off", Replaced(good, "3 0 1 2", "3 0 1 17"), 6,
                  "face index 17 is out of range (3 vertices)");
  ExpectLoadFails(dir, "face_two.off", Replaced(good, "3 0 1 2", "2 0 1"), 6, "face has 2 vertices (need at least 3)");
  ExpectLoadFails(dir, "face_short.off", Replaced(good, "3 0 1 2", "4 0 1 2"), 6,
                  "face promises 4 vertices but lists 3");
  ExpectLoadFails(dir, "face_word.off", Replaced(good, "3 0 1 2", "3 0 a 2"), 6, "face index 'a' is not an integer");
  ExpectLoadFails(dir, "not_off.off", Replaced(good, "OFF", "PFF"), 1, "not an OFF file");
  ExpectLoadFails(dir, "comment_first.off", "# by hand\n" + good, 1, "not an OFF file");
  ExpectLoadFails(dir, "comment_inside.off", Replaced(good, "2 0 0\n", "2 0 0\n# next\n"), 5,
                  "comment lines are not supported");
  ExpectLoadFails(dir, "binary.off", "OFF BINARY\n" + std::string(40, '\0'), 1, "binary OFF is not supported");
  ExpectLoadFails(dir, "empty.off", "", 0, "not an OFF file");
}

TEST(MeshValidate, ValidOffStillLoads) {
  const std::string dir = test::ScratchDir();
  // CRLF, blank lines, a trailing comment, face colours.
  ExpectTheHandTriangle(Mesh::Load(test::WriteFile(
      dir, "a.off", "OFF # by hand\r\n3 1 0\r\n0 0 0\r\n\r\n2 0 0 # b\r\n0 1 0\r\n3 0 1 2 255 0 0\r\n")));
  // Vertex colours (COFF) and a quad.
  const Mesh quad = Mesh::Load(
      test::WriteFile(dir, "c.off", "COFF\n4 1 0\n0 0 0 255 0 0 255\n2 0 0 0 255 0 255\n2 3 0 0 0 255 255\n"
                                    "0 3 0 9 9 9 255\n4 0 1 2 3\n"));
  EXPECT_EQ(quad.FaceCount(), 2u);
}

// A binary STL: the 80-byte header, the count, 50 bytes a triangle.
std::string BinaryStl(const std::string& header80, std::uint32_t count, const std::vector<std::array<float, 12>>& tris) {
  Bytes b;
  b.data = header80;
  b.data.resize(80, ' ');
  b.U32(count);
  for (const auto& t : tris) {
    for (const float f : t) b.Float(f);
    b.U16(0);
  }
  return b.data;
}

const std::array<float, 12> kStlHandTriangle = {0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 1, 0};

TEST(MeshValidate, StlProblems) {
  const std::string dir = test::ScratchDir();
  const std::string ascii =
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 2 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nendsolid t\n";
  ExpectLoadFails(dir, "nan.stl", Replaced(ascii, "vertex 2 0 0", "vertex 2 nan 0"), 5,
                  "vertex coordinate 'nan' is not a finite number");
  ExpectLoadFails(dir, "inf.stl", Replaced(ascii, "vertex 2 0 0", "vertex 2 0 -inf"), 5,
                  "vertex coordinate '-inf' is not a finite number");
  ExpectLoadFails(dir, "float_range.stl", Replaced(ascii, "vertex 2 0 0", "vertex 1e39 0 0"), 5,
                  "does not fit in a 32-bit float");
  ExpectLoadFails(dir, "word.stl", Replaced(ascii, "vertex 2 0 0", "vertex 2 o 0"), 5, "is not a number");
  ExpectLoadFails(dir, "two.stl", Replaced(ascii, "vertex 2 0 0", "vertex 2 0"), 5, "vertex line has 2 coordinates");
  ExpectLoadFails(dir, "four.stl", Replaced(ascii, "vertex 2 0 0", "vertex 2 0 0 1"), 5,
                  "vertex line has more than 3 coordinates");

  const std::array<float, 12> nan_corner = {0, 0, 1, 0, 0, 0, 2, NAN, 0, 0, 1, 0};
  const std::array<float, 12> inf_corner = {0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 1, INFINITY};
  ExpectLoadFails(dir, "bin_nan.stl", BinaryStl("bin", 2, {kStlHandTriangle, nan_corner}), 0,
                  "triangle 1 has a non-finite vertex coordinate (nan)");
  ExpectLoadFails(dir, "bin_inf.stl", BinaryStl("bin", 1, {inf_corner}), 0,
                  "triangle 0 has a non-finite vertex coordinate (inf)");
  ExpectLoadFails(dir, "bin_truncated.stl", BinaryStl("bin", 2, {kStlHandTriangle}), 0,
                  "truncated (header promises 2 triangles");
  ExpectLoadFails(dir, "bin_huge_count.stl", BinaryStl("bin", 0xffffffffu, {kStlHandTriangle}), 0, "truncated");
  ExpectLoadFails(dir, "bin_extra.stl", BinaryStl("bin", 1, {kStlHandTriangle}) + "xyz", 0,
                  "take exactly 134");
  ExpectLoadFails(dir, "bin_short.stl", "bin", 0, "truncated (shorter than the 84-byte header");
  ExpectLoadFails(dir, "empty.stl", "", 0, "truncated");
}

TEST(MeshValidate, ValidStlStillLoads) {
  const std::string dir = test::ScratchDir();
  ExpectTheHandTriangle(Mesh::Load(test::WriteFile(dir, "b.stl", BinaryStl("binary", 1, {kStlHandTriangle}))));
  // A binary STL whose header starts "solid", as some exporters write it,
  // and whose normal is NaN (only the corners are checked).
  const std::array<float, 12> second = {NAN, NAN, NAN, 0, 0, 0, 0, 1, 0, -2, 0, 0};
  const Mesh mesh =
      Mesh::Load(test::WriteFile(dir, "s.stl", BinaryStl("solid exported", 2, {kStlHandTriangle, second})));
  EXPECT_EQ(mesh.FaceCount(), 2u);
  // ASCII with upper case keywords and CRLF.
  ExpectTheHandTriangle(Mesh::Load(test::WriteFile(
      dir, "a.stl",
      "SOLID t\r\n  FACET NORMAL 0 0 1\r\n    OUTER LOOP\r\n      VERTEX 0 0 0\r\n      VERTEX 2 0 0\r\n"
      "      VERTEX 0 1 0\r\n    ENDLOOP\r\n  ENDFACET\r\nENDSOLID t\r\n")));
}

TEST(MeshWritePly, RoundTripKeepsVerticesAndTriangles) {
  std::vector<glm::vec3> v;
  std::vector<glm::uvec3> t;
  test::AddBox(v, t, {0.1f, -0.7f, 0.0f}, {1.3f, 2.25f, 0.9f});
  test::AddQuad(v, t, {-3.0f, -3.0f, 0.0f}, {3.0f, -3.0f, 0.0f}, {3.0f, 3.0f, 0.0f}, {-3.0f, 3.0f, 0.0f});
  const std::vector<glm::vec3> vertices = v;
  const std::vector<glm::uvec3> triangles = t;
  const Mesh original = Mesh::FromTriangles(v, t, "box");
  ASSERT_EQ(original.FaceCount(), 14u);  // 6 sides × 2 + the floor's 2

  const std::string path = test::ScratchDir() + "/round.ply";
  original.WritePly(path);
  const Mesh loaded = Mesh::Load(path);
  ASSERT_EQ(loaded.VertexCount(), vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) EXPECT_EQ(loaded.Vertices()[i], vertices[i]) << "vertex " << i;
  ASSERT_EQ(loaded.FaceCount(), triangles.size());
  for (std::size_t k = 0; k < triangles.size(); ++k) {
    // The same corners in the same cyclic order (the winding is the front).
    const glm::uvec3 a = triangles[k], b = loaded.Triangles()[k];
    const bool same_cycle = b == a || b == glm::uvec3(a.y, a.z, a.x) || b == glm::uvec3(a.z, a.x, a.y);
    EXPECT_TRUE(same_cycle) << "face " << k;
    EXPECT_NEAR(loaded.FaceAreas()[k], original.FaceAreas()[k], 1e-12) << "face " << k;
    EXPECT_NEAR(glm::length(loaded.FaceNormals()[k] - original.FaceNormals()[k]), 0.0, 1e-12) << "face " << k;
  }
}

TEST(MeshWritePly, UnwritablePathIsARuntimeFailure) {
  const Mesh mesh = Mesh::FromTriangles({{0, 0, 0}, {2, 0, 0}, {0, 1, 0}}, {{0, 1, 2}});
  const std::string path = test::ScratchDir() + "/no/such/folder/m.ply";
  EXPECT_THROW(mesh.WritePly(path), RuntimeFailure);
}

TEST(MeshFromTriangles, SameValuesAsTheHandTriangle) {
  ExpectTheHandTriangle(Mesh::FromTriangles({{0, 0, 0}, {2, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}));
}

TEST(MeshFromTriangles, AreaThresholdIsOneSquareMicrometre) {
  // Legs of 1e-7 m: area 5e-15 m² < 1e-12, dropped. Legs of 1e-5 m: area
  // 5e-11 m² > 1e-12, kept. A repeated corner has area 0, dropped.
  std::vector<glm::vec3> v = {{0, 0, 0}, {1e-7f, 0, 0}, {0, 1e-7f, 0}, {1e-5f, 0, 0}, {0, 1e-5f, 0}};
  const Mesh mesh = Mesh::FromTriangles(v, {{0, 1, 2}, {0, 3, 4}, {0, 0, 3}});
  ASSERT_EQ(mesh.FaceCount(), 1u);
  EXPECT_EQ(mesh.DroppedFaceCount(), 2u);
  EXPECT_EQ(mesh.Triangles()[0], glm::uvec3(0, 3, 4));
  EXPECT_NEAR(mesh.FaceAreas()[0], 0.5 * double(1e-5f) * double(1e-5f), 1e-20);
}

TEST(MeshFromTriangles, AllDegenerateIsNoFaces) {
  EXPECT_CONTAINS(InputErrorMessage("src", [] { Mesh::FromTriangles({{0, 0, 0}, {1, 0, 0}}, {{0, 1, 1}}, "src"); }),
                  "no faces");
}

TEST(MeshFromTriangles, NonFiniteCoordinateOrBadIndexNamesTheSource) {
  InputErrorMessage("src", [] { Mesh::FromTriangles({{0, 0, 0}, {2, 0, 0}, {0, INFINITY, 0}}, {{0, 1, 2}}, "src"); });
  InputErrorMessage("src", [] { Mesh::FromTriangles({{0, 0, 0}, {2, 0, 0}, {0, NAN, 0}}, {{0, 1, 2}}, "src"); });
  InputErrorMessage("src", [] { Mesh::FromTriangles({{0, 0, 0}, {2, 0, 0}, {0, 1, 0}}, {{0, 1, 3}}, "src"); });
}

TEST(MeshFromTriangles, BoundsCoverEveryVertex) {
  const Mesh mesh = Mesh::FromTriangles({{-1, 4, 0.5f}, {3, -2, 0}, {0, 0, 7}, {-5, 9, -1}}, {{0, 1, 2}});
  EXPECT_EQ(mesh.BoundsMin(), glm::dvec3(-5, -2, -1));
  EXPECT_EQ(mesh.BoundsMax(), glm::dvec3(3, 9, 7));
}

}  // namespace
}  // namespace gf
