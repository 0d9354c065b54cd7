#include "guidefield/planners/motion.h"

#include <cmath>
#include <limits>

#include <glm/vec3.hpp>
#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "guidefield/core/random.h"
#include "guidefield/sources/sampling.h"
#include "scene_fixtures.h"

namespace gf {
namespace {

constexpr double kPi = 3.14159265358979323846;

// test::MakeBoxRoom: the room [0, 4]³ (walls facing inward), bounds
// [0.2, 3.8]², a pillar over x, y ∈ [2.6, 3.0]; eye height 1.5 m.
class BoxRoomMotion : public ::testing::Test {
 protected:
  BoxRoomMotion()
      : scene_(test::MakeBoxRoom(4, {test::Omni(1, 1, 1.5)}, test::SmallViewSettings(8, 6, 70))),
        raycaster_(scene_.GetMesh()),
        motion_(scene_, raycaster_) {}

  // Distance from (x, y) at eye height to the nearest surface, along 16
  // horizontal directions.
  double Clearance(double x, double y) const {
    double nearest = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 16; ++i) {
      const double a = 2.0 * kPi * i / 16.0;
      const RayHit hit = raycaster_.Intersect({x, y, 1.5}, {std::cos(a), std::sin(a), 0.0});
      if (hit.face != kNoHit) nearest = std::min(nearest, hit.distance);
    }
    return nearest;
  }

  Scene scene_;
  Raycaster raycaster_;
  MotionModel motion_;
};

// Distance from (x, y) to the pillar's footprint [2.6, 3.0]².
double PillarDistance(double x, double y) {
  const double dx = std::max({2.6 - x, 0.0, x - 3.0});
  const double dy = std::max({2.6 - y, 0.0, y - 3.0});
  return std::hypot(dx, dy);
}

TEST_F(BoxRoomMotion, FreeMotionMovesExactly) {
  const MotionResult r = motion_.Step({1.0, 1.0, 0.0}, {1.0, 0.0, 0.0}, 0.1);
  EXPECT_NEAR(r.pose.x_m, 1.1, 1e-12);
  EXPECT_DOUBLE_EQ(r.pose.y_m, 1.0);
  EXPECT_DOUBLE_EQ(r.pose.theta_deg, 0.0);
  EXPECT_FALSE(r.blocked);
  EXPECT_NEAR(r.travelled_m, 0.1, 1e-12);
}

TEST_F(BoxRoomMotion, FreeDiagonalMotion) {
  const MotionResult r = motion_.Step({1.0, 1.0, 45.0}, {-0.6, 0.8, 0.0}, 0.5);
  EXPECT_NEAR(r.pose.x_m, 0.7, 1e-12);
  EXPECT_NEAR(r.pose.y_m, 1.4, 1e-12);
  EXPECT_FALSE(r.blocked);
  EXPECT_NEAR(r.travelled_m, 0.5, 1e-12);
}

TEST_F(BoxRoomMotion, StopsAtTheWall) {
  const double radius = motion_.Options().body_radius_m;
  const MotionResult r = motion_.Step({3.5, 1.0, 0.0}, {1.0, 0.0, 0.0}, 1.0);
  EXPECT_LE(r.pose.x_m, 4.0 - radius);
  EXPECT_GE(r.pose.x_m, 4.0 - radius - 0.01);
  EXPECT_DOUBLE_EQ(r.pose.y_m, 1.0);  // head-on: nothing to slide along
  EXPECT_TRUE(r.blocked);
  EXPECT_NEAR(r.travelled_m, r.pose.x_m - 3.5, 1e-12);
}

TEST_F(BoxRoomMotion, SlidesAlongTheWall) {
  const double radius = motion_.Options().body_radius_m;
  // 0.5 m along +x and +y: the wall x = 4 stops the body at x ≈ 3.8 after
  // 0.3 m of x, and the rest slides along it: the y part is kept in full.
  const MotionResult r = motion_.Step({3.5, 1.0, 0.0}, {1.0, 1.0, 0.0}, 0.5);
  EXPECT_LE(r.pose.x_m, 4.0 - radius);
  EXPECT_GE(r.pose.x_m, 4.0 - radius - 0.01);
  EXPECT_GT(r.pose.y_m - 1.0, 0.3);
  EXPECT_NEAR(r.pose.y_m, 1.5, 0.01);
  EXPECT_TRUE(r.blocked);
  // 0.3·√2 diagonally, then ≈ 0.2 along the wall.
  EXPECT_NEAR(r.travelled_m, 0.3 * std::sqrt(2.0) + 0.2, 0.01);
}

TEST_F(BoxRoomMotion, SlidesIntoACornerAndStops) {
  const double radius = motion_.Options().body_radius_m;
  const MotionResult r = motion_.Step({3.5, 3.4, 0.0}, {1.0, 1.0, 0.0}, 1.0);
  EXPECT_LE(r.pose.x_m, 4.0 - radius);
  EXPECT_LE(r.pose.y_m, 4.0 - radius);
  EXPECT_GE(r.pose.x_m, 4.0 - radius - 0.01);
  EXPECT_GE(r.pose.y_m, 4.0 - radius - 0.01);
  EXPECT_TRUE(r.blocked);
}

TEST_F(BoxRoomMotion, PillarBlocks) {
  const double radius = motion_.Options().body_radius_m;
  // Straight at the pillar's −x face (x = 2.6) from x = 2.0: without it the
  // walk would end at x = 3.5, beyond the pillar.
  const MotionResult r = motion_.Step({2.0, 2.8, 0.0}, {1.0, 0.0, 0.0}, 1.5);
  EXPECT_LE(r.pose.x_m, 2.6 - radius);
  EXPECT_GE(r.pose.x_m, 2.6 - radius - 0.01);
  EXPECT_DOUBLE_EQ(r.pose.y_m, 2.8);
  EXPECT_TRUE(r.blocked);
}

TEST_F(BoxRoomMotion, PillarSeenOnlyByASideRayStillBlocks) {
  const double radius = motion_.Options().body_radius_m;
  // The centre passes 0.1 m below the pillar (y = 2.5), the upper side of the
  // body does not.
  const MotionResult r = motion_.Step({2.0, 2.5, 0.0}, {1.0, 0.0, 0.0}, 1.5);
  EXPECT_LE(r.pose.x_m, 2.6 - radius);
  EXPECT_GE(r.pose.x_m, 2.6 - radius - 0.01);
  EXPECT_TRUE(r.blocked);
}

TEST_F(BoxRoomMotion, ConvexCornerBetweenTheRaysIsNotEntered) {
  const double radius = motion_.Options().body_radius_m;
  // Walk at 40.9° so that the pillar's corner (2.6, 2.6) passes 0.13 m left
  // of the centre line: between the centre ray and the left ray, which meet
  // the pillar's faces only beyond the corner.
  const double ux = 0.756, uy = 0.654, norm = std::hypot(ux, uy);
  const Velocity v{ux / norm, uy / norm, 0.0};
  Pose pose{2.6 - 0.5 * v.vx_mps + 0.13 * v.vy_mps, 2.6 - 0.5 * v.vy_mps - 0.13 * v.vx_mps, 0.0};
  double nearest = 1e9;
  bool blocked = false;
  for (int i = 0; i < 90; ++i) {
    const MotionResult r = motion_.Step(pose, v, 1.0 / 90.0);
    pose = r.pose;
    blocked = blocked || r.blocked;
    nearest = std::min(nearest, PillarDistance(pose.x_m, pose.y_m));
  }
  EXPECT_TRUE(blocked);
  EXPECT_GE(nearest, radius - 0.005);
  EXPECT_LT(nearest, radius + 0.02);  // it did walk up to the corner
}

TEST_F(BoxRoomMotion, ZeroVelocityOrZeroDtLeavesThePose) {
  const Pose from{1.25, 2.5, 123.0};
  for (const MotionResult& r : {motion_.Step(from, {}, 0.1), motion_.Step(from, {1.0, -1.0, 30.0}, 0.0)}) {
    EXPECT_EQ(r.pose.x_m, from.x_m);
    EXPECT_EQ(r.pose.y_m, from.y_m);
    EXPECT_EQ(r.pose.theta_deg, from.theta_deg);
    EXPECT_FALSE(r.blocked);
    EXPECT_EQ(r.travelled_m, 0.0);
  }
}

TEST_F(BoxRoomMotion, RotationWrapsAndIsNeverBlocked) {
  EXPECT_NEAR(motion_.Step({1.0, 1.0, 350.0}, {0.0, 0.0, 20.0}, 1.0).pose.theta_deg, 10.0, 1e-12);
  EXPECT_NEAR(motion_.Step({1.0, 1.0, 10.0}, {0.0, 0.0, -40.0}, 1.0).pose.theta_deg, 330.0, 1e-12);
  // Against the wall, the turn still happens in full.
  const MotionResult r = motion_.Step({3.5, 1.0, 0.0}, {1.0, 0.0, 90.0}, 1.0);
  EXPECT_TRUE(r.blocked);
  EXPECT_NEAR(r.pose.theta_deg, 90.0, 1e-12);
}

TEST_F(BoxRoomMotion, BoundsClampSetsBlocked) {
  // Bounds [1, 2]² well inside the walls: the bound x = 2 stops a walk
  // that the geometry would let through.
  SceneSettings settings = test::SmallViewSettings(8, 6, 70);
  Scene scene = test::MakeBoxRoom(4, {test::Omni(1, 1, 1.5)}, settings, /*with_pillar=*/false);
  SceneSettings tight = scene.Settings();
  tight.bounds = {1.0, 1.0, 2.0, 2.0};
  Scene tight_scene(scene.GetMesh(), scene.Cameras(), tight, "tight");
  Raycaster raycaster(tight_scene.GetMesh());
  MotionModel motion(tight_scene, raycaster);
  const MotionResult r = motion.Step({1.5, 1.5, 0.0}, {1.0, 0.0, 0.0}, 1.0);
  EXPECT_DOUBLE_EQ(r.pose.x_m, 2.0);
  EXPECT_DOUBLE_EQ(r.pose.y_m, 1.5);
  EXPECT_TRUE(r.blocked);
  EXPECT_NEAR(r.travelled_m, 0.5, 1e-12);
}

TEST_F(BoxRoomMotion, RandomWalkNeverEntersGeometry) {
  const double radius = motion_.Options().body_radius_m;
  const Bounds& bounds = scene_.Settings().bounds;
  SeededRandom random(20240607);
  Pose pose{1.0, 1.0, 0.0};
  int blocked = 0;
  for (int i = 0; i < 1000; ++i) {
    // Random velocities (up to 2 m/s) with a drift toward +x, +y, so that
    // the walk meets the pillar and then the walls of the far corner.
    const double speed = random.Uniform(0.0, 1.5);
    const double angle = random.Uniform(0.0, 2.0 * kPi);
    const Velocity v{speed * std::cos(angle) + 0.35, speed * std::sin(angle) + 0.35, random.Uniform(-90, 90)};
    const MotionResult r = motion_.Step(pose, v, 1.0 / 90.0);
    pose = r.pose;
    blocked += r.blocked ? 1 : 0;
    ASSERT_TRUE(std::isfinite(pose.x_m) && std::isfinite(pose.y_m) && std::isfinite(pose.theta_deg));
    ASSERT_TRUE(bounds.Contains(pose.x_m, pose.y_m)) << "step " << i << ": " << pose.x_m << ", " << pose.y_m;
    // Outside the footprint grown by the body radius (rounded at the corners,
    // as the body is round).
    ASSERT_GE(PillarDistance(pose.x_m, pose.y_m), radius - 0.01) << "step " << i << ": " << pose.x_m << ", "
                                                                 << pose.y_m;
    ASSERT_GE(Clearance(pose.x_m, pose.y_m), radius - 0.01) << "step " << i << ": " << pose.x_m << ", "
                                                           << pose.y_m;
  }
  EXPECT_GT(blocked, 10);  // the walk did meet walls, the pillar or the bounds
}

TEST(MotionOptions, Validate) {
  MotionOptions options;
  EXPECT_NO_THROW(options.Validate("opts"));
  options.body_radius_m = -0.1;
  EXPECT_THROW(options.Validate("opts"), InputError);
  options.body_radius_m = std::numeric_limits<double>::quiet_NaN();
  try {
    options.Validate("my motion");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("my motion"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("body_radius_m"), std::string::npos) << e.what();
  }
  options.body_radius_m = 0.2;
  options.skin_m = std::numeric_limits<double>::infinity();
  EXPECT_THROW(options.Validate("opts"), InputError);
}

TEST_F(BoxRoomMotion, RejectsNonFiniteInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(motion_.Step({nan, 1.0, 0.0}, {1.0, 0.0, 0.0}, 0.1), InputError);
  EXPECT_THROW(motion_.Step({1.0, 1.0, 0.0}, {nan, 0.0, 0.0}, 0.1), InputError);
  EXPECT_THROW(motion_.Step({1.0, 1.0, 0.0}, {1.0, 0.0, 0.0}, -0.1), InputError);
  MotionOptions bad;
  bad.skin_m = -1.0;
  EXPECT_THROW(MotionModel(scene_, raycaster_, bad), InputError);
}

TEST_F(BoxRoomMotion, NamesTheNonFiniteInputItRejects) {
  const double inf = std::numeric_limits<double>::infinity();
  // printf's %g of each component: "inf", "1", "0", "0.25".
  try {
    motion_.Step({inf, 1.0, 0.0}, {1.0, 0.0, 0.0}, 0.1);
    FAIL() << "no throw for an infinite pose";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "motion step: the pose must be finite, got (inf, 1, 0)");
  }
  try {
    motion_.Step({1.0, 1.0, 0.0}, {0.25, -inf, 0.0}, 0.1);
    FAIL() << "no throw for an infinite velocity";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "motion step: the velocity must be finite, got (0.25, -inf, 0)");
  }
}

}  // namespace
}  // namespace gf
