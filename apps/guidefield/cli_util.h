// Argument parsing shared by the guidefield subcommands.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "guidefield/core/error.h"
#include "guidefield/core/pose.h"

namespace gf::cli {

// Runs `call`. The libraries' errors name the value, never a flag; an
// InputError from `call` is rethrown with the flag the value came from in
// front ("--gradient: gradient method 'x' is unknown ...").
template <typename Call>
auto ForFlag(const std::string& flag, Call&& call) -> decltype(call()) {
  try {
    return call();
  } catch (const InputError& e) {
    throw InputError(flag + ": " + e.what());
  }
}

// Exactly `count` comma-separated finite numbers in the number grammar of
// docs/scenes.md, blanks around each ignored; nothing otherwise.
std::optional<std::vector<double>> ParseNumbers(const std::string& text, std::size_t count);

// Parses "X,Y,THETA" (metres, metres, degrees): exactly three finite numbers
// in the number grammar of docs/scenes.md, blanks around each ignored.
// Throws gf::InputError naming `argument` otherwise.
Pose ParsePose(const std::string& text, const std::string& argument);

// An index in [0, count) written as a decimal integer (blanks around it
// ignored), or nothing.
std::optional<int> ParseIndex(const std::string& text, std::size_t count);

}  // namespace gf::cli
