// guidefield — helpers shared by the subcommands: threads, scene loading,
// output paths, texture choice.
#include "command_support.h"

#include <filesystem>
#include <iostream>

#include "cli_util.h"
#include "guidefield/core/error.h"
#include "guidefield/render/texture_renderer.h"
#include "guidefield/scenes/truth.h"
#include "internal/files.h"

namespace gf::cli {

// Keeps TBB to `threads` workers for the whole command (0 = all cores).
std::unique_ptr<tbb::global_control> LimitThreads(int threads) {
  if (threads < 0) throw InputError("--threads: must be >= 0");
  if (threads == 0) return nullptr;
  return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                               static_cast<std::size_t>(threads));
}

int ChooseTexture(const std::string& texture, const FieldSample& sample, std::size_t cameras) {
  if (texture == "best") return sample.texture;
  if (texture == "nearest") return sample.nearest_texture;
  const std::optional<int> index = ParseIndex(texture, cameras);
  if (!index) {
    throw InputError("--texture: '" + texture + "' is not 'best', 'nearest' or a camera index in [0, " +
                     std::to_string(cameras - 1) + "]");
  }
  return *index;
}

void RequireExtension(const std::string& path, const std::string& ext, const std::string& argument) {
  if (std::filesystem::path(path).extension() != ext) {
    throw InputError(argument + ": '" + path + "' must end in " + ext);
  }
}

void MakeParentDirectory(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) MakeDirectories(parent.string());
}

std::string ParentFolder(const std::string& path) {
  const std::string parent = std::filesystem::path(path).parent_path().string();
  return parent.empty() ? std::string(".") : parent;
}

std::string StagedPath(const StagedFolder& staged, const std::string& final_path) {
  return staged.Dir() + "/" + std::filesystem::path(final_path).filename().string();
}

// Fails early (before long work) if `path` cannot be written, creating no
// folder: a command that fails later leaves nothing, an empty folder included.
void RequireWritable(const std::string& path, const std::string& argument) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(argument + ": '" + path + "' is a folder");
  // The nearest folder that exists is where the first new entry will go.
  fs::path folder = fs::path(path).parent_path();
  while (!folder.empty() && !fs::exists(folder, ec)) folder = folder.parent_path();
  const std::string existing = folder.empty() ? std::string(".") : folder.string();
  if (!fs::is_directory(existing, ec)) {
    throw InputError(argument + ": cannot write '" + path + "' ('" + existing + "' is not a folder)");
  }
  // A probe written there the way the output will be (internal/files.h),
  // then removed: permissions alone do not tell (root, /proc, a full disk).
  const std::string probe = existing + "/.guidefield-probe";
  try {
    WriteFileAtomically(probe, "");
  } catch (const Error&) {
    throw InputError(argument + ": cannot write '" + path + "'");
  }
  fs::remove(probe, ec);
}

// Loads a scene file and says on stderr what was dropped on the way in.
Scene LoadScene(const std::string& path) {
  Scene scene = Scene::Load(path);
  if (scene.GetMesh().DroppedFaceCount() > 0) {
    std::cerr << "guidefield: warning: " << path << ": dropped " << scene.GetMesh().DroppedFaceCount()
              << " zero-area faces\n";
  }
  return scene;
}

std::unique_ptr<SceneTruth> LoadSceneTruth(const Scene& scene) {
  if (scene.Settings().truth_path.empty()) return nullptr;
  auto truth = std::make_unique<SceneTruth>();
  truth->truth = LoadTruth(scene.Settings().truth_path);
  truth->judge = std::make_unique<TruthJudge>(scene, LoadScenePhotos(scene), &truth->truth, TruthOptions{});
  return truth;
}

std::optional<WalkTrueError> MeanWalkTrueError(const TruthJudge& judge, const Trajectory& walk) {
  constexpr double kIntervalS = 0.2;
  WalkTrueError result;
  int ncc_frames = 0;
  double next_t = 0.0;
  for (std::size_t k = 0; k < walk.rows.size(); ++k) {
    const TrajectoryRow& row = walk.rows[k];
    if (row.t_s + 1e-9 < next_t && k + 1 != walk.rows.size()) continue;
    next_t = row.t_s + kIntervalS;
    const std::optional<ImageError> e = judge.WalkError(row.pose, row.texture, 320, 240, 3);
    if (!e) continue;
    result.mae += e->mean_absolute_error;
    ++result.frames;
    if (e->ncc_error) {
      result.ncc += *e->ncc_error;
      ++ncc_frames;
    }
  }
  if (result.frames == 0) return std::nullopt;
  result.mae /= result.frames;
  if (ncc_frames > 0) result.ncc /= ncc_frames;
  return result;
}

}  // namespace gf::cli
