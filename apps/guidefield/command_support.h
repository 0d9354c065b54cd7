// guidefield — helpers shared by the subcommands (commands.cpp,
// validation_commands.cpp): they parse and check what the user typed, never
// compute.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include <tbb/global_control.h>

#include "guidefield/field/field.h"
#include "guidefield/planners/simulation.h"
#include "guidefield/render/truth_view.h"
#include "guidefield/scene/scene.h"
#include "guidefield/study/truth_study.h"
#include "internal/files.h"

namespace gf::cli {

// Keeps TBB to `threads` workers for the whole command (0 = all cores).
std::unique_ptr<tbb::global_control> LimitThreads(int threads);

// --texture: "best" (argmin Φ_c), "nearest", or a camera index.
int ChooseTexture(const std::string& texture, const FieldSample& sample, std::size_t cameras);

// InputError naming `argument` unless `path` ends in `ext` (".png").
void RequireExtension(const std::string& path, const std::string& ext, const std::string& argument);

// Creates the folder `path` is in.
void MakeParentDirectory(const std::string& path);

// The folder `path` is in ("." for a bare file name), for staging a command's
// files beside it (StagedFolder).
std::string ParentFolder(const std::string& path);
// Where the file that ends up at `final_path` is written while `staged`
// collects it: its name inside the staging folder.
std::string StagedPath(const StagedFolder& staged, const std::string& final_path);

// Fails early (before long work) if `path` cannot be written; creates no
// folder.
void RequireWritable(const std::string& path, const std::string& argument);

// Loads a scene file and says on stderr what was dropped on the way in.
Scene LoadScene(const std::string& path);

// A scene's truth and the judge of views against it, for measuring walks in
// pixels.
struct SceneTruth {
  TruthScene truth;
  std::unique_ptr<TruthJudge> judge;  // refers to `truth`
};
// The scene's truth (its "truth" file, its photos), or null if it has none.
std::unique_ptr<SceneTruth> LoadSceneTruth(const Scene& scene);

// The mean true error of a walk's views, judged at 5 Hz (every row 0.2 s
// apart, and the last) at 320 × 240 with the texture the walk showed: MAE in
// linear RGB, and 1 − NCC over 8 × 8 patches (contrast-normalised, so less
// swayed by what the view happens to show). Frames a texture covers less
// than half of are skipped; nullopt if none is left.
struct WalkTrueError {
  double mae = 0.0;
  double ncc = 0.0;  // over the frames with a complete patch
  int frames = 0;
};
std::optional<WalkTrueError> MeanWalkTrueError(const TruthJudge& judge, const Trajectory& walk);

}  // namespace gf::cli
