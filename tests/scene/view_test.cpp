#include "guidefield/scene/view.h"

#include <cmath>
#include <limits>
#include <string>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "guidefield/core/error.h"

namespace gf {
namespace {

constexpr double kPi = 3.14159265358979323846;

void ExpectVecNear(const glm::dvec3& actual, const glm::dvec3& expected, double tolerance) {
  EXPECT_NEAR(actual.x, expected.x, tolerance);
  EXPECT_NEAR(actual.y, expected.y, tolerance);
  EXPECT_NEAR(actual.z, expected.z, tolerance);
}

ViewSettings View(int width, int height, double fov_deg, FovAxis axis = FovAxis::kHorizontal) {
  ViewSettings view;
  view.width = width;
  view.height = height;
  view.fov_deg = fov_deg;
  view.fov_axis = axis;
  return view;
}

TEST(ViewFrame, ThetaZeroLooksAlongPlusX) {
  const ViewFrame f = MakeViewFrame({1.25, -3.5, 0.0}, 1.5, View(160, 120, 70));
  ExpectVecNear(f.eye, {1.25, -3.5, 1.5}, 0.0);
  ExpectVecNear(f.forward, {1, 0, 0}, 1e-15);
  ExpectVecNear(f.right, {0, -1, 0}, 1e-15);
  ExpectVecNear(f.up, {0, 0, 1}, 0.0);
  EXPECT_EQ(f.width, 160);
  EXPECT_EQ(f.height, 120);
}

TEST(ViewFrame, Theta90LooksAlongPlusY) {
  const ViewFrame f = MakeViewFrame({0, 0, 90.0}, 1.5, View(160, 120, 70));
  ExpectVecNear(f.forward, {0, 1, 0}, 1e-15);
  ExpectVecNear(f.right, {1, 0, 0}, 1e-15);
  ExpectVecNear(f.up, {0, 0, 1}, 0.0);
}

TEST(ViewFrame, Theta180And270AndNegative) {
  ExpectVecNear(MakeViewFrame({0, 0, 180.0}, 1.5, View(4, 3, 70)).forward, {-1, 0, 0}, 1e-15);
  ExpectVecNear(MakeViewFrame({0, 0, 180.0}, 1.5, View(4, 3, 70)).right, {0, 1, 0}, 1e-15);
  ExpectVecNear(MakeViewFrame({0, 0, 270.0}, 1.5, View(4, 3, 70)).forward, {0, -1, 0}, 1e-15);
  ExpectVecNear(MakeViewFrame({0, 0, -90.0}, 1.5, View(4, 3, 70)).forward, {0, -1, 0}, 1e-15);
  ExpectVecNear(MakeViewFrame({0, 0, 405.0}, 1.5, View(4, 3, 70)).forward,
                {std::sqrt(0.5), std::sqrt(0.5), 0}, 1e-15);
}

TEST(ViewFrame, FrameIsRightHandedAndOrthonormal) {
  for (double theta : {0.0, 17.0, 123.4, 250.0, 359.9}) {
    const ViewFrame f = MakeViewFrame({0, 0, theta}, 1.5, View(8, 6, 70));
    EXPECT_NEAR(glm::length(f.forward), 1.0, 1e-15);
    EXPECT_NEAR(glm::length(f.right), 1.0, 1e-15);
    EXPECT_NEAR(glm::dot(f.forward, f.right), 0.0, 1e-15);
    // right × forward = up (x right, y forward, z up).
    ExpectVecNear(glm::cross(f.right, f.forward), f.up, 1e-15);
    // θ counter-clockwise from +x.
    EXPECT_NEAR(std::atan2(f.forward.y, f.forward.x), std::remainder(theta, 360.0) * kPi / 180.0, 1e-12);
  }
}

TEST(ViewFrame, TwoByTwoAt90DegreesByHand) {
  // t_x = tan 45° = 1, aspect 1 so t_y = 1. Pixel (0, 0):
  //   a = ((0 + ½)/2·2 − 1)·1 = −½,  b = (1 − (0 + ½)/2·2)·1 = ½.
  const ViewFrame f = MakeViewFrame({0, 0, 0.0}, 1.5, View(2, 2, 90));
  EXPECT_NEAR(f.half_extent_x, 1.0, 1e-15);
  EXPECT_NEAR(f.half_extent_y, 1.0, 1e-15);
  ExpectVecNear(f.PixelDirection(0, 0), f.forward - 0.5 * f.right + 0.5 * f.up, 1e-15);
  // At θ = 0: f = (1, 0, 0), r = (0, −1, 0), so (1, 0.5, 0.5): up and to the left (+y).
  ExpectVecNear(f.PixelDirection(0, 0), {1.0, 0.5, 0.5}, 1e-15);
  ExpectVecNear(f.PixelDirection(1, 0), {1.0, -0.5, 0.5}, 1e-15);
  ExpectVecNear(f.PixelDirection(0, 1), {1.0, 0.5, -0.5}, 1e-15);
  ExpectVecNear(f.PixelDirection(1, 1), {1.0, -0.5, -0.5}, 1e-15);
}

TEST(ViewFrame, CentrePixelOfAnOddViewLooksStraightAhead) {
  const ViewFrame f = MakeViewFrame({0, 0, 30.0}, 1.5, View(3, 5, 70));
  ExpectVecNear(f.PixelDirection(1, 2), f.forward, 1e-15);
}

TEST(ViewFrame, HorizontalFovFourByThree) {
  // Horizontal: t_x = tan(35°), t_y = t_x · 3/4.
  const ViewFrame f = MakeViewFrame({0, 0, 0.0}, 1.5, View(160, 120, 70));
  const double t = std::tan(35.0 * kPi / 180.0);
  EXPECT_NEAR(f.half_extent_x, t, 1e-15);
  EXPECT_NEAR(f.half_extent_y, t * 3.0 / 4.0, 1e-15);
  // The left edge of pixel column 0 (i = −½) is at exactly 35° from forward:
  // a = ((−½ + ½)/W·2 − 1)·t_x = −t_x. The pixel centre is half a pixel in:
  // a = (1/160 − 1)·t_x.
  const glm::dvec3 d = f.PixelDirection(0, 60);
  EXPECT_NEAR(d.y, (1.0 - 1.0 / 160.0) * t, 1e-15);  // left is +y at θ = 0
}

TEST(ViewFrame, VerticalFovFourByThree) {
  // Vertical, 4:3: t_y = tan(fov/2) and t_x = t_y · 4/3.
  const ViewFrame f = MakeViewFrame({0, 0, 0.0}, 1.5, View(8, 6, 60, FovAxis::kVertical));
  const double t = std::tan(30.0 * kPi / 180.0);
  EXPECT_NEAR(f.half_extent_y, t, 1e-15);
  EXPECT_NEAR(f.half_extent_x, t * 4.0 / 3.0, 1e-15);
  // Top row j = 0: b = (1 − ½/6·2)·t_y = (5/6)·t_y.
  EXPECT_NEAR(f.PixelDirection(3, 0).z, 5.0 / 6.0 * t, 1e-15);
}

TEST(ViewFrame, EyeHeightIsTheGivenOne) {
  EXPECT_EQ(MakeViewFrame({2, 3, 45}, 1.75, View(4, 3, 70)).eye, glm::dvec3(2, 3, 1.75));
}

TEST(ViewSettingsValidate, DefaultsAreValid) {
  const ViewSettings view;
  EXPECT_EQ(view.width, 160);
  EXPECT_EQ(view.height, 120);
  EXPECT_EQ(view.fov_deg, 70.0);
  EXPECT_EQ(view.fov_axis, FovAxis::kHorizontal);
  EXPECT_NO_THROW(view.Validate("ctx"));
}

TEST(ViewSettingsValidate, AcceptsTheLimits) {
  EXPECT_NO_THROW(View(1, 1, 179).Validate("ctx"));
  EXPECT_NO_THROW(View(16384, 1024, 0.001).Validate("ctx"));  // 16,777,216 pixels: the limit
  EXPECT_NO_THROW(View(4096, 4096, 0.001).Validate("ctx"));
}

TEST(ViewSettingsValidate, RejectsBadValuesNamingTheContext) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const ViewSettings bad[] = {View(0, 120, 70),  View(-4, 120, 70), View(16385, 120, 70), View(160, 0, 70), View(16384, 1025, 70), View(4097, 4096, 70),
                              View(160, -1, 70), View(160, 16385, 70), View(160, 120, 0), View(160, 120, -10),
                              View(160, 120, 180), View(160, 120, 179.5), View(160, 120, nan),
                              View(160, 120, inf)};
  int n = 0;
  for (const ViewSettings& view : bad) {
    SCOPED_TRACE(n++);
    try {
      view.Validate("the context");
      ADD_FAILURE() << "no InputError for " << view.width << "x" << view.height << " at " << view.fov_deg;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("the context: ", 0), 0u) << e.what();
    }
  }
}

}  // namespace
}  // namespace gf
