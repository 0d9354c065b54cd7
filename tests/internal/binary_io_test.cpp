// The one binary container (internal/binary_io.h), tested once here; the
// cache, grid and surrogate tests check their payloads and that they use it.
#include "internal/binary_io.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "internal/hash.h"
#include "test_util.h"

namespace gf {
namespace {

constexpr char kMagic[8] = {'G', 'F', 'T', 'E', 'S', 'T', '\0', '\0'};
constexpr std::uint32_t kVersion = 3;
constexpr std::uint64_t kPrint = 0x0123456789abcdefull;

std::uint64_t U64At(const std::string& bytes, std::size_t at) {
  std::uint64_t value = 0;
  for (int i = 0; i < 8; ++i) value |= std::uint64_t(static_cast<unsigned char>(bytes[at + i])) << (8 * i);
  return value;
}

class BinaryContainer : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::ScratchDir();
    path_ = dir_ + "/file.bin";
    binary::Writer writer(kMagic, kVersion, kPrint);
    writer.Put<std::int32_t>(-5);
    writer.Put(2.5);
    writer.PutDoubles({1.0, -2.0, 0.75});
    writer.Commit(path_);
    bytes_ = test::ReadFile(path_);
  }
  // The message of reading `bytes` as a file (checked to start with its path).
  std::string ReadError(const std::string& bytes, std::uint32_t version = kVersion, std::uint64_t print = kPrint) {
    const std::string path = test::WriteFile(dir_, "bad.bin", bytes);
    return test::InputErrorMessage(path + ": ", [&] { binary::Reader(path, kMagic, version, print, "test file"); });
  }
  std::string dir_, path_, bytes_;
};

TEST_F(BinaryContainer, LayoutIsTheDocumentedOne) {
  // magic 8, version 4, fingerprint 8, payload 4 + 8 + 3 × 8, checksum 8.
  ASSERT_EQ(bytes_.size(), 8u + 4 + 8 + 4 + 8 + 24 + 8);
  EXPECT_EQ(bytes_.substr(0, 8), std::string(kMagic, 8));
  EXPECT_EQ(bytes_.substr(8, 4), std::string("\x03\x00\x00\x00", 4));
  EXPECT_EQ(U64At(bytes_, 12), kPrint);
  EXPECT_EQ(static_cast<unsigned char>(bytes_[12]), 0xefu);  // little-endian
  EXPECT_EQ(bytes_.substr(20, 4), std::string("\xfb\xff\xff\xff", 4));  // −5, two's complement
  const std::size_t body = bytes_.size() - 8;
  EXPECT_EQ(U64At(bytes_, body), Fnv1a64(bytes_.data(), body));
}

TEST_F(BinaryContainer, RoundTrip) {
  binary::Reader reader(path_, kMagic, kVersion, kPrint, "test file");
  EXPECT_EQ(reader.Path(), path_);
  EXPECT_EQ(reader.Remaining(), 4u + 8 + 24);
  EXPECT_EQ(reader.Get<std::int32_t>(), -5);
  EXPECT_EQ(reader.Get<double>(), 2.5);
  EXPECT_EQ(reader.GetFiniteDoubles(3), (std::vector<double>{1.0, -2.0, 0.75}));
  EXPECT_EQ(reader.Remaining(), 0u);
  reader.ExpectEnd();
}

TEST_F(BinaryContainer, TruncatedFile) {
  EXPECT_NE(ReadError(bytes_.substr(0, 5)).find("truncated test file (5 bytes)"), std::string::npos);
  EXPECT_NE(ReadError(bytes_.substr(0, 10)).find("truncated"), std::string::npos);
  EXPECT_NE(ReadError(bytes_.substr(0, 27)).find("truncated"), std::string::npos);
  // Cut inside the payload: what was the checksum's place now holds data.
  EXPECT_NE(ReadError(bytes_.substr(0, bytes_.size() - 3)).find("checksum mismatch (corrupt or truncated test file)"),
            std::string::npos);
}

TEST_F(BinaryContainer, FlippedByteIsAChecksumMismatch) {
  for (std::size_t at : {std::size_t{20}, bytes_.size() / 2, bytes_.size() - 1}) {
    std::string corrupt = bytes_;
    corrupt[at] = static_cast<char>(corrupt[at] ^ 0x04);
    EXPECT_NE(ReadError(corrupt).find("checksum mismatch"), std::string::npos) << at;
  }
}

TEST_F(BinaryContainer, WrongMagicVersionOrFingerprint) {
  EXPECT_NE(ReadError("").find("not a guidefield test file"), std::string::npos);
  EXPECT_NE(ReadError("GFCACHE1 and more bytes than a header").find("not a guidefield test file"), std::string::npos);
  std::string other = bytes_;
  other[2] = 'X';
  EXPECT_NE(ReadError(other).find("not a guidefield test file"), std::string::npos);
  EXPECT_NE(ReadError(bytes_, 4).find("test file version 3, expected 4"), std::string::npos);
  EXPECT_NE(ReadError(bytes_, kVersion, kPrint + 1)
                .find("test file made for another scene or settings (fingerprint 0123456789abcdef, expected "
                      "0123456789abcdf0)"),
            std::string::npos);
  const std::string missing = dir_ + "/missing.bin";
  EXPECT_NE(test::InputErrorMessage(missing + ": ", [&] { binary::Reader(missing, kMagic, kVersion, kPrint, "x"); })
                .find("cannot open x"),
            std::string::npos);
}

TEST_F(BinaryContainer, PayloadReadsBeyondItsEndOrNonFinite) {
  {
    binary::Reader reader(path_, kMagic, kVersion, kPrint, "test file");
    reader.Get<std::int32_t>();
    EXPECT_NE(test::InputErrorMessage(path_ + ": ", [&] { reader.GetFiniteDoubles(5); }).find("ends early"),
              std::string::npos);
    reader.GetFiniteDoubles(3);
    EXPECT_NE(test::InputErrorMessage(path_ + ": ", [&] { reader.ExpectEnd(); }).find("8 unexpected bytes"),
              std::string::npos);
    reader.Get<double>();
    EXPECT_NE(test::InputErrorMessage(path_ + ": ", [&] { reader.Get<std::uint8_t>(); }).find("ends early"),
              std::string::npos);
  }
  binary::Writer writer(kMagic, kVersion, kPrint);
  writer.PutDoubles({1.0, std::nan("")});
  writer.Commit(path_);
  binary::Reader reader(path_, kMagic, kVersion, kPrint, "test file");
  EXPECT_NE(test::InputErrorMessage(path_ + ": ", [&] { reader.GetFiniteDoubles(2); }).find("non-finite"),
            std::string::npos);
}

}  // namespace
}  // namespace gf
