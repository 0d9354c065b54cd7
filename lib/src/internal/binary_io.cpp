#include "internal/binary_io.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>

#include "guidefield/core/error.h"
#include "guidefield/store/fingerprint.h"
#include "internal/files.h"
#include "internal/hash.h"

// The values are copied to and from the file as they lie in memory.
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "guidefield's binary files are little-endian");

namespace gf::binary {
namespace {
constexpr std::size_t kMagicBytes = 8;
constexpr std::size_t kHeaderBytes = kMagicBytes + sizeof(std::uint32_t) + sizeof(std::uint64_t);
constexpr std::size_t kChecksumBytes = sizeof(std::uint64_t);
}  // namespace

Writer::Writer(const char magic[8], std::uint32_t version, std::uint64_t fingerprint) {
  buffer_.assign(magic, magic + kMagicBytes);
  Put(version);
  Put(fingerprint);
}

void Writer::PutDoubles(const std::vector<double>& values) {
  for (double v : values) Put(v);
}

void Writer::Commit(const std::string& path) const {
  const std::uint64_t checksum = Fnv1a64(buffer_.data(), buffer_.size());
  std::string bytes(reinterpret_cast<const char*>(buffer_.data()), buffer_.size());
  bytes.append(reinterpret_cast<const char*>(&checksum), sizeof checksum);
  WriteFileAtomically(path, bytes);
}

Reader::Reader(const std::string& path, const char magic[8], std::uint32_t version, std::uint64_t fingerprint,
               const std::string& kind)
    : path_(path), kind_(kind) {
  RequireRegularFile(path, "cannot open " + kind + " (missing file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open " + kind);
  data_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(path + ": cannot read " + kind);
  const std::size_t size = data_.size();
  const std::string truncated = path + ": truncated " + kind + " (" + std::to_string(size) + " bytes)";

  // What the file is, before anything else: the start of the magic is a
  // truncated file of this kind, anything else is another file.
  const std::size_t compared = std::min(size, kMagicBytes);
  if (size == 0 || std::memcmp(data_.data(), magic, compared) != 0) {
    throw InputError(path + ": not a guidefield " + kind);
  }
  if (size < kMagicBytes + sizeof(std::uint32_t)) throw InputError(truncated);
  payload_end_ = size;  // for the header's own Get
  position_ = kMagicBytes;
  const auto file_version = Get<std::uint32_t>();
  if (file_version != version) {
    throw InputError(path + ": " + kind + " version " + std::to_string(file_version) + ", expected " +
                     std::to_string(version));
  }
  if (size < kHeaderBytes + kChecksumBytes) throw InputError(truncated);

  // Its integrity, then whether it belongs here.
  payload_end_ = size - kChecksumBytes;
  std::uint64_t stored_checksum;
  std::memcpy(&stored_checksum, data_.data() + payload_end_, sizeof stored_checksum);
  if (Fnv1a64(data_.data(), payload_end_) != stored_checksum) {
    throw InputError(path + ": checksum mismatch (corrupt or truncated " + kind + ")");
  }
  const auto file_fingerprint = Get<std::uint64_t>();
  if (file_fingerprint != fingerprint) {
    throw InputError(path + ": " + kind + " made for another scene or settings (fingerprint " +
                     FingerprintHex(file_fingerprint) + ", expected " + FingerprintHex(fingerprint) + ")");
  }
}

// The checksum matched, so a payload that ends early was written so: the
// file is corrupt rather than cut short.
void Reader::Need(std::size_t bytes) const {
  if (bytes > Remaining()) EndsEarly();
}

void Reader::EndsEarly() const { throw InputError(path_ + ": corrupt " + kind_ + " (its payload ends early)"); }

std::vector<double> Reader::GetFiniteDoubles(std::size_t count) {
  if (count > Remaining() / sizeof(double)) EndsEarly();
  std::vector<double> values(count);
  for (double& v : values) {
    v = Get<double>();
    if (!std::isfinite(v)) throw InputError(path_ + ": " + kind_ + " holds a non-finite value (corrupt)");
  }
  return values;
}

void Reader::ExpectEnd() const {
  if (Remaining() != 0) {
    throw InputError(path_ + ": corrupt " + kind_ + " (" + std::to_string(Remaining()) +
                     " unexpected bytes after its payload)");
  }
}

std::string ByteCursor::GetCString(const char* what) {
  const std::size_t end = bytes_.find('\0', position_);
  if (end == std::string::npos) Need(Remaining() + 1, what);
  if (end - position_ > 4096) throw InputError(path_ + ": " + what + " is longer than 4096 bytes (corrupt)");
  std::string text = bytes_.substr(position_, end - position_);
  position_ = end + 1;
  return text;
}

void ByteCursor::Need(std::size_t bytes, const char* what) const {
  if (bytes > Remaining()) throw InputError(path_ + ": truncated (" + what + " ends early)");
}

}  // namespace gf::binary
