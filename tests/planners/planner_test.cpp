#include "guidefield/planners/planner.h"

#include <cmath>

#include <gtest/gtest.h>

namespace gf {
namespace {

TEST(CapCorrection, ScalesTheTranslationAsAVectorAndClampsTheRotation) {
  // (0.3, 0.4) m/s is 0.5 m/s: scaled to 0.2 along the same direction,
  // 0.2·(0.6, 0.8); −20 °/s clamped to −15.
  const CappedCorrection c = CapCorrection({0.3, 0.4, -20.0}, 0.2, 15.0);
  EXPECT_NEAR(c.correction.vx_mps, 0.12, 1e-15);
  EXPECT_NEAR(c.correction.vy_mps, 0.16, 1e-15);
  EXPECT_EQ(c.correction.omega_dps, -15.0);
  EXPECT_TRUE(c.reached);
}

TEST(CapCorrection, LeavesACorrectionWithinTheCapAndReportsOneOnIt) {
  const CappedCorrection within = CapCorrection({0.1, -0.1, 5.0}, 0.2, 15.0);
  EXPECT_EQ(within.correction.vx_mps, 0.1);
  EXPECT_EQ(within.correction.vy_mps, -0.1);
  EXPECT_EQ(within.correction.omega_dps, 5.0);
  EXPECT_FALSE(within.reached);
  // Exactly on a limit: unchanged, and reported.
  EXPECT_TRUE(CapCorrection({0.0, 0.2, 0.0}, 0.2, 15.0).reached);
  EXPECT_TRUE(CapCorrection({0.0, 0.0, 15.0}, 0.2, 15.0).reached);
}

TEST(CapCorrection, ALimitOfZeroIsNoLimit) {
  // The paper's preset has no cap: any correction passes unchanged.
  const CappedCorrection c = CapCorrection({3.0, 4.0, 400.0}, 0.0, 0.0);
  EXPECT_EQ(c.correction.vx_mps, 3.0);
  EXPECT_EQ(c.correction.vy_mps, 4.0);
  EXPECT_EQ(c.correction.omega_dps, 400.0);
  EXPECT_FALSE(c.reached);
}

}  // namespace
}  // namespace gf
