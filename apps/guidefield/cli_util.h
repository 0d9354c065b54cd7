// Argument parsing shared by the guidefield subcommands.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "guidefield/core/pose.h"

namespace gf::cli {

// Parses "X,Y,THETA" (metres, metres, degrees): exactly three finite numbers
// in the number grammar of docs/scenes.md, blanks around each ignored.
// Throws gf::InputError naming `argument` otherwise.
Pose ParsePose(const std::string& text, const std::string& argument);

// An index in [0, count) written as a decimal integer (blanks around it
// ignored), or nothing.
std::optional<int> ParseIndex(const std::string& text, std::size_t count);

}  // namespace gf::cli
