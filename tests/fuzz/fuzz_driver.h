// The fuzz driver shared by the library's and the planners' fuzz tests.
//
// A target is one loader with a corpus of valid seeds in
// tests/fuzz/corpus/<name>/: each seed is a file, or a folder of files for a
// loader that reads several (a COLMAP model, a scene with its mesh). Every
// case mutates one file of one seed (fuzz/mutator.h), writes it under the
// test's scratch folder with the seed's own file name (so the extension
// picks the reader), and calls the loader. The contract checked:
//  - the loader returns, and what it made is consistent (Target::load says
//    what is wrong with it, if anything), or
//  - it throws a gf::Error whose what() is one non-empty line of valid UTF-8
//    without control characters.
// Anything else fails the test, naming the seed, the case index and its
// 64-bit seed, with the input kept under <scratch>/failures/ for
// reproduction: another exception type, a message that breaks the rules, a
// crash, and a hang. Each case runs in a child process (fork) so that a
// crash or a hang (no answer within 5 s: the child is killed) is one more
// failure and the run goes on; the child's address space is capped, so that
// a huge allocation is a std::bad_alloc rather than the machine's memory.
// Failures are grouped by their message (numbers and paths blanked): one
// report per kind of finding, with its count.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

namespace gf::fuzz {

struct Target {
  // The corpus and regressions subfolder, e.g. "mesh_ply".
  std::string name;
  // Loads `path` (the seed's file, or its folder for a folder seed) and
  // returns what is inconsistent in the result ("" if nothing).
  std::function<std::string(const std::string& path)> load;
  // For folder seeds: the one file to mutate ("": any of them).
  std::string primary;
  // Applied to most mutated inputs when set: e.g. recomputes a checksum so
  // that the mutation reaches the parser behind it.
  std::function<void(std::string& bytes)> fix;
};

// Mutations per seed: $GF_FUZZ_CASES if set (a long run), else `default_cases`.
std::size_t CasesPerSeed(std::size_t default_cases);

// Every seed of the corpus loads, and its result is consistent: returns how
// many do not (each also reported), 1 if there are no seeds.
std::size_t CheckSeeds(const Target& target);
// CasesPerSeed(default_cases) mutations of every seed, under the contract
// above: returns how many cases break it (the first of each kind reported).
std::size_t RunMutations(const Target& target, std::size_t default_cases);
// Each input of tests/fuzz/regressions/<name>/ (once a fuzz finding) meets
// the contract: returns how many do not.
std::size_t CheckRegressions(const Target& target);

// What is wrong with an error message under the contract ("" if nothing).
std::string MessageProblem(const std::string& message);

}  // namespace gf::fuzz

// The three tests of a target: FuzzCorpus.<Name>, Fuzz.<Name>,
// FuzzRegression.<Name>.
#define GF_FUZZ_TESTS(Name, make_target, default_cases)                                 \
  TEST(FuzzCorpus, Name) { EXPECT_EQ(::gf::fuzz::CheckSeeds(make_target()), 0u); }                        \
  TEST(Fuzz, Name) { EXPECT_EQ(::gf::fuzz::RunMutations(make_target(), default_cases), 0u); }             \
  TEST(FuzzRegression, Name) { EXPECT_EQ(::gf::fuzz::CheckRegressions(make_target()), 0u); }
