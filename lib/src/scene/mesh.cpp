// OpenMesh 9 headers trip -Wmaybe-uninitialized inside std::vector when
// inlined here; the warning is in their code, not ours.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "guidefield/scene/mesh.h"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <sstream>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <glm/geometric.hpp>

#include "guidefield/core/error.h"
#include "guidefield/core/units.h"
#include "internal/files.h"
#include "internal/openmesh_quiet.h"
#include "scene/io/mesh_scan.h"

namespace gf {
namespace {

// Below this area (m²) a face has no reliable normal; such faces are the
// slivers a Poisson reconstruction or decimation leaves behind.
constexpr double kMinFaceAreaM2 = 1e-12;

}  // namespace

Mesh Mesh::FromTriangles(std::vector<glm::vec3> vertices, std::vector<glm::uvec3> triangles,
                         const std::string& source) {
  Mesh mesh;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    if (!PointWithinCoordinateLimit(vertices[i])) {
      throw InputError(source + ": vertex " + std::to_string(i) +
                       " has a non-finite coordinate or one beyond 1e6 m (the coordinate limit)");
    }
  }
  mesh.triangles_.reserve(triangles.size());
  mesh.centres_.reserve(triangles.size());
  mesh.normals_.reserve(triangles.size());
  mesh.areas_.reserve(triangles.size());
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const glm::uvec3 t = triangles[f];
    if (t.x >= vertices.size() || t.y >= vertices.size() || t.z >= vertices.size()) {
      throw InputError(source + ": face " + std::to_string(f) + " refers to a vertex that does not exist");
    }
    const glm::dvec3 a(vertices[t.x]), b(vertices[t.y]), c(vertices[t.z]);
    const glm::dvec3 cross = glm::cross(b - a, c - a);
    const double twice_area = glm::length(cross);
    if (!(0.5 * twice_area > kMinFaceAreaM2)) {
      ++mesh.dropped_faces_;
      continue;
    }
    mesh.triangles_.push_back(t);
    mesh.centres_.push_back((a + b + c) / 3.0);
    mesh.normals_.push_back(cross / twice_area);
    mesh.areas_.push_back(0.5 * twice_area);
  }
  if (mesh.triangles_.empty()) {
    throw InputError(source + ": no faces" +
                     (mesh.dropped_faces_ ? " (all " + std::to_string(mesh.dropped_faces_) +
                                                " have zero area)"
                                          : std::string()));
  }
  mesh.bounds_min_ = glm::dvec3(vertices[mesh.triangles_[0].x]);
  mesh.bounds_max_ = mesh.bounds_min_;
  for (const glm::vec3& v : vertices) {
    mesh.bounds_min_ = glm::min(mesh.bounds_min_, glm::dvec3(v));
    mesh.bounds_max_ = glm::max(mesh.bounds_max_, glm::dvec3(v));
  }
  mesh.vertices_ = std::move(vertices);
  return mesh;
}

Mesh Mesh::Load(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path + ": mesh file not found");
  const std::string ext = fs::path(path).extension().string();
  if (ext != ".ply" && ext != ".obj" && ext != ".off" && ext != ".stl" && ext != ".PLY" &&
      ext != ".OBJ" && ext != ".OFF" && ext != ".STL") {
    throw InputError(path + ": unsupported mesh format '" + ext + "' (use .ply, .obj, .off or .stl)");
  }
  detail::ValidateMeshFile(path);
  using OMesh = OpenMesh::TriMesh_ArrayKernelT<>;
  OMesh om;
  OpenMesh::IO::Options options;
  // OpenMesh prints its own complaints; we report one line ourselves.
  const QuietOpenMesh quiet;
  if (!OpenMesh::IO::read_mesh(om, path, options)) {
    throw InputError(path + ": cannot read mesh (malformed or truncated file)");
  }
  std::vector<glm::vec3> vertices;
  vertices.reserve(om.n_vertices());
  for (const auto vh : om.vertices()) {
    const auto p = om.point(vh);
    vertices.emplace_back(p[0], p[1], p[2]);
  }
  std::vector<glm::uvec3> triangles;
  triangles.reserve(om.n_faces());
  for (const auto fh : om.faces()) {
    glm::uvec3 t(0u);
    int corner = 0;
    for (const auto vh : om.fv_ccw_range(fh)) {
      if (corner < 3) t[corner] = static_cast<unsigned>(vh.idx());
      ++corner;
    }
    if (corner == 3) triangles.push_back(t);
  }
  if (triangles.empty()) throw InputError(path + ": no faces");
  return FromTriangles(std::move(vertices), std::move(triangles), path);
}

void Mesh::WritePly(const std::string& path) const {
  std::ostringstream out;
  out << "ply\nformat binary_little_endian 1.0\ncomment guidefield\n"
      << "element vertex " << vertices_.size() << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "element face " << triangles_.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  static_assert(sizeof(float) == 4, "PLY float is 4 bytes");
  static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the bytes are written as they lie in memory");
  for (const glm::vec3& v : vertices_) {
    out.write(reinterpret_cast<const char*>(&v.x), 4);
    out.write(reinterpret_cast<const char*>(&v.y), 4);
    out.write(reinterpret_cast<const char*>(&v.z), 4);
  }
  for (const glm::uvec3& t : triangles_) {
    const unsigned char n = 3;
    out.write(reinterpret_cast<const char*>(&n), 1);
    for (int c = 0; c < 3; ++c) {
      const std::int32_t index = static_cast<std::int32_t>(t[c]);
      out.write(reinterpret_cast<const char*>(&index), 4);
    }
  }
  WriteFileAtomically(path, out.str());
}

}  // namespace gf
