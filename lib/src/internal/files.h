// guidefield — writing output files so that a failure never leaves a
// half-written one: write to a temporary name beside it, then rename.
#pragma once

#include <string>

namespace gf {

// Writes `text` to `path` atomically; throws RuntimeFailure naming the path.
void WriteFileAtomically(const std::string& path, const std::string& text);

// Creates `directory` and its parents; throws RuntimeFailure if it cannot.
void MakeDirectories(const std::string& directory);

}  // namespace gf
