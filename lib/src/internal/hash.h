// Internal: the one hash guidefield uses, 64-bit FNV-1a. It identifies the
// inputs of a field (store/fingerprint.cpp) and checks the files kept on
// disk (binary_io). Not cryptographic: it guards against accidents (another
// scene, a flipped byte), not against an adversary.
#pragma once

#include <cstddef>
#include <cstdint>

namespace gf {

inline constexpr std::uint64_t kFnv1aOffsetBasis = 0xcbf29ce484222325ull;
inline constexpr std::uint64_t kFnv1aPrime = 0x100000001b3ull;

// FNV-1a of `size` bytes, continuing from `hash` (the offset basis for a
// fresh hash), so that a value can be hashed piece by piece: hashing "ab" is
// Fnv1a64("b", 1, Fnv1a64("a", 1)).
inline std::uint64_t Fnv1a64(const void* data, std::size_t size, std::uint64_t hash = kFnv1aOffsetBasis) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    hash ^= bytes[i];
    hash *= kFnv1aPrime;
  }
  return hash;
}

}  // namespace gf
