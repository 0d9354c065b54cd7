#include "fuzz/mutator.h"

#include <algorithm>
#include <cstring>
#include <iterator>
#include <utility>

namespace gf::fuzz {
namespace {

// Bytes that sit on parsers' decisions: separators and quotes of the text
// formats, the start of a number, the ends of the signed and unsigned byte
// ranges, control characters (in a message they would break the one line).
constexpr unsigned char kInterestingBytes[] = {
    0x00, 0xff, '\n', '\r', '\t', ' ', '-', '+', '9', '0', 'e', 'E', '.', ',', '"', '\'', '{', '}', '[', ']',
    ':', '#', '<', '>', '/', '=', '&', ';', 0x01, 0x1b, 0x7f, 0x80, 0xc0, 0xc3, 0xe2, 0xf0, 0xfe};

// Numbers at the edges of what a loader must refuse or survive: beyond
// double and int ranges, subnormal, not a number, leading zeros, hex.
constexpr const char* kInterestingNumbers[] = {
    "1e308", "-1e19", "1.9e18", "nan", "inf", "-inf", "4000000000", "-1", "0", "2147483648", "1e-320",
    "00", "0x10", "1e309", "-0", "18446744073709551616", "9223372036854775808", "4294967295", "1e6",
    "1000001", "65536", "0.5", "-2147483649", "1e-7", "3"};

// Fixed-width integers for binary files (counts, sizes, model ids).
constexpr std::uint64_t kInterestingIntegers[] = {0,          1,          2,          0x7f,        0x80,
                                                  0xff,       0x7fffffff, 0x80000000, 0xffffffff,  0x100000000,
                                                  1ull << 40, ~0ull,      ~0ull >> 1, 0x7ff0000000000000ull};

bool IsDigit(char c) { return c >= '0' && c <= '9'; }
bool InNumber(char c) {
  return IsDigit(c) || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E' || c == 'x' || c == 'X';
}

}  // namespace

std::uint64_t SplitMix64::Next() {
  std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

std::uint64_t CaseSeed(const std::string& name, std::uint64_t index) {
  // FNV-1a of the name (spelled out: the tests must not depend on the
  // library's internals for their own reproducibility), then one splitmix
  // step so neighbouring indices give unrelated seeds.
  std::uint64_t hash = 0xcbf29ce484222325ull;
  for (unsigned char c : name) hash = (hash ^ c) * 0x100000001b3ull;
  SplitMix64 mix(hash ^ (index * 0xd1b54a32d192ed03ull));
  return mix.Next();
}

Mutator::Mutator(std::uint64_t seed, std::vector<std::string> donors) : random_(seed), donors_(std::move(donors)) {}

std::string Mutator::Mutate(std::string input) {
  const int edits = 1 + static_cast<int>(random_.Below(4));
  for (int k = 0; k < edits; ++k) {
    switch (random_.Below(12)) {
      case 0:
      case 1: FlipBit(input); break;
      case 2:
      case 3: InterestingByte(input); break;
      case 4: InterestingInteger(input); break;
      case 5: InsertBytes(input); break;
      case 6: DeleteRange(input); break;
      case 7: DuplicateRange(input); break;
      case 8: Splice(input); break;
      case 9:
      case 10: ReplaceNumber(input); break;
      default: Truncate(input); break;
    }
  }
  return input;
}

std::size_t Mutator::Offset(const std::string& s, bool end_allowed) {
  const std::size_t n = s.size() + (end_allowed ? 1 : 0);
  return n == 0 ? 0 : random_.Below(n);
}

// Mostly short ranges (a byte, a token), now and then a long one.
std::size_t Mutator::Length(std::size_t max) {
  if (max == 0) return 0;
  const std::uint64_t cap = random_.OneIn(8) ? max : std::min<std::size_t>(max, 8);
  return 1 + random_.Below(cap);
}

void Mutator::FlipBit(std::string& s) {
  if (s.empty()) return;
  s[Offset(s, false)] ^= static_cast<char>(1u << random_.Below(8));
}

void Mutator::InterestingByte(std::string& s) {
  if (s.empty()) return;
  s[Offset(s, false)] = static_cast<char>(kInterestingBytes[random_.Below(std::size(kInterestingBytes))]);
}

void Mutator::InterestingInteger(std::string& s) {
  static constexpr std::size_t kWidths[] = {1, 4, 8};
  const std::size_t width = kWidths[random_.Below(3)];
  if (s.size() < width) return;
  // Aligned to the width as often as not: binary headers are.
  std::size_t at = random_.Below(s.size() - width + 1);
  if (random_.OneIn(2)) at -= at % width;
  const std::uint64_t value = kInterestingIntegers[random_.Below(std::size(kInterestingIntegers))];
  std::memcpy(&s[at], &value, width);  // little-endian, as the files are
}

void Mutator::InsertBytes(std::string& s) {
  const std::size_t at = Offset(s, true);
  const std::size_t count = Length(random_.OneIn(16) ? 4096 : 16);
  std::string bytes;
  const bool repeat = random_.OneIn(2);  // one byte many times, or random bytes
  const char fill = static_cast<char>(kInterestingBytes[random_.Below(std::size(kInterestingBytes))]);
  for (std::size_t k = 0; k < count; ++k) {
    bytes += repeat ? fill : static_cast<char>(random_.Below(256));
  }
  s.insert(at, bytes);
}

void Mutator::DeleteRange(std::string& s) {
  if (s.empty()) return;
  const std::size_t at = Offset(s, false);
  s.erase(at, Length(s.size() - at));
}

void Mutator::DuplicateRange(std::string& s) {
  if (s.empty()) return;
  const std::size_t from = Offset(s, false);
  const std::string piece = s.substr(from, Length(s.size() - from));
  const std::size_t copies = random_.OneIn(8) ? 1 + random_.Below(64) : 1;
  std::string repeated;
  for (std::size_t k = 0; k < copies; ++k) repeated += piece;
  s.insert(Offset(s, true), repeated);
}

// The head of this input with the tail of another valid one.
void Mutator::Splice(std::string& s) {
  if (donors_.empty()) return;
  const std::string& other = donors_[random_.Below(donors_.size())];
  const std::size_t cut = Offset(s, true);
  const std::size_t from = other.empty() ? 0 : random_.Below(other.size() + 1);
  s = s.substr(0, cut) + other.substr(from);
}

void Mutator::ReplaceNumber(std::string& s) {
  // Each maximal run that starts like a number: a digit, or a sign or point
  // before one.
  std::vector<std::pair<std::size_t, std::size_t>> tokens;
  for (std::size_t i = 0; i < s.size();) {
    const bool starts = IsDigit(s[i]) || ((s[i] == '-' || s[i] == '+' || s[i] == '.') && i + 1 < s.size() &&
                                          IsDigit(s[i + 1]));
    if (!starts || (i > 0 && InNumber(s[i - 1]))) {
      ++i;
      continue;
    }
    std::size_t end = i + 1;
    while (end < s.size() && InNumber(s[end])) ++end;
    tokens.emplace_back(i, end - i);
    i = end;
  }
  if (tokens.empty()) {
    InterestingByte(s);
    return;
  }
  const auto [at, length] = tokens[random_.Below(tokens.size())];
  s.replace(at, length, kInterestingNumbers[random_.Below(std::size(kInterestingNumbers))]);
}

void Mutator::Truncate(std::string& s) { s.resize(Offset(s, true)); }

}  // namespace gf::fuzz
