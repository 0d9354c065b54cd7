// Evaluates the guidance field Φ and its gradient at one pose of a scene file.
//
//   guidefield_example_evaluate scene.json X Y THETA [METHOD]
//
// X, Y in metres, THETA in degrees (counter-clockwise from +x); METHOD is the
// name of a gf::GradientMethod ("analytic" by default: the exact gradient
// from the same cast as Φ, one evaluation). Uses only the installed public API:
// link guidefield::guidefield.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>

#include "guidefield/field/field.h"       // gf::FieldEvaluator, gf::FieldOptions
#include "guidefield/scene/scene.h"       // gf::Scene::Load
#include "guidefield/store/field_store.h"      // gf::FieldStore: the models gradient sources need
#include "guidefield/store/gradient_method.h"  // gf::GradientMethod and its names

namespace {

// A finite number, or an error naming the argument.
double ParseNumber(const char* text, const char* what) {
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(value)) {
    throw std::invalid_argument(std::string(what) + ": '" + text + "' is not a finite number");
  }
  return value;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5 || argc > 6) {
    std::fprintf(stderr, "usage: %s scene.json X Y THETA [analytic|cached-analytic|direct-fd|cached-fd|ridders|local|global|grid]\n",
                 argv[0]);
    return 2;
  }
  try {
    const gf::Pose pose{ParseNumber(argv[2], "X"), ParseNumber(argv[3], "Y"), ParseNumber(argv[4], "THETA")};
    // InputError "gradient method 'NAME' is unknown (known: ...)" for a bad name.
    const gf::GradientMethod method = gf::ParseGradientMethod(argc == 6 ? argv[5] : "analytic");

    // The scene (mesh, cameras, view settings) and the field over it: the
    // evaluator builds the BVH and the per-(face, camera) tables once.
    const gf::Scene scene = gf::Scene::Load(argv[1]);
    const gf::FieldEvaluator field(scene, gf::FieldOptions::FromScene(scene));

    // Φ = min over textures of Φ_c (Eq. 3), and the texture that attains it.
    const gf::FieldSample sample = field.Evaluate(pose);

    // ∇Φ from a gradient source. The store keeps the models some methods
    // need (cache, grid, surrogate) in guidefield-cache/ beside the scene.
    gf::FieldStore store(field, gf::FieldStore::DefaultDirectory(argv[1]));
    const auto source = store.MakeGradientSource(method);
    const gf::FieldGradient g = source->Gradient(pose);
    store.Save();

    std::printf("phi         %.6f\n", sample.phi);
    std::printf("texture     %d (%s)\n", sample.texture, scene.Cameras()[sample.texture].name.c_str());
    std::printf("dphi/dx     %.6g per metre\n", g.gradient.d_dx);
    std::printf("dphi/dy     %.6g per metre\n", g.gradient.d_dy);
    std::printf("dphi/dtheta %.6g per degree\n", g.gradient.d_dtheta);
    std::printf("method      %s (%zu evaluations, %s confidence)\n", gf::GradientMethodName(method), g.cost.evaluations,
                gf::ConfidenceName(g.confidence));
    return 0;
  } catch (const std::exception& e) {  // gf::InputError etc.: one line naming the bad input
    std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
    return 1;
  }
}
