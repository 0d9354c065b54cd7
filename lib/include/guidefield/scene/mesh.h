// guidefield — a triangle mesh with the per-face data the quality metrics use.
//
// The mesh is immutable once built. Faces keep the winding of the input:
// counter-clockwise seen from the front, so the unit normal is
// normalize((b − a) × (c − a)). Zero-area faces are dropped when the mesh is
// built (they have no normal, and no ray can hit them), and counted.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace gf {

class Mesh {
 public:
  // Builds a mesh from vertices (metres) and triangles (indices into
  // `vertices`). Throws InputError naming `source` if an index is out of range
  // or a coordinate is not finite. Faces whose area is below 1e-12 m² are
  // dropped; DroppedFaceCount() says how many.
  static Mesh FromTriangles(std::vector<glm::vec3> vertices,
                            std::vector<glm::uvec3> triangles,
                            const std::string& source = "mesh");

  // Reads PLY, OBJ, OFF or STL through OpenMesh (polygons are triangulated).
  // Throws InputError naming the file if it is missing, unreadable, has no
  // faces left, or holds a non-finite coordinate.
  static Mesh Load(const std::string& path);

  // Writes a binary little-endian PLY. Throws RuntimeFailure if it cannot.
  void WritePly(const std::string& path) const;

  std::size_t FaceCount() const { return triangles_.size(); }
  std::size_t VertexCount() const { return vertices_.size(); }
  std::size_t DroppedFaceCount() const { return dropped_faces_; }

  const std::vector<glm::vec3>& Vertices() const { return vertices_; }
  const std::vector<glm::uvec3>& Triangles() const { return triangles_; }
  // Centroid of face k, metres.
  const std::vector<glm::dvec3>& FaceCentres() const { return centres_; }
  // Unit normal of face k (front side, from the winding).
  const std::vector<glm::dvec3>& FaceNormals() const { return normals_; }
  // Area of face k, square metres.
  const std::vector<double>& FaceAreas() const { return areas_; }

  // Axis-aligned bounds of the vertices, metres.
  glm::dvec3 BoundsMin() const { return bounds_min_; }
  glm::dvec3 BoundsMax() const { return bounds_max_; }

 private:
  std::vector<glm::vec3> vertices_;
  std::vector<glm::uvec3> triangles_;
  std::vector<glm::dvec3> centres_;
  std::vector<glm::dvec3> normals_;
  std::vector<double> areas_;
  glm::dvec3 bounds_min_{0.0};
  glm::dvec3 bounds_max_{0.0};
  std::size_t dropped_faces_ = 0;
};

}  // namespace gf
