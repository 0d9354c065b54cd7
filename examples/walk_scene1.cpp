// Walks the paper's Scene 1 (start (3.7, 4.2) at 225°, 0.83 m/s straight
// ahead for 4 s) twice, with and without greedy guidance (Eq. 4-5), and
// prints the mean Φ of the rendered view for each.
//
//   guidefield_example_walk [scene.json]
//
// Without an argument it walks the built-in reference scene (a procedural
// bathhouse made in memory, guidefield::scenes). Uses only the installed
// public API: link guidefield::guidefield, guidefield::planners and
// guidefield::scenes.
#include <cstdio>
#include <exception>

#include "guidefield/field/field.h"           // gf::FieldEvaluator
#include "guidefield/planners/guidance.h"     // gf::GreedyGuidance (Eq. 4-5)
#include "guidefield/planners/motion.h"       // gf::MotionModel: no walking through walls
#include "guidefield/planners/scenario.h"     // gf::MakeScene1Scenario
#include "guidefield/planners/simulation.h"   // gf::Simulate, gf::CompareWalks
#include "guidefield/scene/scene.h"           // gf::Scene::Load
#include "guidefield/scenes/bathhouse.h"      // gf::MakeBathhouse
#include "guidefield/sources/direct_field.h"  // gf::DirectField: Φ and ∇Φ by ray casting

int main(int argc, char** argv) {
  if (argc > 2) {
    std::fprintf(stderr, "usage: %s [scene.json]\n", argv[0]);
    return 2;
  }
  try {
    const gf::Scene scene = argc == 2 ? gf::Scene::Load(argv[1]) : gf::MakeBathhouse();
    const gf::FieldEvaluator field(scene, gf::FieldOptions::FromScene(scene));
    const gf::DirectField source(field);  // the planner's view of Φ; any gf::FieldSource will do
    const gf::MotionModel motion(scene, field.GetRaycaster());
    const auto scenario = gf::MakeScene1Scenario();

    // With guidance: the visitor's input bent down the gradient of Φ, and the
    // view rendered with the texture of smallest Φ_c. The paper's α = 4800 is
    // far too strong for this scene's steeper field (docs/guidance.md); 20 is
    // about a fifth of walking speed on open floor.
    gf::GuidanceOptions options;
    options.alpha = 20.0;
    gf::GreedyGuidance greedy(source, options);
    gf::SimulationOptions guided;  // dt = 1/90 s
    guided.texture = gf::TextureSelection::kBest;
    const gf::Trajectory with = gf::Simulate(*scenario, greedy, motion, field, guided);

    // Without: the input as it is, and the nearest camera's texture.
    gf::NoGuidance none(source);
    gf::SimulationOptions unguided = guided;
    unguided.texture = gf::TextureSelection::kNearest;
    const gf::Trajectory without = gf::Simulate(*scenario, none, motion, field, unguided);

    const gf::WalkComparison c = gf::CompareWalks(with, without);
    std::printf("%s on %s, %zu steps, alpha %g\n", scenario->Name().c_str(), scene.Source().c_str(),
                with.rows.size(), options.alpha);
    std::printf("mean phi with guidance    %.6f\n", c.mean_phi);
    std::printf("mean phi without guidance %.6f\n", c.mean_phi_unguided);
    std::printf("mean deviation from the unguided path %.3f m\n", c.mean_deviation_m);
    return 0;
  } catch (const std::exception& e) {  // gf::InputError etc.: one line naming the bad input
    std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
    return 1;
  }
}
