// Internal: what the mesh-file scanners (mesh_scan.cpp and one file per
// format: ply.cpp, obj.cpp, off.cpp, stl.cpp) share: the file read once through
// one buffer, words, numbers in the one grammar (internal/number.h), and the
// messages that name the file and line.
//
// Why a scan at all: OpenMesh's readers misbehave on bad input (mesh_scan.h).
#pragma once

#include <algorithm>
#include <cctype>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "guidefield/core/error.h"
#include "internal/number.h"
#include "internal/stringprintf.h"

namespace gf::detail::mesh_scan {

// Element counts (PLY, OFF) above this are refused: OpenMesh indexes vertices
// and faces with int.
inline constexpr std::int64_t kMaxCount = std::numeric_limits<std::int32_t>::max();
// A longer line is not a mesh file (or not one we can check).
inline constexpr std::size_t kMaxLineBytes = std::size_t{4} << 20;
inline constexpr std::size_t kBufferBytes = std::size_t{1} << 16;

// ---------------------------------------------------------------- messages

// A token as it may appear in a one-line message: printable, at most 40 bytes.
inline std::string Quote(std::string_view token) { return "'" + PrintableText(token, 40) + "'"; }

inline std::string Count(std::int64_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

inline std::string FormatValue(double value) { return StringPrintf("%g", value); }

inline bool EqualsNoCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) {
      return false;
    }
  }
  return true;
}

inline bool StartsWithNoCase(std::string_view text, std::string_view prefix) {
  return text.size() >= prefix.size() && EqualsNoCase(text.substr(0, prefix.size()), prefix);
}

// ---------------------------------------------------------------- reading

// The file, read once through one buffer: lines (with their numbers) or raw
// bytes, and the errors that name the file and, where known, the line.
class Source {
 public:
  explicit Source(const std::string& path) : path_(path), in_(path, std::ios::binary), buffer_(kBufferBytes) {
    if (!in_) Fail("cannot open file");
    Fill();
  }

  [[noreturn]] void Fail(const std::string& what) const { throw InputError(path_ + ": " + what); }
  [[noreturn]] void FailAt(std::size_t line, const std::string& what) const {
    throw InputError(path_ + ":" + std::to_string(line) + ": " + what);
  }
  [[noreturn]] void FailHere(const std::string& what) const { FailAt(line_, what); }

  const std::string& Path() const { return path_; }
  std::size_t Line() const { return line_; }
  // Bytes handed out so far (lines with their '\n', and raw bytes).
  std::uint64_t Offset() const { return offset_; }

  // The first bytes of the file (up to 64 KiB), for telling formats apart.
  // Valid only before anything is read.
  std::string_view Prefix() const { return {buffer_.data() + begin_, end_ - begin_}; }

  // The next line, without its '\n' and a trailing '\r'; false at the end of
  // the file. The view lasts until the next read.
  bool ReadLine(std::string_view& line) {
    std::size_t scanned = 0;
    for (;;) {
      const char* start = buffer_.data() + begin_;
      const std::size_t available = end_ - begin_;
      const void* newline = std::memchr(start + scanned, '\n', available - scanned);
      std::size_t length = 0;
      std::size_t take = 0;
      if (newline != nullptr) {
        length = static_cast<std::size_t>(static_cast<const char*>(newline) - start);
        take = length + 1;
      } else if (eof_) {
        if (available == 0) return false;
        length = take = available;
      } else {
        scanned = available;
        if (scanned > kMaxLineBytes) FailAt(line_ + 1, "line is longer than 4 MiB");
        Fill();
        continue;
      }
      begin_ += take;
      offset_ += take;
      ++line_;
      if (length > 0 && start[length - 1] == '\r') --length;
      line = std::string_view(start, length);
      return true;
    }
  }

  // Copies the next `size` bytes to `out`; false if the file ends first.
  bool ReadBytes(unsigned char* out, std::size_t size) {
    while (size > 0) {
      if (begin_ == end_) {
        if (eof_) return false;
        Fill();
        continue;
      }
      const std::size_t n = std::min(size, end_ - begin_);
      std::memcpy(out, buffer_.data() + begin_, n);
      begin_ += n;
      offset_ += n;
      out += n;
      size -= n;
    }
    return true;
  }

  // Skips the next `size` bytes; false if the file ends first.
  bool Skip(std::uint64_t size) {
    while (size > 0) {
      if (begin_ == end_) {
        if (eof_) return false;
        Fill();
        continue;
      }
      const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(size, end_ - begin_));
      begin_ += n;
      offset_ += n;
      size -= n;
    }
    return true;
  }

 private:
  // Moves the unread bytes to the front (growing the buffer if it is full of
  // them) and reads more after them.
  void Fill() {
    if (begin_ > 0) {
      std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
      end_ -= begin_;
      begin_ = 0;
    }
    if (end_ == buffer_.size()) buffer_.resize(buffer_.size() * 2);
    const std::size_t wanted = buffer_.size() - end_;
    in_.read(buffer_.data() + end_, static_cast<std::streamsize>(wanted));
    const std::size_t got = static_cast<std::size_t>(in_.gcount());
    if (in_.bad()) Fail("cannot read file");
    end_ += got;
    if (got < wanted) eof_ = true;
  }

  std::string path_;
  std::ifstream in_;
  std::vector<char> buffer_;
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
  bool eof_ = false;
  std::size_t line_ = 0;
  std::uint64_t offset_ = 0;
};

// Whitespace-separated words of one line.
class Words {
 public:
  explicit Words(std::string_view line) : rest_(line) {}

  bool Next(std::string_view& word) {
    std::size_t i = 0;
    while (i < rest_.size() && IsSpace(rest_[i])) ++i;
    if (i == rest_.size()) {
      rest_ = {};
      return false;
    }
    std::size_t j = i;
    while (j < rest_.size() && !IsSpace(rest_[j])) ++j;
    word = rest_.substr(i, j - i);
    rest_ = rest_.substr(j);
    return true;
  }

 private:
  static bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
  std::string_view rest_;
};

inline bool IsBlank(std::string_view line) {
  std::string_view word;
  return !Words(line).Next(word);
}

// The line up to a '#' comment.
inline std::string_view StripComment(std::string_view line) { return line.substr(0, line.find('#')); }

// ---------------------------------------------------------------- numbers
//
// The one grammar of text inputs (internal/number.h): decimal only, which
// OpenMesh's stream reading takes too, to the same value.

// A finite number, or fails at the current line: "WHAT 'word' is not ...".
// A vertex coordinate must also fit in the float the mesh keeps.
inline double FiniteNumber(const Source& src, std::string_view word, const std::string& what, bool coordinate) {
  double value = 0.0;
  const NumberStatus status = ParseDouble(word, &value);
  if (status == NumberStatus::kNotFinite) src.FailHere(what + " " + Quote(word) + " is not a finite number");
  if (status != NumberStatus::kOk) src.FailHere(what + " " + Quote(word) + " is not a number");
  if (coordinate && std::fabs(value) > FLT_MAX) {
    src.FailHere(what + " " + Quote(word) + " does not fit in a 32-bit float");
  }
  return value;
}

inline std::int64_t Integer(const Source& src, std::string_view word, const std::string& what) {
  std::int64_t value = 0;
  if (ParseInteger(word, &value) != NumberStatus::kOk) src.FailHere(what + " " + Quote(word) + " is not an integer");
  return value;
}

// A header count: a non-negative integer OpenMesh can index.
inline std::int64_t HeaderCount(const Source& src, std::string_view word, const std::string& what) {
  std::int64_t value = 0;
  const NumberStatus parsed = ParseInteger(word, 0, kMaxCount, &value);
  if (parsed == NumberStatus::kMalformed || word[0] == '-') {
    src.FailHere(what + " " + Quote(word) + " is not a non-negative integer");
  }
  if (parsed != NumberStatus::kOk) {
    src.FailHere(what + " " + Quote(word) + " is too large (at most " + std::to_string(kMaxCount) + ")");
  }
  return value;
}

// A face's vertex index, 0-based, in [0, vertices).
inline void CheckZeroBasedIndex(const Source& src, std::string_view word, std::int64_t vertices) {
  const std::int64_t index = Integer(src, word, "face index");
  if (index < 0 || index >= vertices) {
    src.FailHere("face index " + std::to_string(index) + " is out of range (" +
                 Count(vertices, "vertex", "vertices") + ")");
  }
}

inline std::string Truncated(std::int64_t vertices, std::int64_t faces) {
  return "truncated (header promises " + Count(vertices, "vertex", "vertices") + " and " +
         Count(faces, "face", "faces") + ")";
}

// An unsigned integer of `size` bytes, little- or big-endian (binary PLY, STL).
inline std::uint64_t LoadUnsigned(const unsigned char* bytes, int size, bool big_endian) {
  std::uint64_t value = 0;
  for (int i = 0; i < size; ++i) value = (value << 8) | bytes[big_endian ? i : size - 1 - i];
  return value;
}

// One scanner per format; each throws InputError "PATH[:LINE]: what is wrong".
void ValidatePly(Source& src);
void ValidateObj(Source& src);
void ValidateOff(Source& src);
void ValidateStl(Source& src);

}  // namespace gf::detail::mesh_scan
