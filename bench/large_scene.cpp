// guidefield_large_scene: writes a synthetic town of a chosen size, for
// measuring how guidefield copes with a large reconstruction
// (bench/large_scene.sh, docs/performance.md).
//
// 200 × 200 m: a ground with a 2 cm relief, 5 × 5 closed buildings 24 × 24 m
// and 8–20 m tall with 1 cm undulating walls, all tessellated evenly fine
// enough to make about --faces triangles (0.2 m for 5 M). --cameras pinhole
// photographs (1280 × 960, 70°) 1.6 m above the ground along the streets,
// in the order a photographer walking them would take them, turned left,
// ahead and right in turn. Deterministic: no randomness.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "guidefield/core/error.h"
#include "guidefield/core/units.h"
#include "guidefield/scene/scene.h"
#include "guidefield/scene/view.h"

namespace {

using gf::kPi;

constexpr double kSite = 200.0;      // metres
constexpr int kBlocks = 5;           // buildings per side
constexpr double kHalfBuilding = 12.0;

double GroundHeight(double x, double y) { return 0.02 * std::sin(2 * kPi * x / 3.1) * std::sin(2 * kPi * y / 2.7); }

double BuildingHeight(int i, int j) { return 8.0 + 12.0 * (((i * 7 + j * 3) % 5) / 4.0); }

struct MeshBuilder {
  std::vector<glm::vec3> vertices;
  std::vector<glm::uvec3> triangles;
  // An n × m grid over p(u, v), u, v in [0, 1], faces wound so that
  // ∂p/∂u × ∂p/∂v is the front.
  template <typename Surface>
  void Grid(int n, int m, const Surface& p) {
    const unsigned base = static_cast<unsigned>(vertices.size());
    for (int j = 0; j <= m; ++j) {
      for (int i = 0; i <= n; ++i) vertices.push_back(p(double(i) / n, double(j) / m));
    }
    const auto index = [&](int i, int j) { return base + static_cast<unsigned>(j * (n + 1) + i); };
    for (int j = 0; j < m; ++j) {
      for (int i = 0; i < n; ++i) {
        triangles.push_back({index(i, j), index(i + 1, j), index(i + 1, j + 1)});
        triangles.push_back({index(i, j), index(i + 1, j + 1), index(i, j + 1)});
      }
    }
  }
};

int Cells(double length_m, double cell_m) { return std::max(1, static_cast<int>(std::lround(length_m / cell_m))); }

}  // namespace

int main(int argc, char** argv) {
  long faces = 5000000, cameras = 500;
  std::string out;
  for (int a = 1; a + 1 < argc; a += 2) {
    const std::string flag = argv[a];
    if (flag == "--faces") faces = std::atol(argv[a + 1]);
    else if (flag == "--cameras") cameras = std::atol(argv[a + 1]);
    else if (flag == "--out") out = argv[a + 1];
  }
  if (out.empty() || faces < 10000 || cameras < 1) {
    std::fprintf(stderr, "usage: guidefield_large_scene [--faces N >= 10000] [--cameras M >= 1] --out DIR\n");
    return 2;
  }
  // Surface area: the ground, the buildings' walls and roofs.
  double area = kSite * kSite;
  for (int i = 0; i < kBlocks; ++i) {
    for (int j = 0; j < kBlocks; ++j) area += 8 * kHalfBuilding * BuildingHeight(i, j) + 4 * kHalfBuilding * kHalfBuilding;
  }
  const double cell = std::sqrt(2.0 * area / static_cast<double>(faces));
  MeshBuilder mesh;
  const int ground = Cells(kSite, cell);
  mesh.Grid(ground, ground, [&](double u, double v) {
    const double x = u * kSite, y = v * kSite;
    return glm::vec3(x, y, GroundHeight(x, y));
  });
  for (int i = 0; i < kBlocks; ++i) {
    for (int j = 0; j < kBlocks; ++j) {
      const double cx = 20.0 + 40.0 * i, cy = 20.0 + 40.0 * j, h = BuildingHeight(i, j), s = kHalfBuilding;
      const int across = Cells(2 * s, cell), up = Cells(h, cell);
      // Four walls facing out, each undulating 1 cm along its normal.
      const double corner_x[4] = {cx - s, cx + s, cx + s, cx - s}, corner_y[4] = {cy - s, cy - s, cy + s, cy + s};
      for (int w = 0; w < 4; ++w) {
        const double x0 = corner_x[w], y0 = corner_y[w], x1 = corner_x[(w + 1) % 4], y1 = corner_y[(w + 1) % 4];
        const double nx = (y1 - y0) / (2 * s), ny = -(x1 - x0) / (2 * s);  // outward
        mesh.Grid(across, up, [&](double u, double v) {
          const double bump = (u > 0 && u < 1 && v > 0 && v < 1) ? 0.01 * std::sin(2 * kPi * u * 2 * s / 1.7) * std::sin(2 * kPi * v * h / 1.3) : 0.0;
          return glm::vec3(x0 + u * (x1 - x0) + bump * nx, y0 + u * (y1 - y0) + bump * ny, v * h);
        });
      }
      mesh.Grid(across, across, [&](double u, double v) {  // roof, facing up
        return glm::vec3(cx - s + u * 2 * s, cy - s + v * 2 * s, h);
      });
    }
  }
  // The photographer's walk: along the four streets in x, then the four in y.
  std::vector<gf::Camera> photos;
  gf::ViewSettings photo_view;
  photo_view.width = 1280;
  photo_view.height = 960;
  const double street_length = 8 * kSite;
  for (long k = 0; k < cameras; ++k) {
    const double along = street_length * (k + 0.5) / cameras;
    const int street = static_cast<int>(along / kSite);
    const double t = along - street * kSite;
    const bool in_x = street < 4;
    const double line = 40.0 * (street % 4 + 1);
    const double x = in_x ? t : line, y = in_x ? line : t;
    const double heading = (in_x ? 0.0 : 90.0) + (k % 3 - 1) * 60.0;
    gf::Camera camera = gf::PoseCamera(gf::Pose{x, y, heading}, 1.6, photo_view);
    camera.name = "photo" + std::to_string(k);
    photos.push_back(camera);
  }
  try {
    gf::SceneSettings settings;
    settings.eye_height_m = 1.6;
    settings.bounds = {0.0, 0.0, kSite, kSite};
    const gf::Scene scene(gf::Mesh::FromTriangles(std::move(mesh.vertices), std::move(mesh.triangles), "town"),
                          std::move(photos), settings, "town");
    scene.Write(out);
    std::printf("wrote %s/scene.json: %zu faces (%.3f m cells), %zu cameras\n", out.c_str(), scene.GetMesh().FaceCount(),
                cell, scene.Cameras().size());
  } catch (const gf::Error& e) {
    std::fprintf(stderr, "guidefield_large_scene: %s\n", e.what());
    return 1;
  }
  return 0;
}
