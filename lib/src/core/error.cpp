#include "guidefield/core/error.h"

#include <algorithm>
#include <cstdint>

#include "internal/stringprintf.h"

namespace gf {
namespace {

// The length of the valid UTF-8 sequence starting at text[i], or 0 if the
// bytes there are not one (a stray continuation byte, an overlong form, a
// surrogate, a code point beyond U+10FFFF, a truncated sequence).
std::size_t Utf8SequenceLength(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  std::size_t length = 0;
  std::uint32_t code = 0;
  if (lead >= 0xc2 && lead <= 0xdf) {
    length = 2, code = lead & 0x1fu;
  } else if (lead >= 0xe0 && lead <= 0xef) {
    length = 3, code = lead & 0x0fu;
  } else if (lead >= 0xf0 && lead <= 0xf4) {
    length = 4, code = lead & 0x07u;
  } else {
    return 0;
  }
  if (i + length > text.size()) return 0;
  for (std::size_t k = 1; k < length; ++k) {
    if ((byte(i + k) & 0xc0u) != 0x80u) return 0;
    code = (code << 6) | (byte(i + k) & 0x3fu);
  }
  static constexpr std::uint32_t kSmallest[5] = {0, 0, 0x80, 0x800, 0x10000};
  if (code < kSmallest[length] || code > 0x10ffff || (code >= 0xd800 && code <= 0xdfff)) return 0;
  // C1 controls (U+0080–U+009F) act on terminals like ESC sequences.
  if (code >= 0x80 && code <= 0x9f) return 0;
  return length;
}

void AppendEscaped(std::string& out, unsigned char c) {
  out += StringPrintf("\\x%02x", c);
}

}  // namespace

std::string PrintableText(std::string_view text, std::size_t max_bytes) {
  std::string out;
  out.reserve(std::min(text.size(), max_bytes) + 3);
  std::size_t i = 0;
  while (i < text.size() && i < max_bytes) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out.push_back(static_cast<char>(c));
      ++i;
      continue;
    }
    const std::size_t length = c >= 0x80 ? Utf8SequenceLength(text, i) : 0;
    if (length == 0) {
      AppendEscaped(out, c);
      ++i;
    } else if (i + length > max_bytes) {
      break;  // cut before the sequence rather than inside it
    } else {
      out.append(text.substr(i, length));
      i += length;
    }
  }
  if (i < text.size()) out += "...";
  return out;
}

Error::Error(const std::string& message) : std::runtime_error(PrintableText(message)) {}

}  // namespace gf
