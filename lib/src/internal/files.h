// Internal: the one way guidefield writes a file, so that a failure (a full
// disk, a missing folder, a crash) never leaves a half-written one.
#pragma once

#include <string>
#include <string_view>

namespace gf {

// Writes `bytes` (text or binary) to `path`: first to a new temporary file
// beside it (same folder, so the rename cannot cross file systems), flushed
// to disk with fsync, then renamed over `path`. Readers see the old file or
// the new one, never a part. On failure throws RuntimeFailure
// "<path>: cannot write (<step>: <reason>)", removes the temporary file and
// leaves an old file at `path` untouched.
void WriteFileAtomically(const std::string& path, std::string_view bytes);

// The whole file at `path` as bytes. InputError "<path>: missing file", "not
// a regular file", "cannot open file for reading" or "error while reading
// file" otherwise.
std::string ReadTextFile(const std::string& path);

// Creates `directory` and its parents; throws RuntimeFailure if it cannot.
void MakeDirectories(const std::string& directory);

}  // namespace gf
