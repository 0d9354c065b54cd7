#include "guidefield/field/quality.h"

#include <cmath>
#include <random>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "field/fast_acos.h"
#include "field/quality_kernel.h"
#include "guidefield/raycast/raycaster.h"
#include "guidefield/raycast/visibility.h"
#include "scene_fixtures.h"

namespace gf {
namespace {

constexpr double kPi = 3.14159265358979323846;

// One wall in the plane x = 2 facing −x, its centre at (2, 0, 1.5); the
// viewer at (0, 0, 1.5) looks straight at it; the camera at (0, 2, 1.5) sees
// it at 45°. By hand: v̂_v = (1, 0, 0), v̂_c = (1, −1, 0)/√2, n = (−1, 0, 0):
// acos(v̂_c·v̂_v) = π/4 and acos(−n·v̂_c) = π/4.
TEST(QualityByHand, Eq1AndEq2OnOneWall) {
  const glm::dvec3 centre(2.0, 0.0, 1.5), normal(-1.0, 0.0, 0.0);
  const glm::dvec3 camera(0.0, 2.0, 1.5), viewer(0.0, 0.0, 1.5);
  EXPECT_NEAR(FaceQuality(Metric::kUlr, centre, normal, camera, viewer, true, 0.25), kPi / 4, 1e-15);
  EXPECT_NEAR(FaceQuality(Metric::kProposed, centre, normal, camera, viewer, true, 0.25), kPi * kPi / 16,
              1e-15);
  // Seen from the camera's own position, the angular error vanishes.
  EXPECT_EQ(FaceQuality(Metric::kProposed, centre, normal, camera, camera, true, 0.25), 0.0);
  // Invisible faces take C_invisible whatever the geometry.
  EXPECT_EQ(FaceQuality(Metric::kProposed, centre, normal, camera, viewer, false, 0.25), 0.25);
}

TEST(QualityByHand, HeadOnCameraHasNoObliquityPenalty) {
  // Camera straight in front of the wall: acos(−n·v̂_c) = 0, so Eq. 2 is 0
  // even when the viewer is off to the side (where Eq. 1 is not).
  const glm::dvec3 centre(2.0, 0.0, 1.5), normal(-1.0, 0.0, 0.0);
  const glm::dvec3 camera(0.0, 0.0, 1.5), viewer(0.0, 2.0, 1.5);
  EXPECT_NEAR(FaceQuality(Metric::kUlr, centre, normal, camera, viewer, true, 0.25), kPi / 4, 1e-15);
  EXPECT_NEAR(FaceQuality(Metric::kProposed, centre, normal, camera, viewer, true, 0.25), 0.0, 1e-15);
}

TEST(QualityByHand, ClampedAcosNeverNaN) {
  EXPECT_EQ(ClampedAcos(1.0000000001), 0.0);
  EXPECT_DOUBLE_EQ(ClampedAcos(-1.0000000001), kPi);
  EXPECT_FALSE(std::isnan(ClampedAcos(1.0 + 1e-15)));
}

TEST(FastAcos, PolynomialErrorBelowOneMicroradian) {
  double worst = 0.0;
  for (int i = 0; i <= 200000; ++i) {
    const double x = i / 200000.0;
    const float xf = static_cast<float>(x);
    // 1 − x formed exactly in double, as the kernel forms it from |a − b|².
    const float one_minus = static_cast<float>(1.0 - static_cast<double>(xf));
    const double error = std::fabs(detail::PolyAcos(xf, one_minus) - std::acos(static_cast<double>(xf)));
    worst = std::max(worst, error);
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(FastAcos, AngleBetweenUnitVectorsIsAccurateAtTheCusps) {
  // Reference: atan2(|a × b|, a·b) in double, well conditioned everywhere.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 20000; ++trial) {
    glm::dvec3 a = glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)));
    glm::dvec3 perturb(u(rng), u(rng), u(rng));
    // A third of the pairs nearly parallel, a third nearly opposite.
    const double scale = std::pow(10.0, -1.0 - 6.0 * (u(rng) + 1.0) / 2.0);
    glm::dvec3 b = trial % 3 == 0   ? glm::normalize(a + scale * perturb)
                   : trial % 3 == 1 ? glm::normalize(-a + scale * perturb)
                                    : glm::normalize(perturb);
    const glm::vec3 af(a), bf(b);
    // The reference is the angle between the float vectors the kernel sees.
    const glm::dvec3 ad(af), bd(bf);
    const double reference = std::atan2(glm::length(glm::cross(ad, bd)), glm::dot(ad, bd));
    const float d = glm::dot(af, bf);
    const float hm = glm::dot(af - bf, af - bf), hp = glm::dot(af + bf, af + bf);
    worst = std::max(worst, std::fabs(detail::AngleBetweenUnit(d, hm, hp) - reference));
  }
  EXPECT_LT(worst, 2e-6);
}

// Every kernel path this processor has (scalar always; AVX2, AVX-512 where
// present) against the double-precision reference.
class QualityKernel : public ::testing::TestWithParam<detail::KernelIsa> {
 protected:
  void SetUp() override {
    if (!detail::ForceKernelIsa(GetParam())) GTEST_SKIP() << "processor lacks " << detail::KernelIsaName(GetParam());
  }
  void TearDown() override { detail::ForceKernelIsa(detail::KernelIsa::kAuto); }
};

std::string IsaTestName(const ::testing::TestParamInfo<detail::KernelIsa>& param_info) {
  return detail::KernelIsaName(param_info.param);
}

INSTANTIATE_TEST_SUITE_P(AllPaths, QualityKernel,
                         ::testing::Values(detail::KernelIsa::kScalar, detail::KernelIsa::kAvx2,
                                           detail::KernelIsa::kAvx512),
                         IsaTestName);

TEST_P(QualityKernel, AgreesWithTheReferenceDefinition) {
  using test::Omni;
  // 19 cameras: more than one block of lanes, and a partial last block.
  std::vector<Camera> cameras;
  for (int c = 0; c < 19; ++c) cameras.push_back(Omni(0.5 + 0.15 * c, 0.4 + 0.17 * c, 1.0 + 0.05 * c));
  Scene scene = test::MakeBoxRoom(3, cameras,
                                  test::SmallViewSettings(8, 6, 70.0));
  Raycaster raycaster(scene.GetMesh());
  VisibilityTable visibility(scene, raycaster);
  for (Metric metric : {Metric::kProposed, Metric::kUlr}) {
    QualityTable table(scene, visibility, metric, 0.25);
    const glm::dvec3 viewer(2.0, 1.7, 1.5);
    const auto& mesh = scene.GetMesh();
    std::vector<std::uint32_t> faces, weights;
    std::vector<double> expected(table.PaddedCameraCount(), 0.0);
    for (std::size_t k = 0; k < mesh.FaceCount(); ++k) {
      faces.push_back(static_cast<std::uint32_t>(k));
      weights.push_back(static_cast<std::uint32_t>(k % 5 + 1));
      for (std::size_t c = 0; c < scene.Cameras().size(); ++c) {
        const double phi = FaceQuality(metric, mesh.FaceCentres()[k], mesh.FaceNormals()[k],
                                       scene.Cameras()[c].position, viewer, visibility.Visible(k, c), 0.25);
        EXPECT_NEAR(table.Quality(k, c, viewer), phi, 2e-6);
        expected[c] += weights.back() * phi;
      }
    }
    std::vector<double> sums(table.PaddedCameraCount(), 0.0);
    table.AccumulateViewQuality(viewer, faces.data(), weights.data(), faces.size(), sums.data());
    for (std::size_t c = 0; c < scene.Cameras().size(); ++c) {
      EXPECT_NEAR(sums[c], expected[c], 2e-6 * faces.size() * 5);
    }
  }
}

TEST_P(QualityKernel, BlocksNoCameraSeesAreNotStoredAndScoreCInvisible) {
  using test::Omni;
  // Cameras 16–31 (one whole block of lanes) stand outside the room, where
  // they see only the backs of its walls: nothing is visible from them, so
  // no face stores their block, and each of them scores C_invisible on every
  // pixel. Cameras 0–15 and 32–34 stand inside.
  std::vector<Camera> cameras;
  for (int c = 0; c < 35; ++c) {
    const bool outside = c >= 16 && c < 32;
    cameras.push_back(outside ? Omni(10.0 + c, 2.0, 1.5) : Omni(0.5 + 0.08 * c, 0.4 + 0.09 * c, 1.0 + 0.02 * c));
  }
  Scene scene = test::MakeBoxRoom(3, cameras, test::SmallViewSettings(8, 6, 70.0));
  Raycaster raycaster(scene.GetMesh());
  VisibilityTable visibility(scene, raycaster);
  const auto& mesh = scene.GetMesh();
  std::size_t inside_pairs = 0;
  for (std::size_t k = 0; k < mesh.FaceCount(); ++k) {
    const std::uint32_t* seen = visibility.VisibleCameras(k);
    for (std::size_t i = 0; i < visibility.VisibleCameraCount(k); ++i) {
      EXPECT_TRUE(seen[i] < 16 || seen[i] >= 32) << "face " << k << " camera " << seen[i];
      if (i > 0) {
        EXPECT_LT(seen[i - 1], seen[i]);
      }
      EXPECT_TRUE(visibility.Visible(k, seen[i]));
    }
    inside_pairs += visibility.VisibleCameraCount(k);
  }
  ASSERT_GT(inside_pairs, 0u);
  EXPECT_EQ(visibility.VisiblePairCount(), inside_pairs);
  QualityTable table(scene, visibility, Metric::kProposed, 0.25);
  EXPECT_LE(table.StoredBlockCount(), 2 * mesh.FaceCount());
  const glm::dvec3 viewer(2.0, 1.7, 1.5);
  std::vector<std::uint32_t> faces, weights;
  std::vector<double> expected(table.PaddedCameraCount(), 0.0);
  double pixels = 0.0;
  for (std::size_t k = 0; k < mesh.FaceCount(); k += 2) {
    faces.push_back(static_cast<std::uint32_t>(k));
    weights.push_back(static_cast<std::uint32_t>(k % 3 + 1));
    pixels += weights.back();
    for (std::size_t c = 0; c < cameras.size(); ++c) {
      expected[c] += weights.back() * FaceQuality(Metric::kProposed, mesh.FaceCentres()[k], mesh.FaceNormals()[k],
                                                  cameras[c].position, viewer, visibility.Visible(k, c), 0.25);
      if (c >= 16 && c < 32) {
        EXPECT_EQ(table.Quality(k, c, viewer), 0.25);
      }
    }
  }
  std::vector<double> sums(table.PaddedCameraCount(), 0.0);
  table.AccumulateViewQuality(viewer, faces.data(), weights.data(), faces.size(), sums.data());
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    EXPECT_NEAR(sums[c], expected[c], 2e-6 * pixels) << "camera " << c;
    if (c >= 16 && c < 32) {
      EXPECT_NEAR(sums[c], 0.25 * pixels, 1e-9 * pixels);
    }
  }
}

}  // namespace
}  // namespace gf
