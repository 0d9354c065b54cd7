// A small, seeded mutation engine for the loaders' fuzz tests: from a valid
// input it makes a broken one by the edits that find parser bugs (flipped
// bits, boundary bytes and numbers, inserted, deleted and repeated ranges,
// splices with another valid input, truncation). Deterministic for a seed on
// any machine: the generator is splitmix64 and no standard distribution is
// used (their output is implementation-defined).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace gf::fuzz {

// splitmix64 (Steele, Lea & Flood 2014; Vigna's reference constants).
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t Next();
  // Uniform enough in [0, n) for n > 0 (modulo bias is irrelevant here).
  std::uint64_t Below(std::uint64_t n) { return Next() % n; }
  bool OneIn(std::uint64_t n) { return Below(n) == 0; }

 private:
  std::uint64_t state_;
};

// The 64-bit seed of one case: the target's and seed file's name mixed with
// the case index, so any case can be rerun alone.
std::uint64_t CaseSeed(const std::string& name, std::uint64_t index);

class Mutator {
 public:
  // `donors` are other valid inputs of the same kind, for splicing.
  Mutator(std::uint64_t seed, std::vector<std::string> donors);

  // One to four edits of `input`, chosen at random.
  std::string Mutate(std::string input);

 private:
  void FlipBit(std::string& s);
  void InterestingByte(std::string& s);
  void InterestingInteger(std::string& s);  // a boundary u8/u32/u64 over aligned bytes (binary formats)
  void InsertBytes(std::string& s);
  void DeleteRange(std::string& s);
  void DuplicateRange(std::string& s);
  void Splice(std::string& s);
  void ReplaceNumber(std::string& s);
  void Truncate(std::string& s);

  std::size_t Offset(const std::string& s, bool end_allowed);
  std::size_t Length(std::size_t max);

  SplitMix64 random_;
  std::vector<std::string> donors_;
};

}  // namespace gf::fuzz
