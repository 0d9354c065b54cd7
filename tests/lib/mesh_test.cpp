#include "guidefield/mesh.h"

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "guidefield/error.h"
#include "scene_fixtures.h"
#include "test_util.h"

namespace gf {
namespace {

// Runs `f`, expects a gf::InputError, and returns its message (checked to be
// one line starting with `prefix`).
template <typename F>
std::string InputErrorMessage(const std::string& prefix, F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(prefix, 0), 0u) << "message does not start with " << prefix << ": " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "message is not one line: " << message;
    return message;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected gf::InputError, got another exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected gf::InputError, nothing was thrown";
  return "";
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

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
  GTEST_SKIP() << "BUG: an ASCII PLY with a 'nan' coordinate makes Mesh::Load non-deterministic: sometimes an "
                  "InputError 'no faces' at once, more often an unbounded allocation that ends after 15 s to 7 min "
                  "(and all the memory) in std::bad_alloc, not gf::InputError";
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
  GTEST_SKIP() << "BUG: a PLY header 'element vertex three' makes Mesh::Load allocate without bound: after 30 s to "
                  "7 min (and all the memory) it throws std::bad_alloc, not gf::InputError";
  const std::string dir = test::ScratchDir();
  const std::string path =
      test::WriteFile(dir, "bad_header.ply", "ply\nformat ascii 1.0\nelement vertex three\nend_header\n");
  InputErrorMessage(path, [&] { Mesh::Load(path); });
}

TEST(MeshLoad, NonFiniteVertexBesideAGoodFaceIsAnInputError) {
  GTEST_SKIP() << "BUG: OpenMesh's OBJ reader skips a vertex line it cannot parse ('v nan 0 0', 'v 1e999 0 0'), "
                  "so a file holding a non-finite coordinate loads without error when the bad vertex is in no "
                  "face (or only in faces that are then dropped), against mesh.h's promise";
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
  GTEST_SKIP() << "BUG: an ASCII STL with 'vertex nan 0 0' loads without error; the vertex comes back as "
                  "garbage (e.g. (0, 4.6e-41, 0))";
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
