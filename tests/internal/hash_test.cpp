#include "internal/hash.h"

#include <cstdint>
#include <string>

#include <gtest/gtest.h>

namespace gf {
namespace {

std::uint64_t Hash(const std::string& text) { return Fnv1a64(text.data(), text.size()); }

// The test vectors published with FNV (Fowler, Noll, Vo: "FNV-1a 64-bit").
TEST(Fnv1a64, PublishedTestVectors) {
  EXPECT_EQ(Hash(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(Hash("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(Hash("foobar"), 0x85944171f73967e8ull);
}

TEST(Fnv1a64, OneByteByHand) {
  // (offset ^ 0x01) * prime, modulo 2^64.
  const unsigned char one = 1;
  EXPECT_EQ(Fnv1a64(&one, 1), (kFnv1aOffsetBasis ^ 1u) * kFnv1aPrime);
}

TEST(Fnv1a64, PiecesChainToTheWhole) {
  EXPECT_EQ(Fnv1a64("bar", 3, Fnv1a64("foo", 3)), Hash("foobar"));
  EXPECT_EQ(Fnv1a64("", 0, Hash("foo")), Hash("foo"));
}

}  // namespace
}  // namespace gf
