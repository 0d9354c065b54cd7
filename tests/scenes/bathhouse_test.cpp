// Tests of the procedural bathhouse against its contract (bathhouse.h and the
// paper, Sect. 4.1–4.2). Every expected value here comes from that contract —
// room size, furniture footprints, camera paths, start poses — not from a
// previous run. Ray casting is a brute-force Möller–Trumbore written here, so
// the closure test does not depend on the ray caster it is meant to support.

#include "guidefield/scenes/bathhouse.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "guidefield/render/surface_texture.h"

namespace gf {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The contract's furniture footprints (x0, y0, x1, y1), metres.
struct Footprint {
  const char* name;
  double x0, y0, x1, y1;
  bool Contains(double x, double y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
  double Distance(double x, double y) const {
    const double dx = std::max({x0 - x, 0.0, x - x1});
    const double dy = std::max({y0 - y, 0.0, y - y1});
    return std::hypot(dx, dy);
  }
};
const Footprint kFurniture[] = {
    {"pillar A", 2.85, 1.85, 3.15, 2.15},  {"pillar B", 2.15, 3.6, 2.45, 3.9},
    {"bath", 4.3, 4.3, 5.9, 5.9},          {"lockers", 0.02, 2.0, 0.5, 4.0},
    {"bench", 5.55, 0.6, 5.95, 2.0},
    // The glass blob, radius about 0.35 m around (5.75, 3.0), lumps included.
    {"blob", 5.2, 2.45, 6.0, 3.55},
};

// The paper's start poses (Sect. 4.2).
const glm::dvec2 kStartPoses[] = {{3.7, 4.2}, {2.9, 0.5}};

const Scene& DefaultScene() {
  static const Scene scene = MakeBathhouse();
  return scene;
}

struct Hit {
  double distance = 0.0;
  std::size_t face = 0;
};

// The mesh's triangles in double, as the corner a and the edges b − a, c − a.
struct Triangles {
  std::vector<glm::dvec3> a, e1, e2;
  explicit Triangles(const Mesh& mesh) {
    for (const auto& t : mesh.Triangles()) {
      const glm::dvec3 va(mesh.Vertices()[t.x]);
      a.push_back(va);
      e1.push_back(glm::dvec3(mesh.Vertices()[t.y]) - va);
      e2.push_back(glm::dvec3(mesh.Vertices()[t.z]) - va);
    }
  }
};

// Nearest hit of the ray origin + t·direction, t > 0, over all faces, either
// side (Möller & Trumbore 1997, no culling).
std::optional<Hit> CastRay(const Triangles& triangles, const glm::dvec3& origin,
                           const glm::dvec3& direction) {
  std::optional<Hit> nearest;
  for (std::size_t k = 0; k < triangles.a.size(); ++k) {
    const glm::dvec3& e1 = triangles.e1[k];
    const glm::dvec3& e2 = triangles.e2[k];
    const glm::dvec3 p = glm::cross(direction, e2);
    const double det = glm::dot(e1, p);
    if (std::abs(det) < 1e-14) continue;  // parallel
    const double inv = 1.0 / det;
    const glm::dvec3 s = origin - triangles.a[k];
    const double u = glm::dot(s, p) * inv;
    if (u < 0.0 || u > 1.0) continue;
    const glm::dvec3 q = glm::cross(s, e1);
    const double v = glm::dot(direction, q) * inv;
    if (v < 0.0 || u + v > 1.0) continue;
    const double t = glm::dot(e2, q) * inv;
    if (t > 1e-9 && (!nearest || t < nearest->distance)) nearest = Hit{t, k};
  }
  return nearest;
}

// Uniform directions on the sphere, from a seeded engine's raw output.
std::vector<glm::dvec3> RandomDirections(int count, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  const auto uniform = [&] { return static_cast<double>(engine() >> 11) * 0x1.0p-53; };
  std::vector<glm::dvec3> directions;
  for (int k = 0; k < count; ++k) {
    const double z = 2.0 * uniform() - 1.0;
    const double phi = 2.0 * kPi * uniform();
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    directions.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  return directions;
}

// Casts `count` rays from each point; every one must hit, within 10 m, the
// front of a face (the room faces inward, furniture and blob outward, so from
// inside the room the first thing a ray meets is always a front side).
void ExpectClosed(const Scene& scene, const std::vector<glm::dvec3>& points, int count) {
  const Mesh& mesh = scene.GetMesh();
  const Triangles triangles(mesh);
  const auto directions = RandomDirections(count, 12345);
  for (const auto& point : points) {
    int misses = 0, back_hits = 0;
    for (const auto& d : directions) {
      const auto hit = CastRay(triangles, point, d);
      if (!hit || hit->distance > 10.0) {
        ++misses;
        continue;
      }
      if (glm::dot(mesh.FaceNormals()[hit->face], d) >= 0.0) ++back_hits;
    }
    EXPECT_EQ(misses, 0) << "rays escaping from (" << point.x << ", " << point.y << ", "
                         << point.z << ")";
    EXPECT_EQ(back_hits, 0) << "rays from (" << point.x << ", " << point.y << ", " << point.z
                            << ") first meeting the back of a face";
  }
}

TEST(Bathhouse, SameSeedGivesIdenticalScene) {
  BathhouseOptions options;
  options.seed = 7;
  const Scene first = MakeBathhouse(options);
  const Scene second = MakeBathhouse(options);
  const Mesh& a = first.GetMesh();
  const Mesh& b = second.GetMesh();
  ASSERT_EQ(a.VertexCount(), b.VertexCount());
  ASSERT_EQ(a.FaceCount(), b.FaceCount());
  std::size_t differing_vertices = 0, differing_faces = 0;
  for (std::size_t k = 0; k < a.VertexCount(); ++k) {
    // Bit for bit: exact float comparison on purpose.
    if (a.Vertices()[k] != b.Vertices()[k]) ++differing_vertices;
  }
  for (std::size_t k = 0; k < a.FaceCount(); ++k) {
    if (a.Triangles()[k] != b.Triangles()[k]) ++differing_faces;
  }
  EXPECT_EQ(differing_vertices, 0u);
  EXPECT_EQ(differing_faces, 0u);
  ASSERT_EQ(first.Cameras().size(), second.Cameras().size());
  for (std::size_t k = 0; k < first.Cameras().size(); ++k) {
    EXPECT_EQ(first.Cameras()[k].name, second.Cameras()[k].name);
    EXPECT_EQ(first.Cameras()[k].position, second.Cameras()[k].position);
  }
}

TEST(Bathhouse, DifferentSeedGivesDifferentVertices) {
  BathhouseOptions one, two;
  one.seed = 1;
  two.seed = 2;
  const Mesh a = MakeBathhouse(one).GetMesh();
  const Mesh b = MakeBathhouse(two).GetMesh();
  // The tessellation depends on target_edge_m only; the seed moves vertices.
  ASSERT_EQ(a.VertexCount(), b.VertexCount());
  ASSERT_EQ(a.FaceCount(), b.FaceCount());
  std::size_t differing = 0;
  for (std::size_t k = 0; k < a.VertexCount(); ++k) {
    if (a.Vertices()[k] != b.Vertices()[k]) ++differing;
  }
  // Only grid-boundary vertices (held in place by the taper) may coincide.
  EXPECT_GT(differing, a.VertexCount() * 8 / 10);
}

TEST(Bathhouse, FaceCountNearThePapersModel) {
  const Mesh& mesh = DefaultScene().GetMesh();
  // The paper's model has 59,987 faces; the contract is 60,000 ± 5 %.
  EXPECT_GE(mesh.FaceCount(), 57000u);
  EXPECT_LE(mesh.FaceCount(), 63000u);
  EXPECT_EQ(mesh.DroppedFaceCount(), 0u);
}

TEST(Bathhouse, SourceAndSettings) {
  const Scene& scene = DefaultScene();
  EXPECT_EQ(scene.Source(), "bathhouse");
  const SceneSettings& settings = scene.Settings();
  EXPECT_DOUBLE_EQ(settings.eye_height_m, 1.5);
  EXPECT_DOUBLE_EQ(settings.bounds.xmin, 0.25);
  EXPECT_DOUBLE_EQ(settings.bounds.ymin, 0.25);
  EXPECT_DOUBLE_EQ(settings.bounds.xmax, 5.75);
  EXPECT_DOUBLE_EQ(settings.bounds.ymax, 5.75);
  EXPECT_EQ(settings.view.width, 160);
  EXPECT_EQ(settings.view.height, 120);
  EXPECT_DOUBLE_EQ(settings.view.fov_deg, 70.0);
  EXPECT_EQ(settings.view.fov_axis, FovAxis::kHorizontal);
  EXPECT_DOUBLE_EQ(settings.c_invisible, 0.25);
  EXPECT_EQ(settings.metric, Metric::kProposed);
}

TEST(Bathhouse, MeshFillsTheRoom) {
  const Mesh& mesh = DefaultScene().GetMesh();
  // 6 × 6 × 3 m, the overlaps at the corners, the blob behind the wall x = 6.
  EXPECT_NEAR(mesh.BoundsMin().x, -0.02, 0.035);
  EXPECT_NEAR(mesh.BoundsMin().y, -0.02, 0.035);
  EXPECT_NEAR(mesh.BoundsMin().z, -0.02, 0.005);
  EXPECT_NEAR(mesh.BoundsMax().y, 6.02, 0.035);
  EXPECT_NEAR(mesh.BoundsMax().z, 3.02, 0.005);
  EXPECT_GE(mesh.BoundsMax().x, 6.0);
  EXPECT_LE(mesh.BoundsMax().x, 6.35);
}

TEST(Bathhouse, FortyFourCamerasAtEyeHeightInsideTheBounds) {
  const Scene& scene = DefaultScene();
  const auto& cameras = scene.Cameras();
  ASSERT_EQ(cameras.size(), 44u);
  const Bounds bounds{0.25, 0.25, 5.75, 5.75};
  for (std::size_t k = 0; k < cameras.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "img_%03zu", k);
    EXPECT_EQ(cameras[k].name, name);
    EXPECT_EQ(cameras[k].model, CameraModel::kOmnidirectional);
    EXPECT_DOUBLE_EQ(cameras[k].position.z, 1.5) << name;
    EXPECT_TRUE(bounds.Contains(cameras[k].position.x, cameras[k].position.y)) << name;
    EXPECT_TRUE(scene.Settings().bounds.Contains(cameras[k].position.x, cameras[k].position.y))
        << name;
  }
}

TEST(Bathhouse, CamerasFollowFiveStraightPathsAtAboutThirtyCentimetres) {
  const auto& cameras = DefaultScene().Cameras();
  ASSERT_EQ(cameras.size(), 44u);
  struct Path {
    std::size_t first, count;
    glm::dvec2 from, to;
  };
  const Path paths[] = {
      {0, 9, {1.6, 1.0}, {4.0, 1.0}},  {9, 9, {1.2, 1.6}, {1.2, 4.0}},
      {18, 9, {1.6, 4.6}, {4.0, 4.6}}, {27, 9, {4.6, 1.6}, {4.6, 4.0}},
      {36, 8, {3.3, 3.6}, {1.9, 2.2}},
  };
  for (const auto& path : paths) {
    const auto at = [&](std::size_t k) {
      return glm::dvec2(cameras[path.first + k].position);
    };
    EXPECT_NEAR(glm::distance(at(0), path.from), 0.0, 1e-9) << "path from " << path.first;
    EXPECT_NEAR(glm::distance(at(path.count - 1), path.to), 0.0, 1e-9)
        << "path from " << path.first;
    const glm::dvec2 along = glm::normalize(path.to - path.from);
    for (std::size_t k = 0; k < path.count; ++k) {
      // On the straight line, in order.
      const glm::dvec2 offset = at(k) - path.from;
      EXPECT_NEAR(offset.x * along.y - offset.y * along.x, 0.0, 1e-9);
      if (k == 0) continue;
      const double step = glm::distance(at(k), at(k - 1));
      EXPECT_GE(step, 0.25) << cameras[path.first + k].name;
      EXPECT_LE(step, 0.35) << cameras[path.first + k].name;
      EXPECT_GT(glm::dot(at(k) - at(k - 1), along), 0.0);
    }
  }
}

TEST(Bathhouse, CamerasKeepClearOfFurnitureAndWalls) {
  const Scene& scene = DefaultScene();
  for (const auto& camera : scene.Cameras()) {
    const double x = camera.position.x, y = camera.position.y;
    for (const auto& furniture : kFurniture) {
      EXPECT_GE(furniture.Distance(x, y), 0.25) << camera.name << " near " << furniture.name;
    }
    EXPECT_GE(std::min({x, y, 6.0 - x, 6.0 - y}), 0.25) << camera.name << " near a wall";
  }
  // And in the mesh itself: no vertex between floor and ceiling within
  // 0.25 m (horizontally) of a camera.
  const Mesh& mesh = scene.GetMesh();
  for (const auto& camera : scene.Cameras()) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& v : mesh.Vertices()) {
      if (v.z < 0.05 || v.z > 2.95) continue;
      nearest = std::min(nearest, std::hypot(v.x - camera.position.x, v.y - camera.position.y));
    }
    EXPECT_GE(nearest, 0.25) << camera.name;
  }
}

TEST(Bathhouse, StartPosesAreWalkableAndNearTheCameras) {
  const Scene& scene = DefaultScene();
  const Mesh& mesh = scene.GetMesh();
  const Triangles triangles(mesh);
  for (const auto& start : kStartPoses) {
    EXPECT_TRUE(scene.Settings().bounds.Contains(start.x, start.y));
    for (const auto& furniture : kFurniture) {
      EXPECT_FALSE(furniture.Contains(start.x, start.y)) << furniture.name;
    }
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& camera : scene.Cameras()) {
      nearest = std::min(nearest, glm::distance(glm::dvec2(camera.position), start));
    }
    EXPECT_LE(nearest, 0.6) << start.x << ", " << start.y;

    // Nothing above or below the eye but the ceiling and the floor: straight
    // up meets a downward face near z = 3, straight down an upward face near
    // z = 0 (inside furniture, one of them would be the furniture's inside).
    const glm::dvec3 eye{start.x, start.y, 1.5};
    const auto up = CastRay(triangles, eye, {0.0, 0.0, 1.0});
    const auto down = CastRay(triangles, eye, {0.0, 0.0, -1.0});
    ASSERT_TRUE(up.has_value());
    ASSERT_TRUE(down.has_value());
    EXPECT_NEAR(up->distance, 1.5, 0.05);
    EXPECT_LT(mesh.FaceNormals()[up->face].z, -0.9);
    EXPECT_NEAR(down->distance, 1.5, 0.05);
    EXPECT_GT(mesh.FaceNormals()[down->face].z, 0.9);
  }
}

TEST(Bathhouse, RoomIsClosedAtDefaultTessellation) {
  ExpectClosed(DefaultScene(), {{3.7, 4.2, 1.5}, {2.9, 0.5, 1.5}, {4.6, 3.0, 1.5}}, 200);
}

TEST(Bathhouse, RoomIsClosedAtCoarseTessellation) {
  // Coarse, so that many more rays are affordable; the corners are the same.
  BathhouseOptions options;
  options.target_edge_m = 0.3;
  options.seed = 3;
  const Scene scene = MakeBathhouse(options);
  ExpectClosed(scene,
               {{3.7, 4.2, 1.5}, {2.9, 0.5, 1.5}, {1.2, 2.8, 1.5}, {4.6, 1.6, 1.5},
                {0.3, 0.3, 0.1}, {5.7, 5.7, 2.9}},
               2000);
}

// Normals of the faces whose centroid lies in a box: every one of
// them must face along `expected` (cosine above 0.9), and there must be some.
void ExpectFacing(const Mesh& mesh, const glm::dvec3& lo, const glm::dvec3& hi,
                  const glm::dvec3& expected, const char* what) {
  std::size_t count = 0, wrong = 0;
  for (std::size_t k = 0; k < mesh.FaceCount(); ++k) {
    const glm::dvec3& c = mesh.FaceCentres()[k];
    if (c.x < lo.x || c.y < lo.y || c.z < lo.z || c.x > hi.x || c.y > hi.y || c.z > hi.z) continue;
    ++count;
    if (glm::dot(mesh.FaceNormals()[k], expected) <= 0.9) ++wrong;
  }
  EXPECT_GT(count, 20u) << what;
  EXPECT_EQ(wrong, 0u) << what;
}

TEST(Bathhouse, RoomFacesInwardFurnitureOutward) {
  const Mesh& mesh = DefaultScene().GetMesh();
  // Patches of each room surface away from all furniture.
  ExpectFacing(mesh, {1.0, 0.5, -0.1}, {2.5, 3.0, 0.1}, {0, 0, 1}, "floor");
  ExpectFacing(mesh, {1.0, 0.5, 2.9}, {2.5, 3.0, 3.1}, {0, 0, -1}, "ceiling");
  ExpectFacing(mesh, {-0.1, 0.5, 0.5}, {0.1, 1.5, 2.5}, {1, 0, 0}, "wall x = 0");
  ExpectFacing(mesh, {5.9, 0.5, 1.0}, {6.1, 2.0, 2.5}, {-1, 0, 0}, "wall x = 6");
  ExpectFacing(mesh, {0.5, -0.1, 0.5}, {5.5, 0.1, 2.5}, {0, 1, 0}, "wall y = 0");
  ExpectFacing(mesh, {0.5, 5.9, 0.7}, {4.0, 6.1, 2.5}, {0, -1, 0}, "wall y = 6");
  // Furniture, facing the room.
  ExpectFacing(mesh, {2.83, 1.9, 0.5}, {2.87, 2.1, 2.5}, {-1, 0, 0}, "pillar A, west side");
  ExpectFacing(mesh, {2.2, 3.88, 0.5}, {2.4, 3.92, 2.5}, {0, 1, 0}, "pillar B, north side");
  ExpectFacing(mesh, {4.5, 4.5, 0.55}, {5.7, 5.7, 0.65}, {0, 0, 1}, "bath top");
  ExpectFacing(mesh, {4.28, 4.5, 0.1}, {4.32, 5.7, 0.5}, {-1, 0, 0}, "bath west side");
  ExpectFacing(mesh, {0.48, 2.1, 0.1}, {0.52, 3.9, 1.7}, {1, 0, 0}, "lockers front");
  ExpectFacing(mesh, {5.6, 0.7, 0.4}, {5.9, 1.9, 0.5}, {0, 0, 1}, "bench top");

  // The blob faces away from its centre, and it sticks out into the room.
  const glm::dvec3 centre{5.75, 3.0, 1.4};
  std::size_t blob = 0, inward = 0;
  double min_x = 6.0;
  for (std::size_t k = 0; k < mesh.FaceCount(); ++k) {
    const glm::dvec3& c = mesh.FaceCentres()[k];
    if (c.x > 5.9 || glm::distance(c, centre) > 0.8) continue;
    ++blob;
    min_x = std::min(min_x, c.x);
    if (glm::dot(mesh.FaceNormals()[k], c - centre) <= 0.0) ++inward;
  }
  EXPECT_GT(blob, 100u);
  EXPECT_EQ(inward, 0u);
  EXPECT_LT(min_x, 5.5);
}

// Vertices of one room surface patch, as (normal offset) values.
std::vector<double> WallOffsets(const Mesh& mesh) {
  // Wall x = 0 between the corner and the lockers (which start at y = 2).
  std::vector<double> offsets;
  for (const auto& v : mesh.Vertices()) {
    if (std::abs(v.x) < 0.1 && v.y > 0.1 && v.y < 1.9 && v.z > 0.1 && v.z < 2.9) {
      offsets.push_back(v.x);
    }
  }
  return offsets;
}

TEST(Bathhouse, WallWarpIsBoundedAndOff) {
  BathhouseOptions flat;
  flat.vertex_noise_m = 0.0;
  flat.wall_warp_m = 0.0;
  for (double x : WallOffsets(MakeBathhouse(flat).GetMesh())) EXPECT_EQ(x, 0.0);

  BathhouseOptions warped;
  warped.vertex_noise_m = 0.0;
  warped.wall_warp_m = 0.03;
  double largest = 0.0;
  for (double x : WallOffsets(MakeBathhouse(warped).GetMesh())) {
    largest = std::max(largest, std::abs(x));
  }
  EXPECT_LE(largest, 0.03 + 1e-6);  // never more than the amplitude
  EXPECT_GT(largest, 0.003);        // but visibly there
}

TEST(Bathhouse, EdgesStayWhereTheyAre) {
  // The taper holds every grid's boundary in place: the floor's rim is flat
  // at z = 0, and the walls' bottom rims at z = −0.02 lie on their planes.
  const Mesh& mesh = DefaultScene().GetMesh();
  std::size_t rim = 0;
  for (const auto& v : mesh.Vertices()) {
    if (std::abs(v.z + 0.02f) < 1e-6f) {
      ++rim;
      const bool on_a_wall_plane = v.x == 0.0f || v.x == 6.0f || v.y == 0.0f || v.y == 6.0f;
      EXPECT_TRUE(on_a_wall_plane) << v.x << ", " << v.y;
    }
    if (v.x == -0.02f || v.x == 6.02f || v.y == -0.02f || v.y == 6.02f) {
      // The floor's and ceiling's rims, and the walls' ends.
      const bool floor_or_ceiling = v.z == 0.0f || v.z == 3.0f;
      const bool wall_end = v.x == 0.0f || v.x == 6.0f || v.y == 0.0f || v.y == 6.0f;
      EXPECT_TRUE(floor_or_ceiling || wall_end) << v.x << ", " << v.y << ", " << v.z;
    }
  }
  EXPECT_GT(rim, 4 * 70u);
}

TEST(Bathhouse, VertexNoiseHasTheRequestedSpread) {
  BathhouseOptions options;
  options.vertex_noise_m = 0.004;
  options.wall_warp_m = 0.0;
  const Mesh mesh = MakeBathhouse(options).GetMesh();
  // Floor vertices in the middle of the room, away from furniture, where the
  // taper is between sin(π/3)² ≈ 0.75 and 1: their heights are the noise.
  double sum_sq = 0.0;
  std::size_t count = 0;
  for (const auto& v : mesh.Vertices()) {
    if (v.x > 2.0 && v.x < 4.0 && v.y > 2.5 && v.y < 3.5 && std::abs(v.z) < 0.05) {
      sum_sq += static_cast<double>(v.z) * v.z;
      ++count;
    }
  }
  ASSERT_GT(count, 200u);
  const double rms = std::sqrt(sum_sq / count);
  EXPECT_GT(rms, 0.75 * 0.004 * 0.85);
  EXPECT_LT(rms, 0.004 * 1.15);
}

TEST(Bathhouse, BlobIsLumpy) {
  // A badly reconstructed surface: its radius varies far more than the
  // millimetres of noise elsewhere, around the contract's 0.35 m.
  const Mesh& mesh = DefaultScene().GetMesh();
  const glm::dvec3 centre{5.75, 3.0, 1.4};
  double sum = 0.0, sum_sq = 0.0;
  std::size_t count = 0;
  for (const auto& v : mesh.Vertices()) {
    const glm::dvec3 p(v);
    if (p.x > 5.95 || glm::distance(p, centre) > 0.8) continue;  // wall x = 6 is at 5.97+
    const double r = glm::distance(p, centre);
    sum += r;
    sum_sq += r * r;
    ++count;
  }
  ASSERT_GT(count, 50u);
  const double mean = sum / count;
  const double spread = std::sqrt(std::max(0.0, sum_sq / count - mean * mean));
  EXPECT_NEAR(mean, 0.35, 0.07);
  EXPECT_GT(spread, 0.02);
}

TEST(Bathhouse, RejectsBadOptions) {
  const auto with = [](auto change) {
    BathhouseOptions options;
    change(options);
    return options;
  };
  EXPECT_THROW(MakeBathhouse(with([](auto& o) { o.target_edge_m = 0.0; })), InputError);
  EXPECT_THROW(MakeBathhouse(with([](auto& o) { o.target_edge_m = -1.0; })), InputError);
  EXPECT_THROW(MakeBathhouse(with([](auto& o) { o.target_edge_m = std::nan(""); })), InputError);
  EXPECT_THROW(MakeBathhouse(with([](auto& o) { o.vertex_noise_m = -0.001; })), InputError);
  EXPECT_THROW(MakeBathhouse(with([](auto& o) { o.wall_warp_m = 1.0; })), InputError);
}

// ---- the ground truth: MakeBathhouseTrueMesh and BathhouseAlbedo -----------

// The contract's flat surfaces: an axis-aligned rectangle, the plane
// coordinate[axis] = value over the other two coordinates' ranges, metres.
struct Rectangle {
  int axis;
  double value;
  double lo[3], hi[3];  // extent along the other axes (entry `axis` unused)
};

// The room (floor, ceiling, walls, each reaching 2 cm past the ones it meets)
// and five sides of every piece of furniture: the footprints above, floor to
// the contract's heights (pillars to the ceiling, bath 0.6 m, lockers 1.8 m,
// bench 0.45 m).
std::vector<Rectangle> TrueSurfaces() {
  std::vector<Rectangle> surfaces;
  const double lo = -0.02, hi = 6.02, zlo = -0.02, zhi = 3.02;
  surfaces.push_back({2, 0.0, {lo, lo, 0}, {hi, hi, 0}});
  surfaces.push_back({2, 3.0, {lo, lo, 0}, {hi, hi, 0}});
  for (double x : {0.0, 6.0}) surfaces.push_back({0, x, {0, lo, zlo}, {0, hi, zhi}});
  for (double y : {0.0, 6.0}) surfaces.push_back({1, y, {lo, 0, zlo}, {hi, 0, zhi}});
  const double heights[] = {3.0, 3.0, 0.6, 1.8, 0.45};
  for (int k = 0; k < 5; ++k) {
    const Footprint& f = kFurniture[k];
    const double h = heights[k];
    surfaces.push_back({2, h, {f.x0, f.y0, 0}, {f.x1, f.y1, 0}});  // top
    for (double x : {f.x0, f.x1}) surfaces.push_back({0, x, {0, f.y0, 0.0}, {0, f.y1, h}});
    for (double y : {f.y0, f.y1}) surfaces.push_back({1, y, {f.x0, 0, 0.0}, {f.x1, 0, h}});
  }
  return surfaces;
}

bool OnRectangle(const Rectangle& r, const glm::dvec3& p, double tolerance) {
  if (std::abs(p[r.axis] - r.value) > tolerance) return false;
  for (int other = 0; other < 3; ++other) {
    if (other == r.axis) continue;
    if (p[other] < r.lo[other] - tolerance || p[other] > r.hi[other] + tolerance) return false;
  }
  return true;
}

TEST(BathhouseTruth, DefaultReconstructionKeepsItsDocumentedFaceCount) {
  EXPECT_EQ(DefaultScene().GetMesh().FaceCount(), 59722u);
}

TEST(BathhouseTruth, EveryVertexLiesOnAFlatSurfaceOfTheRoomOrFurniture) {
  const Mesh mesh = MakeBathhouseTrueMesh();
  const auto surfaces = TrueSurfaces();
  std::size_t off = 0;
  for (const auto& v : mesh.Vertices()) {
    const glm::dvec3 p(v);
    const bool on = std::any_of(surfaces.begin(), surfaces.end(),
                                [&](const Rectangle& r) { return OnRectangle(r, p, 1e-5); });
    if (!on && ++off <= 5) {
      ADD_FAILURE() << "vertex off every surface: " << p.x << ", " << p.y << ", " << p.z;
    }
  }
  EXPECT_EQ(off, 0u);
  // Every face lies in one plane too: its normal is along an axis.
  for (std::size_t k = 0; k < mesh.FaceCount(); ++k) {
    const glm::dvec3 n = glm::abs(mesh.FaceNormals()[k]);
    ASSERT_NEAR(std::max({n.x, n.y, n.z}), 1.0, 1e-6) << "face " << k;
  }
  EXPECT_EQ(mesh.DroppedFaceCount(), 0u);
}

TEST(BathhouseTruth, HasNoBlob) {
  const Mesh mesh = MakeBathhouseTrueMesh();
  const glm::dvec3 centre{5.75, 3.0, 1.4};
  std::size_t near_wall = 0;
  for (const auto& v : mesh.Vertices()) {
    const glm::dvec3 p(v);
    if (glm::distance(p, centre) >= 0.3) continue;
    EXPECT_NEAR(p.x, 6.0, 1e-5) << "vertex near the blob's centre: " << p.y << ", " << p.z;
    ++near_wall;
  }
  EXPECT_GT(near_wall, 0u);  // the wall x = 6 is there, behind where the blob was
  // The same tessellation as the reconstruction, without the blob's 1,280 faces.
  EXPECT_EQ(mesh.FaceCount(), 59722u - 1280u);
}

TEST(BathhouseTruth, IsTheReconstructionWithoutItsErrors) {
  // Same grids, same order: the reconstruction with no noise, no warp and no
  // blob, bit for bit; and it does not depend on the seed.
  BathhouseOptions flat;
  flat.seed = 5;
  flat.vertex_noise_m = 0.0;
  flat.wall_warp_m = 0.0;
  flat.glass_blob = false;
  const Scene reconstruction = MakeBathhouse(flat);
  BathhouseOptions other_seed;
  other_seed.seed = 99;
  for (const Mesh& truth : {MakeBathhouseTrueMesh(), MakeBathhouseTrueMesh(other_seed)}) {
    const Mesh& a = reconstruction.GetMesh();
    ASSERT_EQ(truth.VertexCount(), a.VertexCount());
    ASSERT_EQ(truth.FaceCount(), a.FaceCount());
    std::size_t differing = 0;
    for (std::size_t k = 0; k < a.VertexCount(); ++k) {
      if (truth.Vertices()[k] != a.Vertices()[k]) ++differing;
    }
    for (std::size_t k = 0; k < a.FaceCount(); ++k) {
      if (truth.Triangles()[k] != a.Triangles()[k]) ++differing;
    }
    EXPECT_EQ(differing, 0u);
  }
}

TEST(BathhouseTruth, FollowsTheTargetEdgeAndRejectsWhatMakeBathhouseRejects) {
  BathhouseOptions coarse;
  coarse.target_edge_m = 0.3;
  const Mesh truth = MakeBathhouseTrueMesh(coarse);
  coarse.glass_blob = false;
  EXPECT_EQ(truth.FaceCount(), MakeBathhouse(coarse).GetMesh().FaceCount());
  EXPECT_LT(truth.FaceCount(), 10000u);
  BathhouseOptions bad;
  bad.target_edge_m = 0.0;
  EXPECT_THROW(MakeBathhouseTrueMesh(bad), InputError);
  bad.target_edge_m = std::nan("");
  EXPECT_THROW(MakeBathhouseTrueMesh(bad), InputError);
}

TEST(BathhouseTruth, TrueRoomIsClosed) {
  BathhouseOptions options;
  options.target_edge_m = 0.3;
  const Mesh truth = MakeBathhouseTrueMesh(options);
  // The same check as for the reconstruction, on a scene holding the truth.
  const Scene scene(truth, DefaultScene().Cameras(), DefaultScene().Settings(), "truth");
  ExpectClosed(scene,
               {{3.7, 4.2, 1.5}, {2.9, 0.5, 1.5}, {1.2, 2.8, 1.5}, {5.6, 3.0, 1.4},
                {0.3, 0.3, 0.1}, {5.7, 5.7, 2.9}},
               2000);
}

TEST(BathhouseTruth, WithoutTheBlobTheReconstructionIsOtherwiseUnchanged) {
  BathhouseOptions no_blob;
  no_blob.glass_blob = false;
  const Mesh& with = DefaultScene().GetMesh();
  const Mesh without = MakeBathhouse(no_blob).GetMesh();
  ASSERT_EQ(without.FaceCount(), 59722u - 1280u);
  ASSERT_LT(without.VertexCount(), with.VertexCount());
  std::size_t differing = 0;
  for (std::size_t k = 0; k < without.VertexCount(); ++k) {
    if (without.Vertices()[k] != with.Vertices()[k]) ++differing;
  }
  for (std::size_t k = 0; k < without.FaceCount(); ++k) {
    if (without.Triangles()[k] != with.Triangles()[k]) ++differing;
  }
  EXPECT_EQ(differing, 0u);
}

// BathhouseAlbedo at p facing n must be `material` at plane coordinates (u, v).
void ExpectMaterial(const glm::dvec3& p, const glm::dvec3& n, SurfaceMaterial material, double u,
                    double v, const char* what) {
  EXPECT_EQ(BathhouseAlbedo(p, n), MaterialAlbedo(material, u, v))
      << what << ": expected " << MaterialName(material);
}

TEST(BathhouseTruth, AlbedoPutsEachMaterialWhereTheContractSays) {
  using M = SurfaceMaterial;
  ExpectMaterial({3, 1, 0}, {0, 0, 1}, M::kTiles, 3, 1, "floor");
  ExpectMaterial({0, 3, 2}, {1, 0, 0}, M::kPlaster, 3, 2, "wall x = 0, upper");
  ExpectMaterial({0, 3, 0.5}, {1, 0, 0}, M::kTiles, 3, 0.5, "wall x = 0, wainscot");
  ExpectMaterial({3, 3, 3}, {0, 0, -1}, M::kWood, 3, 3, "ceiling");
  ExpectMaterial({0.5, 3, 1}, {1, 0, 0}, M::kWood, 3, 1, "lockers' front");
  ExpectMaterial({0.3, 3, 1.8}, {0, 0, 1}, M::kWood, 0.3, 3, "lockers' top");
  ExpectMaterial({5, 5, 0.6}, {0, 0, 1}, M::kTiles, 5, 5, "bath top");
  ExpectMaterial({4.3, 5, 0.3}, {-1, 0, 0}, M::kTiles, 5, 0.3, "bath west side");
  ExpectMaterial({5.75, 1.3, 0.45}, {0, 0, 1}, M::kWood, 5.75, 1.3, "bench top");
  ExpectMaterial({2.85, 2.0, 1.0}, {-1, 0, 0}, M::kWood, 2.0, 1.0, "pillar A, west side");
  ExpectMaterial({2.3, 3.9, 2.5}, {0, 1, 0}, M::kWood, 2.3, 2.5, "pillar B, north side");
  ExpectMaterial({3, 6, 2.5}, {0, -1, 0}, M::kPlaster, 3, 2.5, "wall y = 6, upper");
  ExpectMaterial({3, 0, 1.1}, {0, 1, 0}, M::kTiles, 3, 1.1, "wall y = 0, wainscot");
  ExpectMaterial({3, 0, kBathhouseWainscotHeightM + 0.01}, {0, 1, 0}, M::kPlaster, 3,
                 kBathhouseWainscotHeightM + 0.01, "wall y = 0, just above the wainscot");
  // Behind where the blob is: the truth is clear glass, so the wall shows.
  ExpectMaterial({6, 3, 1.4}, {-1, 0, 0}, M::kPlaster, 3, 1.4, "wall x = 6 behind the glass");
  ExpectMaterial({6, 3, 1.1}, {-1, 0, 0}, M::kTiles, 3, 1.1, "wall x = 6 behind the glass, low");
  // The floor next to furniture is still floor.
  ExpectMaterial({0.55, 3, 0}, {0, 0, 1}, M::kTiles, 0.55, 3, "floor by the lockers");
  EXPECT_DOUBLE_EQ(kBathhouseWainscotHeightM, 1.2);
}

TEST(BathhouseTruth, AlbedoGivesNoisyReconstructedPointsTheirTrueSurface) {
  using M = SurfaceMaterial;
  // Off the true surface by up to a few centimetres (vertex noise, wall
  // warp) and with a tilted normal: the same material, at the same (u, v).
  ExpectMaterial({3, 1, 0.012}, {0.05, -0.1, 0.99}, M::kTiles, 3, 1, "floor, raised");
  ExpectMaterial({0.03, 3, 2}, {0.97, 0.2, -0.1}, M::kPlaster, 3, 2, "wall x = 0, warped");
  ExpectMaterial({-0.025, 1, 0.5}, {0.9, -0.3, 0.2}, M::kTiles, 1, 0.5, "wall x = 0, warped out");
  ExpectMaterial({0.52, 3, 1}, {0.95, 0.1, 0.2}, M::kWood, 3, 1, "lockers' front, noisy");
  ExpectMaterial({0.48, 3, 1}, {0.95, -0.1, 0.2}, M::kWood, 3, 1, "lockers' front, noisy in");
  ExpectMaterial({3, 3, 2.985}, {0.1, 0.1, -0.98}, M::kWood, 3, 3, "ceiling, lowered");
  ExpectMaterial({5, 5, 0.62}, {0.0, 0.1, 0.99}, M::kTiles, 5, 5, "bath top, noisy");
}

// Which material BathhouseAlbedo gives at p facing n, found by comparing it
// with each material at the contract's plane coordinates (the two world
// coordinates across the normal's dominant axis); -1 if none matches.
int MaterialAt(const glm::dvec3& p, const glm::dvec3& n) {
  const glm::dvec3 a = glm::abs(n);
  double u = p.x, v = p.y;  // facing ±z
  if (a.z < std::max(a.x, a.y)) {
    if (a.x >= a.y) {
      u = p.y, v = p.z;  // facing ±x
    } else {
      u = p.x, v = p.z;  // facing ±y
    }
  }
  const glm::vec3 colour = BathhouseAlbedo(p, n);
  int found = -1;
  for (SurfaceMaterial m : {SurfaceMaterial::kPlaster, SurfaceMaterial::kTiles,
                            SurfaceMaterial::kWood}) {
    if (colour == MaterialAlbedo(m, u, v)) found = static_cast<int>(m);
  }
  return found;
}

TEST(BathhouseTruth, AlbedoOfTheReconstructionMatchesTheTruthFaceByFace) {
  // The reconstruction's faces have the truth's tessellation and order (the
  // blob's come last), so face k of each is the same piece of surface: its
  // noisy, warped centre and tilted normal must get the material of its true
  // face, but for a few faces straddling a material boundary (the wainscot's
  // top, the edges of furniture).
  const Mesh& reconstructed = DefaultScene().GetMesh();
  const Mesh truth = MakeBathhouseTrueMesh();
  ASSERT_LT(truth.FaceCount(), reconstructed.FaceCount());
  std::size_t unknown = 0, differing = 0, per_material[3] = {0, 0, 0};
  for (std::size_t k = 0; k < truth.FaceCount(); ++k) {
    const int expected = MaterialAt(truth.FaceCentres()[k], truth.FaceNormals()[k]);
    const int got = MaterialAt(reconstructed.FaceCentres()[k], reconstructed.FaceNormals()[k]);
    if (expected < 0 || got < 0) {
      ++unknown;
      continue;
    }
    ++per_material[expected];
    if (got != expected) ++differing;
  }
  EXPECT_EQ(unknown, 0u);  // (u, v) are the coordinates the contract says
  EXPECT_LT(differing, truth.FaceCount() / 200) << differing << " of " << truth.FaceCount();
  // All three materials are in the scene.
  for (std::size_t count : per_material) EXPECT_GT(count, 1000u);
}

TEST(BathhouseTruth, AlbedoRejectsBadInput) {
  const double nan = std::nan("");
  EXPECT_THROW(BathhouseAlbedo({nan, 1, 0}, {0, 0, 1}), InputError);
  EXPECT_THROW(BathhouseAlbedo({1, 1, 0}, {0, 0, 0}), InputError);
  EXPECT_THROW(BathhouseAlbedo({1, 1, 0}, {0, nan, 1}), InputError);
  EXPECT_THROW(BathhouseAlbedo({1, 1, std::numeric_limits<double>::infinity()}, {0, 0, 1}),
               InputError);
}

}  // namespace
}  // namespace gf
