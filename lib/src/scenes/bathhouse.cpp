// guidefield — the procedural bathhouse (see bathhouse.h).
//
// Everything is built from rectangular grids (AddGrid): the room's six
// surfaces, and five sides of each piece of furniture (AddBox). A grid's front
// side is edge_u × edge_v, so the caller chooses the facing by the order of
// the two edge vectors. The reconstruction error is a displacement callback
// evaluated once per grid vertex, in a fixed order, from one seeded stream.
// One lumpy closed blob (AddBlob) stands for the badly reconstructed glass.
//
// The reconstruction (MakeBathhouse) and the truth (MakeBathhouseTrueMesh)
// are built by one function, AddRoomAndFurniture, which takes the
// displacements: seeded noise and warp for the one, none for the other. The
// reconstruction makes its draws in the same order as it always has (the
// blob last), and the truth makes none, so it cannot disturb them.
//
// Determinism: the only randomness is std::mt19937_64's raw 64-bit output
// (fully specified by the standard), turned into uniforms and Gaussians here
// (Box–Muller) rather than by std::*_distribution, whose output is
// implementation-defined. The geometry is computed in double and rounded to
// float once, at the end, so a last-ulp difference between two libms' sin,
// cos, log or exp would (almost always) vanish in that rounding.
//
// Tessellation: every grid edge is cut into ceil(length / target_edge_m)
// cells of two triangles, and the blob is an icosphere subdivided until its
// edge is at most target_edge_m. With the default 0.0775 m that is 59,722
// faces (the paper's model has 59,987): floor and ceiling 78 × 78 cells each,
// walls 78 × 40 each (49,296 room faces), furniture 9,146, blob 1,280
// (icosahedron subdivided three times). The truth has the same grids, so
// 58,442 faces.
//
// Materials (BathhouseAlbedo) are decided from the same furniture table the
// geometry is built from (kFurniture), so the two cannot drift apart.

#include "guidefield/scenes/bathhouse.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "guidefield/core/error.h"
#include "guidefield/core/units.h"
#include "guidefield/render/surface_texture.h"
#include "internal/check.h"
#include "internal/stringprintf.h"

namespace gf {
namespace {

// Room interior: x, y ∈ [0, kRoomSide], z ∈ [0, kRoomHeight], metres.
constexpr double kRoomSide = 6.0;
constexpr double kRoomHeight = 3.0;
// How far each room surface reaches past the surfaces it meets, so that the
// corners overlap instead of meeting edge to edge: no crack for a ray to leak
// through, whatever the noise and the float rounding do.
constexpr double kOverlap = 0.02;

// The glass blob: centred in front of the wall x = 6, partly behind it.
constexpr double kBlobRadius = 0.35;
const glm::dvec3 kBlobCentre{5.75, 3.0, 1.4};
// Radial noise of the blob, as a fraction of its radius: glass reconstructs
// badly however good the rest of the model is, so this does not follow
// vertex_noise_m.
constexpr double kBlobNoise = 0.08;
constexpr int kBlobBumps = 5;        // smooth lumps added to the sphere
constexpr int kBlobMaxSubdivision = 6;

// A piece of furniture: an axis-aligned box [lo, hi], metres, standing on the
// floor (a top and four sides, no bottom), and the true material of its faces.
struct Furniture {
  glm::dvec3 lo, hi;
  SurfaceMaterial material;
};

// A box centred on (x, y) in plan, floor to `height`.
Furniture Column(double x, double y, double side, double height, SurfaceMaterial material) {
  return {{x - side / 2, y - side / 2, 0.0}, {x + side / 2, y + side / 2, height}, material};
}

// The furniture, in the order it is built (the order of the random draws).
// The pillars run floor to ceiling; their tops lie against the ceiling, out
// of sight, and are kept so that every box is built the same way.
const Furniture kFurniture[] = {
    Column(3.0, 2.0, 0.3, kRoomHeight, SurfaceMaterial::kWood),     // pillar A
    Column(2.3, 3.75, 0.3, kRoomHeight, SurfaceMaterial::kWood),    // pillar B
    {{4.3, 4.3, 0.0}, {5.9, 5.9, 0.6}, SurfaceMaterial::kTiles},    // bath
    {{0.02, 2.0, 0.0}, {0.5, 4.0, 1.8}, SurfaceMaterial::kWood},    // lockers, against x = 0
    {{5.55, 0.6, 0.0}, {5.95, 2.0, 0.45}, SurfaceMaterial::kWood},  // bench, along x = 6
};

// How far from a furniture face (and beyond its edges) a point still counts
// as lying on it, metres: well above the reconstruction's vertex noise
// (4 mm standard deviation, tapered to zero at the edges), well below the
// gaps between furniture and the room surfaces facing the same way.
constexpr double kOnFurnitureM = 0.04;

// Room surface materials: the floor and the lower walls tiled, plaster above,
// a wooden ceiling.
constexpr SurfaceMaterial kFloorMaterial = SurfaceMaterial::kTiles;
constexpr SurfaceMaterial kCeilingMaterial = SurfaceMaterial::kWood;
constexpr SurfaceMaterial kLowerWallMaterial = SurfaceMaterial::kTiles;
constexpr SurfaceMaterial kUpperWallMaterial = SurfaceMaterial::kPlaster;

// Uniforms and Gaussians from mt19937_64's raw output, identical everywhere.
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  // Uniform in [0, 1): the top 53 bits of one draw.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  // Standard normal (Box–Muller; the second value of each pair is kept).
  double Gaussian() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    // u1 ∈ (0, 1], so the log is finite.
    const double u1 = static_cast<double>((engine_() >> 11) + 1) * 0x1.0p-53;
    const double u2 = Uniform();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    spare_ = radius * std::sin(2.0 * kPi * u2);
    has_spare_ = true;
    return radius * std::cos(2.0 * kPi * u2);
  }

  // Three in a fixed order (x, y, z): not left to argument evaluation order.
  glm::dvec3 Gaussian3() {
    const double x = Gaussian();
    const double y = Gaussian();
    const double z = Gaussian();
    return {x, y, z};
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// Vertices and triangles in double until the end.
struct MeshBuilder {
  std::vector<glm::dvec3> vertices;
  std::vector<glm::uvec3> triangles;

  unsigned Add(const glm::dvec3& p) {
    GF_CHECK_LT(vertices.size(), std::size_t{std::numeric_limits<unsigned>::max()});
    vertices.push_back(p);
    return static_cast<unsigned>(vertices.size() - 1);
  }
};

// What a grid's displacement callback is told about one vertex.
struct GridPoint {
  double s = 0.0, t = 0.0;  // position along edge_u and edge_v, in [0, 1]
  // sin(πs)·sin(πt), exactly 0 on the grid's boundary: multiplying the error
  // by it keeps the edges where they are, so overlapping surfaces stay closed.
  double window = 0.0;
  glm::dvec3 normal{0.0};  // unit front normal of the undisplaced grid
};
using Displacement = std::function<glm::dvec3(const GridPoint&)>;

// Number of cells along a length so that no cell edge exceeds target_edge.
int Cells(double length_m, double target_edge_m) {
  return std::max(1, static_cast<int>(std::ceil(length_m / target_edge_m - 1e-9)));
}

// sin(π i / n), with the ends exactly 0.
double Window(int i, int n) { return (i == 0 || i == n) ? 0.0 : std::sin(kPi * i / n); }

// A rectangle origin + s·edge_u + t·edge_v, s, t ∈ [0, 1], as nu × nv cells of
// two triangles each, facing edge_u × edge_v. The callback is called once per
// vertex, row by row (t outer, s inner).
void AddGrid(MeshBuilder& mesh, const glm::dvec3& origin, const glm::dvec3& edge_u,
             const glm::dvec3& edge_v, int nu, int nv, const Displacement& displace) {
  GF_CHECK_GE(nu, 1);
  GF_CHECK_GE(nv, 1);
  const glm::dvec3 normal = glm::normalize(glm::cross(edge_u, edge_v));
  const unsigned first = static_cast<unsigned>(mesh.vertices.size());
  for (int j = 0; j <= nv; ++j) {
    for (int i = 0; i <= nu; ++i) {
      GridPoint point;
      point.s = static_cast<double>(i) / nu;
      point.t = static_cast<double>(j) / nv;
      point.window = Window(i, nu) * Window(j, nv);
      point.normal = normal;
      // All grids here are axis-aligned: each coordinate gets one non-zero
      // term, origin + s·edge, so grids sharing an edge compute it with the
      // same arithmetic (AddBox relies on this).
      mesh.Add(origin + point.s * edge_u + point.t * edge_v + displace(point));
    }
  }
  const auto index = [&](int i, int j) {
    return first + static_cast<unsigned>(j * (nu + 1) + i);
  };
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      // Counter-clockwise seen from the front: (b − a) × (c − a) ∥ edge_u × edge_v.
      mesh.triangles.emplace_back(index(i, j), index(i + 1, j), index(i + 1, j + 1));
      mesh.triangles.emplace_back(index(i, j), index(i + 1, j + 1), index(i, j + 1));
    }
  }
}

// Same, with the resolution chosen from the target edge length.
void AddGrid(MeshBuilder& mesh, const glm::dvec3& origin, const glm::dvec3& edge_u,
             const glm::dvec3& edge_v, double target_edge_m, const Displacement& displace) {
  AddGrid(mesh, origin, edge_u, edge_v, Cells(glm::length(edge_u), target_edge_m),
          Cells(glm::length(edge_v), target_edge_m), displace);
}

// A box [lo, hi] with a top and four sides but no bottom (it stands on the
// floor), every face facing outward. Shared edges get the same number of cells
// on both sides, so the box has no T-junctions; and every coordinate of an
// edge vertex is computed by the same expression in both grids that share it
// (lo + 1·size on one side, top = lo + size as the origin of the other), so
// the edges match bit for bit and the box has no cracks.
void AddBox(MeshBuilder& mesh, const glm::dvec3& lo, const glm::dvec3& hi, double target_edge_m,
            const Displacement& displace) {
  const glm::dvec3 size = hi - lo;
  const glm::dvec3 top = lo + size;  // not `hi`: see above
  const glm::dvec3 ex{size.x, 0.0, 0.0}, ey{0.0, size.y, 0.0}, ez{0.0, 0.0, size.z};
  const int nx = Cells(size.x, target_edge_m);
  const int ny = Cells(size.y, target_edge_m);
  const int nz = Cells(size.z, target_edge_m);
  AddGrid(mesh, {lo.x, lo.y, top.z}, ex, ey, nx, ny, displace);  // top, +z
  AddGrid(mesh, {lo.x, lo.y, lo.z}, ez, ey, nz, ny, displace);   // x = lo.x, −x
  AddGrid(mesh, {top.x, lo.y, lo.z}, ey, ez, ny, nz, displace);  // x = hi.x, +x
  AddGrid(mesh, {lo.x, lo.y, lo.z}, ex, ez, nx, nz, displace);   // y = lo.y, −y
  AddGrid(mesh, {lo.x, top.y, lo.z}, ez, ex, nz, nx, displace);  // y = hi.y, +y
}

// The room, every surface facing inward, then the furniture (kFurniture),
// facing outward. Every grid is displaced by `surface`, except the four walls,
// each displaced by what one call of `wall` returns (made just before that
// wall is built: the reconstruction draws each wall's warp phases there).
void AddRoomAndFurniture(MeshBuilder& mesh, double target_edge_m, const Displacement& surface,
                         const std::function<Displacement()>& wall) {
  const double e = target_edge_m;
  // Floor and ceiling reach kOverlap past the walls; walls reach kOverlap past
  // the floor, ceiling and each other.
  const double lo = -kOverlap, side = kRoomSide + 2 * kOverlap;
  const double height = kRoomHeight + 2 * kOverlap;
  const glm::dvec3 x_side{side, 0, 0}, y_side{0, side, 0}, z_height{0, 0, height};
  AddGrid(mesh, {lo, lo, 0.0}, x_side, y_side, e, surface);            // floor, +z
  AddGrid(mesh, {lo, lo, kRoomHeight}, y_side, x_side, e, surface);    // ceiling, −z
  AddGrid(mesh, {0.0, lo, lo}, y_side, z_height, e, wall());           // x = 0, +x
  AddGrid(mesh, {kRoomSide, lo, lo}, z_height, y_side, e, wall());     // x = 6, −x
  AddGrid(mesh, {lo, 0.0, lo}, z_height, x_side, e, wall());           // y = 0, +y
  AddGrid(mesh, {lo, kRoomSide, lo}, x_side, z_height, e, wall());     // y = 6, −y
  for (const Furniture& box : kFurniture) AddBox(mesh, box.lo, box.hi, e, surface);
}

// The built vertices, rounded once to float (to nearest), as a Mesh.
Mesh ToMesh(MeshBuilder&& mesh, const std::string& source) {
  std::vector<glm::vec3> vertices;
  vertices.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) vertices.emplace_back(v);
  return Mesh::FromTriangles(std::move(vertices), std::move(mesh.triangles), source);
}

// Icosphere of unit radius, subdivided `levels` times; faces outward.
void UnitIcosphere(int levels, std::vector<glm::dvec3>& vertices,
                   std::vector<glm::uvec3>& triangles) {
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  vertices = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
              {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  for (auto& v : vertices) v = glm::normalize(v);
  triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
               {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
               {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
               {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<unsigned, unsigned>, unsigned> midpoints;
    const auto midpoint = [&](unsigned a, unsigned b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      const auto found = midpoints.find(key);
      if (found != midpoints.end()) return found->second;
      vertices.push_back(glm::normalize(vertices[a] + vertices[b]));
      const auto index = static_cast<unsigned>(vertices.size() - 1);
      midpoints.emplace(key, index);
      return index;
    };
    std::vector<glm::uvec3> finer;
    finer.reserve(triangles.size() * 4);
    for (const auto& tri : triangles) {
      const unsigned ab = midpoint(tri.x, tri.y);
      const unsigned bc = midpoint(tri.y, tri.z);
      const unsigned ca = midpoint(tri.z, tri.x);
      finer.emplace_back(tri.x, ab, ca);
      finer.emplace_back(tri.y, bc, ab);
      finer.emplace_back(tri.z, ca, bc);
      finer.emplace_back(ab, bc, ca);
    }
    triangles = std::move(finer);
  }
}

// A badly reconstructed closed surface: an icosphere fine enough for the
// target edge, with a few smooth lumps and large per-vertex radial noise.
// Displacing only along the radius, with a positive radius, keeps it a
// star-shaped surface that does not cross itself, its faces still outward.
void AddBlob(MeshBuilder& mesh, const glm::dvec3& centre, double radius, double target_edge_m,
             Random& random) {
  // Edge of the icosahedron inscribed in a sphere of this radius; each
  // subdivision halves it.
  double edge = radius * 4.0 / std::sqrt(10.0 + 2.0 * std::sqrt(5.0));
  int levels = 0;
  while (edge > target_edge_m && levels < kBlobMaxSubdivision) {
    edge /= 2.0;
    ++levels;
  }
  std::vector<glm::dvec3> directions;
  std::vector<glm::uvec3> triangles;
  UnitIcosphere(levels, directions, triangles);

  struct Bump {
    glm::dvec3 direction;
    double amplitude;  // metres, either sign
  };
  std::vector<Bump> bumps;
  for (int k = 0; k < kBlobBumps; ++k) {
    Bump bump;
    glm::dvec3 d = random.Gaussian3();
    bump.direction = glm::length(d) > 1e-9 ? glm::normalize(d) : glm::dvec3{0.0, 0.0, 1.0};
    const double sign = random.Uniform() < 0.5 ? -1.0 : 1.0;
    bump.amplitude = sign * radius * (0.10 + 0.15 * random.Uniform());
    bumps.push_back(bump);
  }

  const unsigned first = static_cast<unsigned>(mesh.vertices.size());
  for (const auto& d : directions) {
    double r = radius;
    for (const auto& bump : bumps) {
      // A smooth cap about 0.5 rad wide around the bump's direction.
      r += bump.amplitude * std::exp((glm::dot(d, bump.direction) - 1.0) / 0.25);
    }
    r += kBlobNoise * radius * random.Gaussian();
    r = std::clamp(r, 0.5 * radius, 1.5 * radius);
    mesh.Add(centre + r * d);
  }
  for (const auto& tri : triangles) {
    mesh.triangles.emplace_back(first + tri.x, first + tri.y, first + tri.z);
  }
}

void ValidateOptions(const BathhouseOptions& options) {
  const auto check = [](const char* name, double value, double lo, double hi) {
    if (!(value >= lo && value <= hi)) {  // also rejects NaN
      throw InputError(StringPrintf("bathhouse: %s must be in [%g, %g], got %g", name, lo, hi, value));
    }
  };
  // Below 1 cm the mesh would have millions of faces; above 1.5 m a pillar
  // side would be less than one cell.
  check("target_edge_m", options.target_edge_m, 0.01, 1.5);
  // Beyond these the walls would reach the furniture and the cameras.
  check("vertex_noise_m", options.vertex_noise_m, 0.0, 0.05);
  check("wall_warp_m", options.wall_warp_m, 0.0, 0.1);
}

std::vector<Camera> MakeCameras(double eye_height_m) {
  struct Path {
    glm::dvec2 from, to;
    int count;
  };
  // The paper's five straight paths (Fig. 4(b)), about 0.30 m between shots.
  const Path paths[] = {
      {{1.6, 1.0}, {4.0, 1.0}, 9},  // south aisle, along +x
      {{1.2, 1.6}, {1.2, 4.0}, 9},  // west aisle, along +y
      {{1.6, 4.6}, {4.0, 4.6}, 9},  // north aisle, along +x
      {{4.6, 1.6}, {4.6, 4.0}, 9},  // east aisle, along +y
      {{3.3, 3.6}, {1.9, 2.2}, 8},  // diagonal between the pillars, 0.28 m
  };
  std::vector<Camera> cameras;
  for (const auto& path : paths) {
    for (int k = 0; k < path.count; ++k) {
      const double f = static_cast<double>(k) / (path.count - 1);
      const glm::dvec2 p = path.from + f * (path.to - path.from);
      Camera camera;
      camera.name = StringPrintf("img_%03d", static_cast<int>(cameras.size()));
      camera.position = {p.x, p.y, eye_height_m};
      camera.model = CameraModel::kOmnidirectional;
      cameras.push_back(camera);
    }
  }
  GF_CHECK_EQ(cameras.size(), std::size_t{44});
  return cameras;
}

}  // namespace

Scene MakeBathhouse(const BathhouseOptions& options) {
  ValidateOptions(options);
  const double e = options.target_edge_m;
  Random random(options.seed);
  MeshBuilder mesh;

  // Per-vertex noise on every grid, tapered to zero at its boundary.
  const Displacement noise = [&](const GridPoint& p) {
    return options.vertex_noise_m * p.window * random.Gaussian3();
  };

  // Walls: noise plus a low-frequency warp along the normal (positive into the
  // room), a sum of three sines of 0.5–1.5 cycles across the wall with seeded
  // phases, divided by three so that it never exceeds wall_warp_m. Each call
  // draws the phases for one wall.
  const auto warped_wall = [&]() -> Displacement {
    static constexpr double kCycles[3][2] = {{1.0, 0.5}, {0.5, 1.0}, {1.5, 1.0}};
    double phase[3];
    for (double& ph : phase) ph = 2.0 * kPi * random.Uniform();
    return [&options, &noise, phase](const GridPoint& p) {
      double warp = 0.0;
      for (int k = 0; k < 3; ++k) {
        warp += std::sin(2.0 * kPi * (kCycles[k][0] * p.s + kCycles[k][1] * p.t) + phase[k]);
      }
      warp *= options.wall_warp_m / 3.0 * p.window;
      return warp * p.normal + noise(p);
    };
  };

  // The room and the furniture that occludes.
  AddRoomAndFurniture(mesh, e, noise, warped_wall);

  // Where glass would be: a lump sticking out of the wall x = 6 (its far half
  // is behind the wall, out of sight). Last, so that leaving it out changes
  // nothing else.
  if (options.glass_blob) AddBlob(mesh, kBlobCentre, kBlobRadius, e, random);

  SceneSettings settings;
  settings.eye_height_m = 1.5;
  settings.bounds = {0.25, 0.25, kRoomSide - 0.25, kRoomSide - 0.25};
  settings.view = ViewSettings{};
  settings.c_invisible = 0.25;
  settings.metric = Metric::kProposed;

  return Scene(ToMesh(std::move(mesh), "bathhouse"), MakeCameras(settings.eye_height_m), settings,
               "bathhouse");
}

Mesh MakeBathhouseTrueMesh(const BathhouseOptions& options) {
  ValidateOptions(options);
  MeshBuilder mesh;
  // No displacement at all (and no random draws): the truth is flat.
  const Displacement flat = [](const GridPoint&) { return glm::dvec3{0.0}; };
  AddRoomAndFurniture(mesh, options.target_edge_m, flat, [&flat] { return flat; });
  return ToMesh(std::move(mesh), "bathhouse_true");
}

glm::vec3 BathhouseAlbedo(const glm::dvec3& point_m, const glm::dvec3& unit_normal) {
  const auto finite = [](const glm::dvec3& v, double limit) {
    // Written so that NaN fails too.
    return std::abs(v.x) <= limit && std::abs(v.y) <= limit && std::abs(v.z) <= limit;
  };
  if (!finite(point_m, kMaxCoordinateM)) {
    throw InputError(StringPrintf("bathhouse albedo: point (%g, %g, %g) m must be finite and within ±%g m", point_m.x,
                                  point_m.y, point_m.z, kMaxCoordinateM));
  }
  const glm::dvec3 a = glm::abs(unit_normal);
  const bool zero = a.x == 0.0 && a.y == 0.0 && a.z == 0.0;
  if (!finite(unit_normal, std::numeric_limits<double>::max()) || zero) {
    throw InputError(StringPrintf("bathhouse albedo: normal (%g, %g, %g) must be finite and non-zero", unit_normal.x,
                                  unit_normal.y, unit_normal.z));
  }

  // The dominant axis (ties go to z, then to x) and the side the surface faces.
  const int axis = (a.z >= a.x && a.z >= a.y) ? 2 : (a.x >= a.y ? 0 : 1);
  const bool facing_up = unit_normal[axis] > 0.0;  // towards +axis
  // The plane coordinates: the other two world coordinates, in order.
  const int u_axis = axis == 0 ? 1 : 0;
  const int v_axis = axis == 2 ? 1 : 2;

  // On a piece of furniture: near one of its five faces (no bottom) that
  // faces the same way, and inside that face's extent, both by kOnFurnitureM.
  const auto on = [&](const Furniture& box) {
    if (axis == 2 && !facing_up) return false;  // no box has a bottom
    const double plane = facing_up ? box.hi[axis] : box.lo[axis];
    if (std::abs(point_m[axis] - plane) > kOnFurnitureM) return false;
    for (const int other : {u_axis, v_axis}) {
      if (point_m[other] < box.lo[other] - kOnFurnitureM ||
          point_m[other] > box.hi[other] + kOnFurnitureM) {
        return false;
      }
    }
    return true;
  };
  SurfaceMaterial material;
  const auto box = std::find_if(std::begin(kFurniture), std::end(kFurniture), on);
  if (box != std::end(kFurniture)) {
    material = box->material;
  } else if (axis == 2) {
    material = facing_up ? kFloorMaterial : kCeilingMaterial;
  } else {
    material = point_m.z < kBathhouseWainscotHeightM ? kLowerWallMaterial : kUpperWallMaterial;
  }
  return MaterialAlbedo(material, point_m[u_axis], point_m[v_axis]);
}

}  // namespace gf
