#include "guidefield/raycast/walkable.h"

#include <vector>

#include <gtest/gtest.h>

#include "scene_fixtures.h"

namespace gf {
namespace {

using test::AddBox;
using test::AddQuad;
using test::Omni;

// test::MakeBoxRoom: the room [0, 4]³, bounds [0.2, 3.8]², a pillar over
// x, y ∈ [2.6, 3.0] from floor to ceiling; eye height 1.5 m.
class BoxRoomWalkable : public ::testing::Test {
 protected:
  BoxRoomWalkable()
      : scene_(test::MakeBoxRoom(4, {Omni(1, 1, 1.5)}, test::SmallViewSettings(8, 6, 70))),
        raycaster_(scene_.GetMesh()) {}
  bool Walkable(double x, double y, WalkableOptions options = {}) const {
    return IsWalkable(scene_, raycaster_, x, y, options);
  }
  Scene scene_;
  Raycaster raycaster_;
};

TEST_F(BoxRoomWalkable, OpenFloorIsWalkable) {
  EXPECT_TRUE(Walkable(1.0, 1.0));
  EXPECT_TRUE(Walkable(2.0, 3.5));
  EXPECT_TRUE(Walkable(3.5, 2.0));
  EXPECT_TRUE(Walkable(2.4, 2.8));  // 0.2 m beside the pillar
}

TEST_F(BoxRoomWalkable, InsideThePillarIsNot) {
  EXPECT_FALSE(Walkable(2.8, 2.8));
  EXPECT_FALSE(Walkable(2.65, 2.95));
  // The ground check does not decide here (the pillar's bottom lies on the
  // floor), so it is the eye-inside-a-solid test, whatever the step.
  WalkableOptions high_step;
  high_step.max_step_m = 1.4;
  EXPECT_FALSE(Walkable(2.8, 2.8, high_step));
}

TEST_F(BoxRoomWalkable, OutsideTheBoundsIsNot) {
  EXPECT_FALSE(Walkable(5.0, 5.0));   // outside the room
  EXPECT_FALSE(Walkable(0.1, 1.0));   // inside the room, outside the bounds [0.2, 3.8]
  EXPECT_FALSE(Walkable(2.0, 3.85));
  EXPECT_TRUE(Walkable(0.2, 3.8));    // the bounds are inclusive
}

// A large floor with a 1 × 1 m block of the given height on it, its top at
// z = height over x, y ∈ [1, 2]; eye height 1.5 m. Nothing else: open sky.
Scene FloorWithBlock(float height) {
  std::vector<glm::vec3> v;
  std::vector<glm::uvec3> t;
  AddQuad(v, t, {-50, -50, 0}, {50, -50, 0}, {50, 50, 0}, {-50, 50, 0});
  AddBox(v, t, {1, 1, 0}, {2, 2, height});
  return Scene(Mesh::FromTriangles(v, t, "block"), {Omni(0, 0, 1.5)}, test::SmallViewSettings(8, 6, 70), "block");
}

TEST(Walkable, LowBoxNeedsAHighEnoughStep) {
  // The 0.5 m block: the ground below the eye is 0.5 m up, above a 0.3 m
  // step and below a 0.6 m one.
  const Scene scene = FloorWithBlock(0.5f);
  const Raycaster rc(scene.GetMesh());
  WalkableOptions low, high;
  low.max_step_m = 0.3;
  high.max_step_m = 0.6;
  EXPECT_FALSE(IsWalkable(scene, rc, 1.5, 1.5, low));
  EXPECT_TRUE(IsWalkable(scene, rc, 1.5, 1.5, high));
  EXPECT_FALSE(IsWalkable(scene, rc, 1.5, 1.5));  // the default step is 0.3 m
  // Beside the block the floor is at 0.
  EXPECT_TRUE(IsWalkable(scene, rc, 3.0, 3.0, low));
  EXPECT_TRUE(IsWalkable(scene, rc, 0.5, 1.5, low));
}

TEST(Walkable, KerbBelowTheStepIsWalkable) {
  const Scene scene = FloorWithBlock(0.2f);
  const Raycaster rc(scene.GetMesh());
  EXPECT_TRUE(IsWalkable(scene, rc, 1.5, 1.5));  // 0.2 m < 0.3 m
}

TEST(Walkable, InsideASolidThatReachesBelowTheFloorIsNot) {
  // No floor; a closed box from z = −1 to 3 around the eye. The ground ray
  // meets the box's bottom 2.5 m down (no step problem), but every ray from
  // the eye meets a face from behind.
  std::vector<glm::vec3> v;
  std::vector<glm::uvec3> t;
  AddBox(v, t, {0, 0, -1}, {2, 2, 3});
  const Scene scene(Mesh::FromTriangles(v, t, "solid"), {Omni(5, 5, 1.5)}, test::SmallViewSettings(8, 6, 70),
                    "solid");
  const Raycaster rc(scene.GetMesh());
  EXPECT_FALSE(IsWalkable(scene, rc, 1.0, 1.0));
  EXPECT_FALSE(IsWalkable(scene, rc, 0.3, 1.7));
  EXPECT_TRUE(IsWalkable(scene, rc, 3.0, 1.0));  // beside it, in the open
}

TEST(Walkable, InsideAnInwardFacingRoomIsWalkable) {
  // The room's walls face inward: from inside, rays meet their fronts.
  const Scene scene = test::MakeBoxRoom(2, {Omni(1, 1, 1.5)}, test::SmallViewSettings(8, 6, 70), false);
  const Raycaster rc(scene.GetMesh());
  for (double x : {0.5, 1.3, 2.0, 2.8, 3.5}) {
    for (double y : {0.5, 2.0, 3.5}) EXPECT_TRUE(IsWalkable(scene, rc, x, y)) << x << "," << y;
  }
}

}  // namespace
}  // namespace gf
