// guidefield — a seeded random generator whose draws are the same on every
// platform and standard library (std::uniform_real_distribution is not).
#pragma once

#include <cstdint>

namespace gf {

// Uniform in [0, 1) from a 64-bit engine's raw output: identical on every
// platform, unlike std::uniform_real_distribution.
class SeededRandom {
 public:
  explicit SeededRandom(std::uint64_t seed);
  double Uniform();
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  std::uint64_t Next();

 private:
  std::uint64_t state_[4];
};

}  // namespace gf
