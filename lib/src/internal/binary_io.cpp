#include "internal/binary_io.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "guidefield/core/error.h"
#include "guidefield/store/fingerprint.h"
#include "internal/files.h"

namespace gf::binary {

Writer::Writer(const char magic[8], std::uint32_t version, std::uint64_t fingerprint) {
  buffer_.resize(8);
  std::memcpy(buffer_.data(), magic, 8);
  Put(version);
  Put(fingerprint);
}

void Writer::PutDoubles(const std::vector<double>& values) {
  for (double v : values) Put(v);
}

void Writer::Commit(const std::string& path) {
  const std::uint64_t checksum = Fnv1a(buffer_.data(), buffer_.size());
  std::string bytes(reinterpret_cast<const char*>(buffer_.data()), buffer_.size());
  bytes.append(reinterpret_cast<const char*>(&checksum), sizeof checksum);
  WriteFileAtomically(path, bytes);
}

Reader::Reader(const std::string& path, const char magic[8], std::uint32_t version, std::uint64_t fingerprint,
               const char* kind)
    : path_(path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open " + kind);
  data_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (data_.size() < 8 || std::memcmp(data_.data(), magic, 8) != 0) {
    throw InputError(path + ": not a guidefield " + kind);
  }
  constexpr std::size_t kHeader = 8 + sizeof(std::uint32_t) + sizeof(std::uint64_t);
  if (data_.size() < kHeader + sizeof(std::uint64_t)) throw InputError(path + ": truncated " + kind);
  payload_end_ = data_.size() - sizeof(std::uint64_t);
  std::uint64_t stored_checksum;
  std::memcpy(&stored_checksum, data_.data() + payload_end_, sizeof stored_checksum);
  position_ = 8;
  const auto file_version = Get<std::uint32_t>();
  if (file_version != version) {
    throw InputError(path + ": " + kind + " version " + std::to_string(file_version) + ", expected " +
                     std::to_string(version));
  }
  if (Fnv1a(data_.data(), payload_end_) != stored_checksum) {
    throw InputError(path + ": checksum mismatch (corrupt or truncated " + kind + ")");
  }
  const auto file_fingerprint = Get<std::uint64_t>();
  if (file_fingerprint != fingerprint) {
    throw InputError(path + ": " + kind + " made for another scene or settings (fingerprint " +
                     FingerprintHex(file_fingerprint) + ", expected " + FingerprintHex(fingerprint) + ")");
  }
}

void Reader::Need(std::size_t bytes) {
  if (position_ + bytes > payload_end_) throw InputError(path_ + ": truncated");
}

std::vector<double> Reader::GetFiniteDoubles(std::size_t count) {
  if (count > (payload_end_ - position_) / sizeof(double)) throw InputError(path_ + ": truncated");
  std::vector<double> values(count);
  for (double& v : values) {
    v = Get<double>();
    if (!std::isfinite(v)) throw InputError(path_ + ": holds a non-finite value (corrupt)");
  }
  return values;
}

void Reader::ExpectEnd() {
  if (position_ != payload_end_) throw InputError(path_ + ": unexpected trailing data (corrupt)");
}

}  // namespace gf::binary
