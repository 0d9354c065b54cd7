// Internal: the versioned, checksummed binary files guidefield keeps on disk
// (caches, grids, surrogates). Layout: 8-byte magic, u32 version, u64
// fingerprint, the payload, and a u64 FNV-1a checksum of all bytes before it.
// Little-endian, as the machines guidefield runs on.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace gf::binary {

inline constexpr std::uint64_t kFnvOffset = 0xcbf29ce484222325ull;
inline constexpr std::uint64_t kFnvPrime = 0x100000001b3ull;

inline std::uint64_t Fnv1a(const void* data, std::size_t size, std::uint64_t hash = kFnvOffset) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    hash ^= bytes[i];
    hash *= kFnvPrime;
  }
  return hash;
}

// Accumulates a file in memory; Commit writes it atomically (temporary file
// and rename) or throws RuntimeFailure naming the path.
class Writer {
 public:
  Writer(const char magic[8], std::uint32_t version, std::uint64_t fingerprint);
  template <typename T>
  void Put(const T& value) {
    const std::size_t at = buffer_.size();
    buffer_.resize(at + sizeof(T));
    std::memcpy(buffer_.data() + at, &value, sizeof(T));
  }
  void PutDoubles(const std::vector<double>& values);
  void Commit(const std::string& path);

 private:
  std::vector<unsigned char> buffer_;
};

// Reads and checks a whole file; every problem is an InputError starting
// with the path: not this kind of file, another version, another
// fingerprint ("made for another scene or settings"), truncated, checksum
// mismatch.
class Reader {
 public:
  Reader(const std::string& path, const char magic[8], std::uint32_t version, std::uint64_t fingerprint,
         const char* kind);
  template <typename T>
  T Get() {
    T value;
    Need(sizeof(T));
    std::memcpy(&value, data_.data() + position_, sizeof(T));
    position_ += sizeof(T);
    return value;
  }
  // Reads `count` doubles, each of which must be finite.
  std::vector<double> GetFiniteDoubles(std::size_t count);
  // Throws unless every payload byte was read.
  void ExpectEnd();
  const std::string& Path() const { return path_; }

 private:
  void Need(std::size_t bytes);
  std::string path_;
  std::vector<unsigned char> data_;
  std::size_t position_ = 0;
  std::size_t payload_end_ = 0;
};

}  // namespace gf::binary
