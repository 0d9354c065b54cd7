#include "guidefield/raycast/raycaster.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "test_util.h"

#include "scene_fixtures.h"

namespace gf {
namespace {

// One big triangle in the plane x = 2, facing −x (towards the origin): it
// covers y ∈ [−30, 30] at z = −30 and narrows to y = 0 at z = 64.5, so a
// neighbourhood of (2, 0, 0) well beyond a 90° view from the origin.
Mesh BigWall() {
  return Mesh::FromTriangles({{2, -30, -30}, {2, 30, -30}, {2, 0, 64.5}}, {{0, 2, 1}}, "wall");
}

ViewSettings View(int width, int height, double fov_deg) {
  ViewSettings view;
  view.width = width;
  view.height = height;
  view.fov_deg = fov_deg;
  return view;
}

TEST(RaycasterIntersect, HitsTheWallAtTwoMetres) {
  const Mesh mesh = BigWall();
  ASSERT_NEAR(mesh.FaceNormals()[0].x, -1.0, 1e-12);
  const Raycaster rc(mesh);
  const RayHit hit = rc.Intersect({0, 0, 0}, {1, 0, 0});
  EXPECT_EQ(hit.face, 0u);
  EXPECT_NEAR(hit.distance, 2.0, 1e-5);
}

TEST(RaycasterIntersect, MissesBehindTheOrigin) {
  const Raycaster rc(BigWall());
  const RayHit hit = rc.Intersect({0, 0, 0}, {-1, 0, 0});
  EXPECT_EQ(hit.face, kNoHit);
}

TEST(RaycasterIntersect, DistanceIsInMetresForAnUnnormalisedDirection) {
  const Raycaster rc(BigWall());
  const RayHit hit = rc.Intersect({0, 0, 0}, {5, 0, 0});
  EXPECT_EQ(hit.face, 0u);
  EXPECT_NEAR(hit.distance, 2.0, 1e-5);  // not the ray parameter 0.4
  // Diagonal in x–y: meets x = 2 at (2, 2, 0), 2√2 m away.
  const RayHit diagonal = rc.Intersect({0, 0, 0}, {3, 3, 0});
  EXPECT_EQ(diagonal.face, 0u);
  EXPECT_NEAR(diagonal.distance, 2.0 * std::sqrt(2.0), 1e-5);
  // From (−1, 1, 2) along (3, 0, 4) (length 5): x = 2 is reached after
  // 3/0.6 = 5 m, at (2, 1, 6), inside the triangle.
  const RayHit slanted = rc.Intersect({-1, 1, 2}, {3, 0, 4});
  EXPECT_EQ(slanted.face, 0u);
  EXPECT_NEAR(slanted.distance, 5.0, 1e-5);
}

TEST(RaycasterIntersect, BackFacesAreHitToo) {
  // The walkability test relies on seeing faces from behind.
  const Raycaster rc(BigWall());
  const RayHit hit = rc.Intersect({4, 0, 0}, {-1, 0, 0});
  EXPECT_EQ(hit.face, 0u);
  EXPECT_NEAR(hit.distance, 2.0, 1e-5);
}

TEST(RaycasterIntersect, MaxDistanceAndZeroDirection) {
  const Raycaster rc(BigWall());
  EXPECT_EQ(rc.Intersect({0, 0, 0}, {1, 0, 0}, 1.9).face, kNoHit);
  EXPECT_EQ(rc.Intersect({0, 0, 0}, {1, 0, 0}, 2.1).face, 0u);
  EXPECT_EQ(rc.Intersect({0, 0, 0}, {0, 0, 0}).face, kNoHit);
}

TEST(RaycasterIntersect, NearestOfTwoFacesWins) {
  // Face 0: the big wall at x = 2. Face 1: a small triangle at x = 1 around
  // the +x axis, also facing −x.
  const Mesh mesh = Mesh::FromTriangles({{2, -30, -30}, {2, 30, -30}, {2, 0, 64.5}, {1, -1, -1}, {1, 1, -1}, {1, 0, 2}},
                                        {{0, 2, 1}, {3, 5, 4}});
  const Raycaster rc(mesh);
  const RayHit near_hit = rc.Intersect({0, 0, 0}, {1, 0, 0});
  EXPECT_EQ(near_hit.face, 1u);
  EXPECT_NEAR(near_hit.distance, 1.0, 1e-5);
  // Past the small one (starting at x = 1.5) only the wall is left.
  const RayHit far_hit = rc.Intersect({1.5, 0, 0}, {1, 0, 0});
  EXPECT_EQ(far_hit.face, 0u);
  EXPECT_NEAR(far_hit.distance, 0.5, 1e-5);
  // Beside the small one (y = 1.5 > its half-width) the wall is hit.
  EXPECT_EQ(rc.Intersect({0, 1.5, 0}, {1, 0, 0}).face, 0u);
}

TEST(RaycasterOccluded, MaxDistanceDecides) {
  const Raycaster rc(BigWall());
  EXPECT_FALSE(rc.Occluded({0, 0, 0}, {1, 0, 0}, 1.9));
  EXPECT_TRUE(rc.Occluded({0, 0, 0}, {1, 0, 0}, 2.1));
  EXPECT_FALSE(rc.Occluded({0, 0, 0}, {-1, 0, 0}, 100.0));
}

TEST(RaycasterOccluded16, ValidLanesByDistanceInvalidLanesZero) {
  const Raycaster rc(BigWall());
  glm::dvec3 origins[16], directions[16];
  double max_distances[16];
  int valid[16];
  std::uint8_t occluded[16];
  for (int lane = 0; lane < 16; ++lane) {
    origins[lane] = {0.0, 0.1 * lane, 0.0};
    directions[lane] = {1.0, 0.0, 0.0};
    valid[lane] = lane % 2 == 0 ? 1 : 0;
    // Valid lanes alternate short (1.9) and long (2.1); invalid lanes would
    // be occluded if they were cast.
    max_distances[lane] = valid[lane] ? (lane % 4 == 0 ? 1.9 : 2.1) : 100.0;
    occluded[lane] = 7;
  }
  directions[14] = {-1.0, 0.0, 0.0};  // valid, long, but away from the wall
  rc.Occluded16(origins, directions, max_distances, valid, occluded);
  for (int lane = 0; lane < 16; ++lane) {
    const int expected = (valid[lane] && lane % 4 == 2 && lane != 14) ? 1 : 0;
    EXPECT_EQ(occluded[lane], expected) << "lane " << lane;
  }
}

TEST(RaycasterCastView, FacingTheWallEveryPixelHitsIt) {
  const Raycaster rc(BigWall());
  const ViewFrame frame = MakeViewFrame({0, 0, 0}, 0.0, View(8, 8, 70));
  std::vector<std::uint32_t> ids(64, 12345u);
  rc.CastView(frame, ids.data());
  for (int p = 0; p < 64; ++p) EXPECT_EQ(ids[p], 0u) << "pixel " << p;
}

TEST(RaycasterCastView, FacingAwayEveryPixelIsNoHit) {
  const Raycaster rc(BigWall());
  const ViewFrame frame = MakeViewFrame({0, 0, 180}, 0.0, View(8, 8, 70));
  std::vector<std::uint32_t> ids(64, 12345u);
  rc.CastView(frame, ids.data());
  for (int p = 0; p < 64; ++p) EXPECT_EQ(ids[p], kNoHit) << "pixel " << p;
}

TEST(RaycasterCastView, PartialTilesWriteExactlyThePixels) {
  // 6 × 5 is not a multiple of the 4 × 4 tile: every pixel is written and
  // nothing past the end.
  const Raycaster rc(BigWall());
  const ViewFrame frame = MakeViewFrame({0, 0, 0}, 0.0, View(6, 5, 60));
  EXPECT_EQ(Raycaster::TileRows(5), 2);
  std::vector<std::uint32_t> ids(30 + 16, 12345u);
  rc.CastView(frame, ids.data());
  for (int p = 0; p < 30; ++p) EXPECT_EQ(ids[p], 0u) << "pixel " << p;
  for (int p = 30; p < 46; ++p) EXPECT_EQ(ids[p], 12345u) << "past the end " << p;
}

TEST(RaycasterCastView, TileRowRangeWritesOnlyItsRows) {
  const Raycaster rc(BigWall());
  const ViewFrame frame = MakeViewFrame({0, 0, 0}, 0.0, View(8, 12, 70));
  std::vector<std::uint32_t> ids(96, 12345u);
  rc.CastTileRows(frame, 1, 2, ids.data());  // pixel rows 4..7
  for (int j = 0; j < 12; ++j) {
    for (int i = 0; i < 8; ++i) {
      EXPECT_EQ(ids[j * 8 + i], (j >= 4 && j < 8) ? 0u : 12345u) << i << "," << j;
    }
  }
}

using test::RayTriangle;

// The nearest hit of any face of `mesh` along o + t·d, by brute force.
double NearestHit(const Mesh& mesh, const glm::dvec3& o, const glm::dvec3& d) {
  double best = INFINITY;
  for (std::size_t k = 0; k < mesh.FaceCount(); ++k) {
    const glm::uvec3 tri = mesh.Triangles()[k];
    const auto t = RayTriangle(o, d, glm::dvec3(mesh.Vertices()[tri.x]), glm::dvec3(mesh.Vertices()[tri.y]),
                               glm::dvec3(mesh.Vertices()[tri.z]));
    if (t) best = std::min(best, *t);
  }
  return best;
}

TEST(RaycasterOccluded16, AgreesWithBruteForceAndWithOccluded) {
  // A box [1, 2]² × [0, 1] seen from (0.2, 0.3, 0.5): horizontal rays at
  // angles in (0.371, 1.131) rad meet it (the corners (2, 1) and (1, 2));
  // the lanes fan from 0.28 to 1.18 rad, none within 0.01 rad of a corner.
  std::vector<glm::vec3> v;
  std::vector<glm::uvec3> t;
  test::AddBox(v, t, {1, 1, 0}, {2, 2, 1});
  const Mesh mesh = Mesh::FromTriangles(v, t);
  const Raycaster rc(mesh);
  glm::dvec3 origins[16], directions[16];
  double max_distances[16];
  int valid[16];
  std::uint8_t occluded[16];
  for (int lane = 0; lane < 16; ++lane) {
    const double angle = 0.28 + 0.06 * lane;
    origins[lane] = {0.2, 0.3, 0.5};
    directions[lane] = {std::cos(angle), std::sin(angle), 0.0};
    max_distances[lane] = lane % 2 == 0 ? 1.0 + 0.1 * lane : 3.0;
    valid[lane] = 1;
  }
  rc.Occluded16(origins, directions, max_distances, valid, occluded);
  int hits = 0;
  for (int lane = 0; lane < 16; ++lane) {
    const double t_hit = NearestHit(mesh, origins[lane], directions[lane]);
    ASSERT_GT(std::fabs(t_hit - max_distances[lane]), 1e-3) << "lane " << lane << " is too close to call";
    const bool expected = t_hit < max_distances[lane];
    EXPECT_EQ(occluded[lane], expected ? 1 : 0) << "lane " << lane << ", hit at " << t_hit;
    EXPECT_EQ(rc.Occluded(origins[lane], directions[lane], max_distances[lane]), expected) << "lane " << lane;
    hits += expected;
  }
  // Both outcomes occur, so neither "always 0" nor "always 1" passes.
  EXPECT_GT(hits, 0);
  EXPECT_LT(hits, 16);
}

TEST(RaycasterCastView, MatchesBruteForceInABoxRoom) {
  // Every pixel's face must be at the brute-force nearest distance (a ray
  // through a shared edge may report either neighbour, both at that distance).
  // Both the default (non-robust) view cast and the robust one.
  const Scene scene = test::MakeBoxRoom(3, {test::Omni(1, 1, 1.5)}, test::SmallViewSettings(20, 15, 80));
  const Mesh& mesh = scene.GetMesh();
  RaycasterOptions robust;
  robust.robust_view_cast = true;
  const Raycaster plain_rc(mesh), robust_rc(mesh, robust);
  for (const Raycaster* const caster : {&plain_rc, &robust_rc}) {
    const Raycaster& rc = *caster;
    for (const Pose pose : {Pose{1.0, 1.0, 30.0}, Pose{2.0, 2.0, 225.0}, Pose{3.5, 1.0, 100.0}}) {
      const ViewFrame frame = MakeViewFrame(pose, 1.5, scene.Settings().view);
      std::vector<std::uint32_t> ids(20 * 15, 12345u);
      rc.CastView(frame, ids.data());
      for (int j = 0; j < 15; ++j) {
        for (int i = 0; i < 20; ++i) {
          const glm::dvec3 d = frame.PixelDirection(i, j);
          const double best = NearestHit(mesh, frame.eye, d);
          ASSERT_TRUE(std::isfinite(best));  // a closed room: every ray hits something
          const std::uint32_t face = ids[j * 20 + i];
          ASSERT_LT(face, mesh.FaceCount()) << i << "," << j;
          const glm::uvec3 tri = mesh.Triangles()[face];
          // Widen the triangle a hair so that an edge hit in float still counts.
          const glm::dvec3 a(mesh.Vertices()[tri.x]), b(mesh.Vertices()[tri.y]), c(mesh.Vertices()[tri.z]);
          const glm::dvec3 centre = (a + b + c) / 3.0;
          const auto t = RayTriangle(frame.eye, d, centre + (a - centre) * 1.001, centre + (b - centre) * 1.001,
                                     centre + (c - centre) * 1.001);
          ASSERT_TRUE(t.has_value()) << "pixel " << i << "," << j << " reports a face its ray does not cross";
          EXPECT_NEAR(*t, best, 1e-4 * best) << i << "," << j;
        }
      }
    }
  }
}

TEST(RaycasterCastView, AnyTileRowSplitGivesTheSameBits) {
  // The thread split hands out tile rows in any grouping and order: casting
  // them one by one, backwards, must give the whole view's ids and depths
  // bit for bit (a width and height that leave partial tiles).
  const Scene scene = test::MakeBoxRoom(3, {test::Omni(1, 1, 1.5)}, test::SmallViewSettings(22, 17, 80));
  const Raycaster rc(scene.GetMesh());
  const ViewFrame frame = MakeViewFrame({1.2, 0.7, 40.0}, 1.5, scene.Settings().view);
  const std::size_t n = 22 * 17;
  std::vector<std::uint32_t> whole(n), split(n, 12345u);
  std::vector<float> whole_depth(n), split_depth(n, -1.0f);
  rc.CastView(frame, whole.data(), whole_depth.data());
  for (int row = Raycaster::TileRows(17) - 1; row >= 0; --row) {
    rc.CastTileRows(frame, row, row + 1, split.data(), split_depth.data());
  }
  EXPECT_EQ(whole, split);
  EXPECT_EQ(0, std::memcmp(whole_depth.data(), split_depth.data(), n * sizeof(float)));
  for (std::size_t p = 0; p < n; ++p) EXPECT_NE(whole[p], kNoHit) << p;  // a closed room
}

}  // namespace
TEST(RaycasterCastView, DepthsAreTheForwardDistanceToTheHit) {
  // The wall is the plane x = 2 and the view looks along +x, so every
  // pixel's hit has depth f·(X − eye) = 2 m whatever its direction; facing
  // away, every depth is +inf.
  const Raycaster rc(BigWall());
  const ViewFrame frame = MakeViewFrame({0, 0, 0}, 0.0, View(8, 8, 70));
  std::vector<std::uint32_t> ids(64, 12345u);
  std::vector<float> depths(64, -1.0f);
  rc.CastView(frame, ids.data(), depths.data());
  for (int p = 0; p < 64; ++p) EXPECT_NEAR(depths[p], 2.0f, 1e-5f) << "pixel " << p;
  const ViewFrame away = MakeViewFrame({0, 0, 180}, 0.0, View(8, 8, 70));
  rc.CastView(away, ids.data(), depths.data());
  for (int p = 0; p < 64; ++p) EXPECT_TRUE(std::isinf(depths[p]) && depths[p] > 0) << "pixel " << p;
}

TEST(RaycasterGuard, RaysEmbreeWouldAbortOnHitNothingAndOccludeNothing) {
  // Debian's Embree aborts the process on such rays; here they must come
  // back as misses (the test would die otherwise).
  const Raycaster rc(BigWall());
  const double nan = std::nan("");
  const double huge = 1.9e18;
  for (const glm::dvec3& origin : {glm::dvec3(huge, 0, 0), glm::dvec3(0, nan, 0), glm::dvec3(0, 0, -1e19)}) {
    EXPECT_EQ(rc.Intersect(origin, {1, 0, 0}).face, kNoHit);
    EXPECT_FALSE(rc.Occluded(origin, {1, 0, 0}, 10.0));
  }
  EXPECT_EQ(rc.Intersect({0, 0, 0}, {1, nan, 0}).face, kNoHit);
  EXPECT_EQ(rc.Intersect({0, 0, 0}, {1, 0, 0}, nan).face, kNoHit);
  EXPECT_FALSE(rc.Occluded({0, 0, 0}, {1, 0, 0}, nan));
  // A packet: lane 0 is a good ray (the wall is 2 m away), the others are not.
  glm::dvec3 origins[16], directions[16];
  double distances[16];
  int valid[16];
  std::uint8_t occluded[16];
  for (int lane = 0; lane < 16; ++lane) {
    origins[lane] = lane % 3 == 1 ? glm::dvec3(huge, 0, 0) : glm::dvec3(0.0);
    directions[lane] = lane % 3 == 2 ? glm::dvec3(nan, 0, 0) : glm::dvec3(1, 0, 0);
    distances[lane] = lane == 0 ? 10.0 : (lane % 3 == 0 ? nan : 10.0);
    valid[lane] = 1;
  }
  rc.Occluded16(origins, directions, distances, valid, occluded);
  EXPECT_EQ(occluded[0], 1);
  for (int lane = 1; lane < 16; ++lane) EXPECT_EQ(occluded[lane], 0) << lane;
  // A view from beyond the guard: every pixel a miss.
  ViewFrame frame = MakeViewFrame(Pose{0, 0, 0}, 0.0, View(8, 4, 90));
  frame.eye.x = huge;
  std::vector<std::uint32_t> ids(8 * 4, 0u);
  std::vector<float> depths(8 * 4, 0.0f);
  rc.CastView(frame, ids.data(), depths.data());
  for (std::size_t p = 0; p < ids.size(); ++p) {
    EXPECT_EQ(ids[p], kNoHit);
    EXPECT_EQ(depths[p], std::numeric_limits<float>::infinity());
  }
}

}  // namespace gf
