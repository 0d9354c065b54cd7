#include "guidefield/scene/simplify.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "scene_fixtures.h"

namespace gf {
namespace {

// A 10 × 10 m height field z = height(x, y) on an n × n grid of squares.
Scene HeightField(int n, const std::function<double(double, double)>& height) {
  std::vector<glm::vec3> vertices;
  std::vector<glm::uvec3> triangles;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const double x = 10.0 * i / n, y = 10.0 * j / n;
      vertices.emplace_back(x, y, height(x, y));
    }
  }
  const auto index = [n](int i, int j) { return static_cast<unsigned>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      triangles.push_back({index(i, j), index(i + 1, j), index(i + 1, j + 1)});
      triangles.push_back({index(i, j), index(i + 1, j + 1), index(i, j + 1)});
    }
  }
  SceneSettings settings;
  settings.bounds = {2.0, 2.0, 8.0, 8.0};
  settings.eye_height_m = 1.5;
  return Scene(Mesh::FromTriangles(std::move(vertices), std::move(triangles), "height field"),
               {test::Omni(5.0, 5.0, 1.5)}, settings, "height field");
}

double TotalArea(const Mesh& mesh) {
  double area = 0.0;
  for (double a : mesh.FaceAreas()) area += a;
  return area;
}

// z of the simplified surface above (x, y): the triangle whose projection
// holds the point, by brute force.
double SurfaceHeight(const Mesh& mesh, double x, double y) {
  for (const glm::uvec3& t : mesh.Triangles()) {
    const glm::dvec3 a(mesh.Vertices()[t[0]]), b(mesh.Vertices()[t[1]]), c(mesh.Vertices()[t[2]]);
    const double det = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
    if (std::fabs(det) < 1e-15) continue;
    const double u = ((x - a.x) * (c.y - a.y) - (c.x - a.x) * (y - a.y)) / det;
    const double v = ((b.x - a.x) * (y - a.y) - (x - a.x) * (b.y - a.y)) / det;
    constexpr double kSlack = 1e-7;
    if (u >= -kSlack && v >= -kSlack && u + v <= 1.0 + kSlack) return a.z + u * (b.z - a.z) + v * (c.z - a.z);
  }
  ADD_FAILURE() << "no simplified face above (" << x << ", " << y << ")";
  return 0.0;
}

TEST(SimplifyForField, CentralPixelAngleIsTheCentralPixelsWidth) {
  ViewSettings view;  // 160 × 120, 70° horizontal
  EXPECT_NEAR(CentralPixelAngle(view), 2.0 * std::tan(35.0 * M_PI / 180.0) / 160.0, 1e-15);
  view.fov_axis = FovAxis::kVertical;  // the same 70° across 120 rows: 160/120 as wide per unit height
  EXPECT_NEAR(CentralPixelAngle(view), 2.0 * std::tan(35.0 * M_PI / 180.0) * (160.0 / 120.0) / 160.0, 1e-15);
}

TEST(SimplifyForField, AFlatFloorBecomesAFewFacesWithItsOutlineKept) {
  const Scene scene = HeightField(60, [](double, double) { return 0.0; });
  SimplifyReport report;
  SimplifyOptions unbounded_edges;
  unbounded_edges.max_edge_pixels = 0.0;
  const Mesh simplified = SimplifyForField(scene, unbounded_edges, &report);
  EXPECT_EQ(report.faces_before, 7200u);
  EXPECT_EQ(report.faces_after, simplified.FaceCount());
  EXPECT_LE(simplified.FaceCount(), 50u);
  EXPECT_NEAR(TotalArea(simplified), 100.0, 1e-6);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(simplified.BoundsMin()[axis], 0.0, 1e-6);
    EXPECT_NEAR(simplified.BoundsMax()[axis], axis < 2 ? 10.0 : 0.0, 1e-6);
  }
  // The bound at the floor below the walkable box: half the central pixel's
  // footprint 1.5 m away.
  EXPECT_NEAR(report.nearest_error_bound_m, 0.5 * CentralPixelAngle(ViewSettings()) * 1.5, 1e-9);
}

TEST(SimplifyForField, DetailAboveTheFootprintStaysAndDetailBelowItGoes) {
  // The bound at the floor is about 6.6 mm (0.5 × 8.75 mrad × 1.5 m).
  const auto bump = [](double height_m) {
    return [height_m](double x, double y) { return height_m * std::exp(-((x - 5) * (x - 5) + (y - 5) * (y - 5))); };
  };
  const Scene tall = HeightField(60, bump(0.2));
  const Mesh kept = SimplifyForField(tall, SimplifyOptions());
  double top = 0.0;
  for (const glm::vec3& v : kept.Vertices()) top = std::max(top, static_cast<double>(v.z));
  EXPECT_NEAR(top, 0.2, 1e-6);  // the bump's peak vertex survives
  EXPECT_GT(kept.FaceCount(), 100u);
  // Every original vertex within the bound of the simplified surface, with
  // the bound taken where it is smallest on the bump (its peak is nearest
  // the eye, 1.3 m away).
  const double bound_m = 0.5 * CentralPixelAngle(ViewSettings()) * 1.3;
  double worst = 0.0;
  for (const glm::vec3& v : tall.GetMesh().Vertices()) {
    worst = std::max(worst, std::fabs(SurfaceHeight(kept, v.x, v.y) - v.z));
  }
  EXPECT_LE(worst, bound_m);

  const Scene low = HeightField(60, bump(0.0005));
  SimplifyOptions unbounded_edges;
  unbounded_edges.max_edge_pixels = 0.0;
  EXPECT_LE(SimplifyForField(low, unbounded_edges).FaceCount(), 50u);
}

TEST(SimplifyForField, EdgesStayWithinTheirBoundInPixelFootprints) {
  const Scene scene = HeightField(60, [](double, double) { return 0.0; });
  SimplifyOptions options;
  options.max_edge_pixels = 8.0;
  const Mesh bounded = SimplifyForField(scene, options);
  SimplifyOptions unbounded_edges;
  unbounded_edges.max_edge_pixels = 0.0;
  EXPECT_GT(bounded.FaceCount(), SimplifyForField(scene, unbounded_edges).FaceCount());
  const double pixel = CentralPixelAngle(ViewSettings());
  // The distance from a point to the nearest eye position: the box
  // [2, 8]² at 1.5 m, by its definition.
  const auto eye_distance = [](const glm::dvec3& p) {
    const double dx = std::max({2.0 - p.x, 0.0, p.x - 8.0}), dy = std::max({2.0 - p.y, 0.0, p.y - 8.0});
    return std::sqrt(dx * dx + dy * dy + (p.z - 1.5) * (p.z - 1.5));
  };
  for (const glm::uvec3& t : bounded.Triangles()) {
    for (int c = 0; c < 3; ++c) {
      const glm::dvec3 a(bounded.Vertices()[t[c]]), b(bounded.Vertices()[t[(c + 1) % 3]]);
      // Edges of the original grid (1/6 m) are never collapsed into longer
      // ones beyond the bound; those already longer stay as they were.
      const double allowed = std::max(8.0 * pixel * eye_distance(0.5 * (a + b)), 10.0 / 60.0 * std::sqrt(2.0));
      EXPECT_LE(glm::length(a - b), allowed * (1 + 1e-5));
    }
  }
}

TEST(SimplifyForField, OptionsOutOfRangeAreRefused) {
  const Scene scene = HeightField(4, [](double, double) { return 0.0; });
  SimplifyOptions options;
  options.footprint_fraction = 0.0;
  EXPECT_THROW(SimplifyForField(scene, options), InputError);
  options = SimplifyOptions();
  options.max_normal_deviation_deg = std::nan("");
  EXPECT_THROW(SimplifyForField(scene, options), InputError);
  options = SimplifyOptions();
  options.max_edge_pixels = 0.5;  // 0 (unbounded) or at least a pixel
  EXPECT_THROW(SimplifyForField(scene, options), InputError);
}

}  // namespace
}  // namespace gf
