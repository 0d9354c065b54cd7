// Internal: a light scan of a mesh file before OpenMesh reads it.
//
// OpenMesh's readers misbehave on bad input: a PLY header count that is a
// word, or an ASCII PLY holding 'nan', makes them allocate without bound; the
// OBJ reader skips vertex lines it cannot parse ('v nan 0 0', 'v 1e999 0 0');
// the ASCII STL reader turns 'nan' into garbage. ValidateMeshFile reads the
// file once (streaming; it holds one line or one buffer at a time) and checks
// what those readers trust: the PLY header and the counts it promises, that
// every coordinate is a finite number, that face indices are in range, and
// that the file is as long as its counts say. It is not a second reader: it
// keeps nothing.
#pragma once

#include <string>

namespace gf::detail {

// Checks the file at `path` by its extension (.ply, .obj, .off, .stl, any
// case; other extensions are left alone). Throws InputError with one line,
// "PATH: what is wrong" or "PATH:LINE: what is wrong" where a line is known.
void ValidateMeshFile(const std::string& path);

}  // namespace gf::detail
