// Internal: the one container for the binary files guidefield keeps on disk
// (the cache, the sampled grid, the global surrogate). Layout:
//   8-byte magic, u32 version, u64 fingerprint, the payload,
//   u64 FNV-1a (internal/hash.h) of every byte before it.
// Little-endian, as the machines guidefield runs on (binary_io.cpp refuses
// to build elsewhere). Each kind of file has its own magic and version; a
// change to a payload must bump its version, so that an old file is refused
// ("version 1, expected 2"), never misread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace gf::binary {

// Accumulates a file in memory; Commit writes it with WriteFileAtomically
// (so a failure leaves the old file as it was) or throws RuntimeFailure
// naming the path.
class Writer {
 public:
  Writer(const char magic[8], std::uint32_t version, std::uint64_t fingerprint);
  template <typename T>
  void Put(const T& value) {
    static_assert(std::is_arithmetic_v<T>, "numbers only: no padding bytes in the file");
    const std::size_t at = buffer_.size();
    buffer_.resize(at + sizeof(T));
    std::memcpy(buffer_.data() + at, &value, sizeof(T));
  }
  void PutDoubles(const std::vector<double>& values);
  void Commit(const std::string& path) const;

 private:
  std::vector<unsigned char> buffer_;
};

// Reads and checks a whole file, in this order, each problem an InputError
// that starts with the path and names `kind` ("cache", "grid"): cannot be
// opened; not this kind of file (magic); truncated before its header ends;
// another version; checksum mismatch (corrupt or truncated); made for
// another fingerprint ("made for another scene or settings"). Only then are
// the payload's values handed out.
class Reader {
 public:
  Reader(const std::string& path, const char magic[8], std::uint32_t version, std::uint64_t fingerprint,
         const std::string& kind);
  template <typename T>
  T Get() {
    static_assert(std::is_arithmetic_v<T>, "numbers only");
    Need(sizeof(T));
    T value;
    std::memcpy(&value, data_.data() + position_, sizeof(T));
    position_ += sizeof(T);
    return value;
  }
  // Reads `count` doubles, each of which must be finite. A count beyond the
  // bytes left is refused before anything is allocated.
  std::vector<double> GetFiniteDoubles(std::size_t count);
  // Payload bytes not read yet.
  std::size_t Remaining() const { return payload_end_ - position_; }
  // Throws unless every payload byte was read.
  void ExpectEnd() const;
  const std::string& Path() const { return path_; }

 private:
  void Need(std::size_t bytes) const;
  [[noreturn]] void EndsEarly() const;
  std::string path_;
  std::string kind_;
  std::vector<unsigned char> data_;
  std::size_t position_ = 0;
  std::size_t payload_end_ = 0;
};

// Reads the little-endian numbers and strings of another program's binary
// file (a COLMAP model) held in memory. Every read past the end is an
// InputError "<path>: truncated (<what> ends early)".
class ByteCursor {
 public:
  ByteCursor(std::string bytes, std::string path) : bytes_(std::move(bytes)), path_(std::move(path)) {}
  template <typename T>
  T Get(const char* what) {
    static_assert(std::is_arithmetic_v<T>, "numbers only");
    Need(sizeof(T), what);
    T value;
    std::memcpy(&value, bytes_.data() + position_, sizeof(T));
    position_ += sizeof(T);
    return value;
  }
  // A NUL-terminated string (at most 4096 bytes: a file name).
  std::string GetCString(const char* what);
  std::size_t Remaining() const { return bytes_.size() - position_; }
  void Skip(std::size_t bytes, const char* what) {
    Need(bytes, what);
    position_ += bytes;
  }
  const std::string& Path() const { return path_; }

 private:
  void Need(std::size_t bytes, const char* what) const;
  std::string bytes_;
  std::string path_;
  std::size_t position_ = 0;
};

}  // namespace gf::binary
