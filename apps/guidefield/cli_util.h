// Argument parsing shared by the guidefield subcommands.
#pragma once

#include <string>

#include "guidefield/core/pose.h"

namespace gf::cli {

// Parses "X,Y,THETA" (metres, metres, degrees): exactly three finite numbers.
// Throws gf::InputError naming `argument` otherwise.
Pose ParsePose(const std::string& text, const std::string& argument);

// Creates `directory` (and parents); throws gf::RuntimeFailure if it cannot.
void MakeDirectory(const std::string& directory);

// Writes text atomically (temporary file + rename).
void WriteTextFile(const std::string& path, const std::string& text);

}  // namespace gf::cli
