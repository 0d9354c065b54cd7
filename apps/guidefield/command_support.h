// guidefield — helpers shared by the subcommands (commands.cpp,
// validation_commands.cpp): they parse and check what the user typed, never
// compute.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include <tbb/global_control.h>

#include "guidefield/field/field.h"
#include "guidefield/scene/scene.h"

namespace gf::cli {

// Keeps TBB to `threads` workers for the whole command (0 = all cores).
std::unique_ptr<tbb::global_control> LimitThreads(int threads);

// --texture: "best" (argmin Φ_c), "nearest", or a camera index.
int ChooseTexture(const std::string& texture, const FieldSample& sample, std::size_t cameras);

// InputError naming `argument` unless `path` ends in `ext` (".png").
void RequireExtension(const std::string& path, const std::string& ext, const std::string& argument);

// Creates the folder `path` is in.
void MakeParentDirectory(const std::string& path);

// Fails early (before long work) if `path` cannot be written.
void RequireWritable(const std::string& path, const std::string& argument);

// Loads a scene file and says on stderr what was dropped on the way in.
Scene LoadScene(const std::string& path);

}  // namespace gf::cli
