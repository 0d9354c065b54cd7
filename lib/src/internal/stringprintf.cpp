#include "internal/stringprintf.h"

#include <cstdarg>
#include <cstdio>

#include "internal/check.h"

namespace gf {

std::string StringPrintf(const char* format, ...) {
  std::va_list args;
  va_start(args, format);
  std::va_list again;
  va_copy(again, args);
  const int size = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  // Fails only for a bad format (a bug: the compiler checks the literal ones)
  // or a text over INT_MAX bytes.
  GF_CHECK(size >= 0);
  std::string text(static_cast<std::size_t>(size) + 1, '\0');
  std::vsnprintf(text.data(), text.size(), format, again);
  va_end(again);
  text.resize(static_cast<std::size_t>(size));
  return text;
}

}  // namespace gf
