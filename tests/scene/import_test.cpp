// Importing a reconstruction from its own frame, checked on a scene we know:
// the reference bathhouse seen by pinhole cameras, moved into a frame with
// another up axis, scale and origin (as COLMAP would leave it), and imported
// back. What must come back is known from the construction: the up axis,
// the scale, the cameras' height, their distances, and Φ of every view
// (angles do not change under a similarity).

#include "guidefield/scene/import.h"

#include <cmath>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "guidefield/field/field.h"
#include "guidefield/scenes/bathhouse.h"
#include "scene_fixtures.h"
#include "test_util.h"

namespace gf {
namespace {

constexpr double kUnitsPerMetre = 5.0;  // the model's unit is 20 cm
const glm::dvec3 kOffset{3.0, -7.0, 11.0};

// The model's frame: +z of the scene becomes −y of the model, and a yaw.
glm::dmat3 ModelRotation() {
  const double a = 0.7;
  const glm::dmat3 yaw(std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1);
  const glm::dmat3 z_to_minus_y(1, 0, 0, 0, 0, 1, 0, -1, 0);  // columns: x→x, y→z, z→−y
  return z_to_minus_y * yaw;
}
glm::dvec3 ToModel(const glm::dvec3& p) { return kUnitsPerMetre * (ModelRotation() * p) + kOffset; }

struct Known {
  Scene scene;               // the bathhouse with pinhole cameras
  std::vector<Camera> model_cameras;
  Mesh model_mesh;
};

Known MakeKnown() {
  const Scene bathhouse = MakeBathhouse();
  ViewSettings view;
  view.width = 40;
  view.height = 30;
  const std::vector<Camera> cameras = test::PinholeBathhouseCameras(1.5, 40, 30);
  SceneSettings settings = bathhouse.Settings();
  settings.view = view;
  Scene scene(bathhouse.GetMesh(), cameras, settings, "known");
  std::vector<glm::vec3> vertices;
  for (const glm::vec3& v : scene.GetMesh().Vertices()) vertices.emplace_back(ToModel(glm::dvec3(v)));
  std::vector<glm::uvec3> triangles = scene.GetMesh().Triangles();
  Mesh model_mesh = Mesh::FromTriangles(std::move(vertices), std::move(triangles), "model");
  std::vector<Camera> model_cameras = cameras;
  for (Camera& c : model_cameras) {
    c.position = ToModel(c.position);
    c.world_to_camera = c.world_to_camera * glm::transpose(ModelRotation());
  }
  return {std::move(scene), std::move(model_cameras), std::move(model_mesh)};
}

TEST(Import, RecoversUpScaleHeightAndPhiOfAKnownScene) {
  const Known known = MakeKnown();
  ImportOptions options;
  options.camera_height_m = 1.5;
  ImportReport report;
  SceneSettings settings;
  settings.view = known.scene.Settings().view;
  const Scene imported =
      ImportReconstruction(known.model_mesh, known.model_cameras, options, settings, "model", &report);

  // The model's up is the scene's +z carried into the model: (0, −1, 0) after the yaw.
  const glm::dvec3 up = ModelRotation() * glm::dvec3(0, 0, 1);
  EXPECT_NEAR(glm::length(report.up - up), 0.0, 1e-9);
  // The floor has 4 mm vertex noise: the scale is good to a few parts in a thousand.
  EXPECT_NEAR(report.scale, 1.0 / kUnitsPerMetre, 0.002 / kUnitsPerMetre);
  EXPECT_NEAR(report.eye_height_m, 1.5, 1e-9);  // the cameras' height, as given
  for (std::size_t a = 0; a < imported.Cameras().size(); ++a) {
    EXPECT_NEAR(imported.Cameras()[a].position.z, 1.5, 1e-6);
    for (std::size_t b = a + 1; b < imported.Cameras().size(); ++b) {
      const double truth = glm::length(known.scene.Cameras()[a].position - known.scene.Cameras()[b].position);
      const double got = glm::length(imported.Cameras()[a].position - imported.Cameras()[b].position);
      EXPECT_NEAR(got / truth, 1.0, 0.003);
    }
  }
  // Φ_c of each camera's own view, for every texture, as in the known scene.
  FieldOptions field_options = FieldOptions::FromScene(known.scene);
  const FieldEvaluator before(known.scene, field_options);
  const FieldEvaluator after(imported, FieldOptions::FromScene(imported));
  for (std::size_t k = 0; k < imported.Cameras().size(); ++k) {
    const FieldSample a = before.EvaluateRays(MakeCameraRays(known.scene.Cameras()[k], 40, 30));
    const FieldSample b = after.EvaluateRays(MakeCameraRays(imported.Cameras()[k], 40, 30));
    for (std::size_t c = 0; c < a.per_texture.size(); ++c) {
      EXPECT_NEAR(b.per_texture[c], a.per_texture[c], 2e-3) << "view " << k << " texture " << c;
    }
  }
  // The room's walls run along x and y again: the model's 40° yaw is undone
  // (the nearest quarter turn), so every vertex is where it was, up to one
  // shift on the floor and the scale's few parts in a thousand over 6 m.
  const glm::dvec3 shift = glm::dvec3(imported.GetMesh().Vertices()[0]) - glm::dvec3(known.scene.GetMesh().Vertices()[0]);
  double worst = 0.0;
  for (std::size_t v = 0; v < imported.GetMesh().VertexCount(); ++v) {
    const glm::dvec3 d = glm::dvec3(imported.GetMesh().Vertices()[v]) - glm::dvec3(known.scene.GetMesh().Vertices()[v]);
    worst = std::max(worst, glm::length(d - shift));
  }
  EXPECT_LT(worst, 0.03);
  EXPECT_NEAR(shift.z, 0.0, 0.01);  // the floor is at z = 0 in both
  // The walkable box holds every camera.
  for (const Camera& c : imported.Cameras()) EXPECT_TRUE(imported.Settings().bounds.Contains(c.position.x, c.position.y));
}

TEST(Import, RefusesWhatItCannotTell) {
  Known known = MakeKnown();
  // Cameras rolled every way: no up axis to be had from them.
  for (std::size_t k = 0; k < known.model_cameras.size(); ++k) {
    const double roll = 0.8 * static_cast<double>(k);
    const glm::dmat3 r(std::cos(roll), std::sin(roll), 0, -std::sin(roll), std::cos(roll), 0, 0, 0, 1);
    known.model_cameras[k].world_to_camera = r * known.model_cameras[k].world_to_camera;
  }
  ImportReport report;
  const std::string message = test::InputErrorMessage("model", [&] {
    ImportReconstruction(known.model_mesh, known.model_cameras, ImportOptions{}, SceneSettings{}, "model", &report);
  });
  EXPECT_NE(message.find("cannot tell the up axis"), std::string::npos) << message;
  // Given the axis, it works.
  ImportOptions given;
  given.up = ModelRotation() * glm::dvec3(0, 0, 1);
  given.scale = 1.0 / kUnitsPerMetre;
  const Scene scene = ImportReconstruction(known.model_mesh, known.model_cameras, given, SceneSettings{}, "model", &report);
  EXPECT_EQ(report.up_reason, "given");
  EXPECT_NEAR(scene.Cameras()[0].position.z, 1.5, 0.01);  // floor found by the faces: within its noise

  ImportOptions both;
  both.scale = 1.0;
  both.camera_height_m = 1.5;
  EXPECT_NE(test::InputErrorMessage("import", [&] { both.Validate("import"); }).find("not both"), std::string::npos);
}

TEST(Import, GivenBoundsAreUsedAsGivenAndChecked) {
  const Known known = MakeKnown();
  ImportOptions options;
  options.scale = 1.0 / kUnitsPerMetre;
  options.bounds = Bounds{0.5, 1.0, 3.0, 2.5};
  ImportReport report;
  const Scene scene = ImportReconstruction(known.model_mesh, known.model_cameras, options, SceneSettings{}, "model", &report);
  EXPECT_EQ(scene.Settings().bounds.xmin, 0.5);
  EXPECT_EQ(scene.Settings().bounds.ymin, 1.0);
  EXPECT_EQ(scene.Settings().bounds.xmax, 3.0);
  EXPECT_EQ(scene.Settings().bounds.ymax, 2.5);
  EXPECT_EQ(report.bounds_reason, "given");
  ImportOptions chosen;
  chosen.scale = 1.0 / kUnitsPerMetre;
  ImportReconstruction(known.model_mesh, known.model_cameras, chosen, SceneSettings{}, "model", &report);
  EXPECT_EQ(report.bounds_reason, "where the photos were taken, widened by 0.50 m, clipped to the mesh");

  for (const Bounds& bad : {Bounds{1.0, 0.0, 1.0, 2.0}, Bounds{0.0, 2.0, 1.0, 1.0}, Bounds{0.0, 0.0, INFINITY, 1.0}}) {
    ImportOptions refused;
    refused.bounds = bad;
    EXPECT_NE(test::InputErrorMessage("import", [&] { refused.Validate("import"); }).find("bounds"), std::string::npos);
  }
}

}  // namespace
}  // namespace gf
